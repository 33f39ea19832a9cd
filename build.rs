//! Renders RotorAuxBearing's modelDescription.xml and GUID from the variable table in
//! src/interface.rs. The table's rows carry their accessors, which name the library's types;
//! this script expands the same rows without them (docs/architecture.md).

macro_rules! variables {
    ($($rows:tt)*) => { model_description::variable_table!(description_only; $($rows)*); };
}

#[allow(dead_code)]
#[path = "src/interface.rs"]
mod interface;

fn main() {
    model_description::build_script::render(
        "src/interface.rs",
        &interface::model_info(),
        interface::VARIABLES,
        interface::ENUMERATIONS,
        interface::UNITS,
    );
}
