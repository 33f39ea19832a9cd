//! Renders AmbController's modelDescription.xml and GUID from its variable table
//! (src/interface.rs), with the same routine and FMI 2.0 checks as RotorAuxBearing's build.rs;
//! the rows' accessors are left out here (docs/architecture.md).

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
        &[],
        interface::UNITS,
    );
}
