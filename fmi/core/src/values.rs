//! The slice-level bodies of the typed getters and setters and of the output derivatives,
//! the same in FMI 2.0 and FMI 3.0 once the glue has turned the pointers into slices. Each
//! glue says how it finds a variable of a value reference (its types and messages) and
//! which values it accepts; every value reference is checked before the model sees any.

use std::fmt::Debug;

use model_description::{Causality, Variable};

use crate::index::describe;
use crate::traits::CoSimModel;
use crate::Failure;

/// Reads `vrs` into `out` (same length): `lookup` checks every value reference first, then
/// `read` asks the model.
pub fn get_values<M, T>(
    model: &M,
    vrs: &[u32],
    out: &mut [T],
    lookup: impl Fn(u32) -> Result<(), Failure>,
    read: impl Fn(&M, u32) -> T,
) -> Result<(), Failure> {
    for &vr in vrs {
        lookup(vr)?;
    }
    for (slot, &vr) in out.iter_mut().zip(vrs) {
        *slot = read(model, vr);
    }
    Ok(())
}

/// Writes `values` to `vrs`: `settable` (the variable of a value reference if it may be set
/// now) and `check_value` run for every element before `write` gives the model any.
pub fn set_values<M, T: Copy + Debug>(
    model: &mut M,
    vrs: &[u32],
    values: &[T],
    settable: impl Fn(u32) -> Result<&'static Variable, Failure>,
    check_value: impl Fn(T) -> Result<(), String>,
    mut write: impl FnMut(&mut M, u32, T) -> Result<(), String>,
) -> Result<(), Failure> {
    for (&vr, &value) in vrs.iter().zip(values) {
        let variable = settable(vr)?;
        check_value(value)
            .map_err(|why| Failure::error(format!("{} = {value:?}: {why}", describe(variable))))?;
    }
    for (&vr, &value) in vrs.iter().zip(values) {
        write(model, vr, value).map_err(|why| {
            let variable = settable(vr).expect("checked above");
            Failure::error(format!("{} = {value:?}: {why}", describe(variable)))
        })?;
    }
    Ok(())
}

/// `fmi2GetRealOutputDerivatives` and `fmi3GetOutputDerivatives`: Real outputs (`lookup`
/// finds the Real variable of a value reference), `1 <= order <= maxOutputDerivativeOrder`,
/// every element checked before the model is asked.
pub fn get_output_derivatives<M: CoSimModel>(
    model: &M,
    vrs: &[u32],
    orders: &[i32],
    out: &mut [f64],
    lookup: impl Fn(u32) -> Result<&'static Variable, Failure>,
) -> Result<(), Failure> {
    let max = M::MAX_OUTPUT_DERIVATIVE_ORDER;
    for (&vr, &order) in vrs.iter().zip(orders) {
        let variable = lookup(vr)?;
        if variable.causality != Causality::Output {
            return Err(Failure::error(format!(
                "{} has causality {:?}: only outputs have output derivatives",
                describe(variable),
                variable.causality
            )));
        }
        if !(1..=max).contains(&order) {
            return Err(Failure::error(format!(
                "derivative of order {order} of {}: the order must lie in 1..={max} \
                 (maxOutputDerivativeOrder=\"{max}\")",
                describe(variable)
            )));
        }
    }
    for ((slot, &vr), &order) in out.iter_mut().zip(vrs).zip(orders) {
        *slot = model.get_real_output_derivative(vr, order).map_err(|why| {
            let variable = lookup(vr).expect("checked above");
            Failure::error(format!(
                "derivative of order {order} of {}: {why}",
                describe(variable)
            ))
        })?;
    }
    Ok(())
}

/// Accepts any value (the setters of Integers and Booleans).
pub fn any_value<T>(_: T) -> Result<(), String> {
    Ok(())
}

/// `Err("not supported by this FMU (…)")`, the answer of a function the FMU does not provide.
pub fn not_supported<T>(what: &str) -> Result<T, Failure> {
    Err(Failure::error(format!(
        "not supported by this FMU ({what})"
    )))
}
