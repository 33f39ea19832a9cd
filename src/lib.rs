//! RotorAuxBearing: an AMB-supported rigid rotor that touches down in its auxiliary
//! (touchdown) bearing, after Xie, Nordmann and Aeschlimann (docs/model.md).
//!
//! Layers, each knowing less than the one above (docs/architecture.md):
//! - [`adapter`]: the FMU's model behind the FMI core's traits (crate `fmi_core`): maps the variable table
//!   onto the physics and the simulation; the shared library that exports it is the thin
//!   crate `fmu/rotor_aux_bearing`;
//! - [`interface`]: the FMU's variable table, the single source of truth for its interface;
//! - [`simulation`]: the physics driven by the solver;
//! - [`solver`]: adaptive Dormand–Prince integrators (8(5,3) by default, 5(4)) with dense output and event location;
//! - [`model`]: the physics (parameters, contact laws, right-hand side, gap functions).

/// The variable-table crate the interface is written with (for the studies' table-driven
/// flags).
pub use model_description;

pub mod adapter;
pub mod interface;
pub mod model;
pub mod simulation;
pub mod solver;

/// The interface GUID of [`interface`] (FMI 2.0 `guid`, FMI 3.0 `instantiationToken`): what
/// instantiation checks, computed from the table by the function the XML writers use.
/// Its modelDescription.xml files are [`interface::INTERFACE`]'s `fmi2_xml` and `fmi3_xml`.
pub const GUID: &str = interface::GUID.as_str();
