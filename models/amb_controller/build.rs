//! Renders AmbController's modelDescription.xml and GUID from the variable table in
//! src/interface.rs, with the same routine and FMI 2.0 checks as RotorAuxBearing's.

model_description::fmu_build_script!("src/interface.rs");
