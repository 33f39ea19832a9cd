//! The AmbController FMU's shared library: every FMI 2.0 Co-Simulation function, generated
//! by the glue for the controller (docs/architecture.md).

fmi2::export_fmi2!(amb_controller::AmbController);
