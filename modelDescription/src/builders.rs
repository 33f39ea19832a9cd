//! The row builders both FMUs' variable tables are written with: one `const fn` per kind of
//! variable, so that a table row reads as what the variable is (an input, a parameter, a
//! state, an output, a state derivative). The rules they encode are FMI 2.0's table of legal
//! causality, variability and initial combinations (docs/fmi-conformance.md). A row's value
//! reference is not an argument: [`variable_table!`](crate::variable_table) sets it from the
//! row's `NAME = vr:` ([`Variable::at`]).

use crate::{BaseType, Causality, Dependencies, Initial, Variability, Variable};

/// A continuous Real input with its start value and unit (no `initial`: inputs have none).
pub const fn real_input(
    name: &'static str,
    unit: &'static str,
    start: f64,
    description: &'static str,
) -> Variable {
    Variable::new(
        name,
        0,
        BaseType::Real,
        Causality::Input,
        Variability::Continuous,
        Initial::Unset,
        description,
    )
    .with_start(start)
    .with_unit(unit)
}

/// A discrete Boolean input (a switch) with its start value.
pub const fn boolean_input(name: &'static str, start: bool, description: &'static str) -> Variable {
    Variable::new(
        name,
        0,
        BaseType::Boolean,
        Causality::Input,
        Variability::Discrete,
        Initial::Unset,
        description,
    )
    .with_start(if start { 1.0 } else { 0.0 })
}

/// A fixed Boolean parameter (a choice made before initialization) with its start value.
pub const fn boolean_parameter(
    name: &'static str,
    start: bool,
    description: &'static str,
) -> Variable {
    Variable::new(
        name,
        0,
        BaseType::Boolean,
        Causality::Parameter,
        Variability::Fixed,
        Initial::Unset,
        description,
    )
    .with_start(if start { 1.0 } else { 0.0 })
}

/// A Real parameter (`fixed` or `tunable`; no `initial` attribute, which means exact) with an
/// optional lower bound.
pub const fn real_parameter(
    name: &'static str,
    variability: Variability,
    unit: &'static str,
    start: f64,
    min: Option<f64>,
    description: &'static str,
) -> Variable {
    let mut v = Variable::new(
        name,
        0,
        BaseType::Real,
        Causality::Parameter,
        variability,
        Initial::Unset,
        description,
    )
    .with_start(start)
    .with_unit(unit);
    v.min = min;
    v
}

/// A fixed enumeration parameter; `enumeration` indexes the FMU's enumeration table.
pub const fn enum_parameter(
    name: &'static str,
    enumeration: usize,
    start: i32,
    description: &'static str,
) -> Variable {
    Variable::new(
        name,
        0,
        BaseType::Enumeration(enumeration),
        Causality::Parameter,
        Variability::Fixed,
        Initial::Unset,
        description,
    )
    .with_start(start as f64)
}

/// A continuous state: an output with `initial="exact"` and start 0 (so settable before
/// initialization), a nominal magnitude, and no direct dependency on any input. For Model
/// Exchange, give it `.with_dependencies(&[its own value reference])`: as an output it is a
/// function of the state (FMI 2.0.4 section 2.2.8).
pub const fn state(
    name: &'static str,
    unit: &'static str,
    nominal: f64,
    description: &'static str,
) -> Variable {
    let mut v = Variable::new(
        name,
        0,
        BaseType::Real,
        Causality::Output,
        Variability::Continuous,
        Initial::Exact,
        description,
    )
    .with_start(0.0)
    .with_unit(unit)
    .with_nominal(nominal);
    v.dependencies = Dependencies::Only(&[]);
    v
}

/// A calculated output (no start) with the inputs and continuous states it depends on:
/// continuous when Real, discrete otherwise.
pub const fn output(
    name: &'static str,
    base_type: BaseType,
    unit: Option<&'static str>,
    dependencies: &'static [u32],
    description: &'static str,
) -> Variable {
    let variability = match base_type {
        BaseType::Real => Variability::Continuous,
        _ => Variability::Discrete,
    };
    let mut v = Variable::new(
        name,
        0,
        base_type,
        Causality::Output,
        variability,
        Initial::Calculated,
        description,
    );
    v.unit = unit;
    v.dependencies = Dependencies::Only(dependencies);
    v
}

/// The time derivative of a continuous state (Model Exchange's `der(...)` variables): a
/// calculated local.
pub const fn derivative(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
) -> Variable {
    Variable::new(
        name,
        0,
        BaseType::Real,
        Causality::Local,
        Variability::Continuous,
        Initial::Calculated,
        description,
    )
    .with_unit(unit)
}
