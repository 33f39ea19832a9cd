//! Renders RotorAuxBearing's modelDescription.xml and GUID from the variable table in
//! src/interface.rs, without the rows' accessors (docs/architecture.md, "Adding a variable").

model_description::fmu_build_script!("src/interface.rs");
