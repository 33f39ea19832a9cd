//! Table-driven getters, setters and FMU-state bytes for a model whose variables are plain
//! fields or functions of them: each row of the model's variable table carries an
//! [`Access`] (after its `=>`), the model answers [`CoSimModel::access`] from that column,
//! and the default `get_*`/`set_*` of [`CoSimModel`] do the rest. A model with richer rules
//! (input ramps, refreshed outputs) overrides the getters and setters instead, as the rotor's
//! adapter does (docs/architecture.md, "A new FMU").

use model_description::{BaseType, Causality};

use crate::serial::{Reader, Writer};
use crate::CoSimModel;

/// Where the variable of one table row lives in a model `M`. A settable variable (input or
/// parameter) has a getter and a setter of the same field; a computed one (output, local)
/// only a getter. [`field!`](crate::field) writes the settable pairs.
pub enum Access<M> {
    Real {
        get: fn(&M) -> f64,
        set: fn(&mut M, f64),
    },
    RealOf(fn(&M) -> f64),
    Integer {
        get: fn(&M) -> i32,
        set: fn(&mut M, i32),
    },
    IntegerOf(fn(&M) -> i32),
    Boolean {
        get: fn(&M) -> bool,
        set: fn(&mut M, bool),
    },
    BooleanOf(fn(&M) -> bool),
}

// By hand: a derive would ask `M: Clone` (the variants hold only function pointers).
impl<M> Clone for Access<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Access<M> {}

/// `field!(Real, a.b[0])`: the [`Access`] of the settable field `model.a.b[0]` (a getter
/// reading it and a setter writing it); `Integer` and `Boolean` likewise.
#[macro_export]
macro_rules! field {
    ($kind:ident, $($place:tt)+) => {
        $crate::access::Access::$kind {
            get: |m| m.$($place)+,
            set: |m, v| m.$($place)+ = v,
        }
    };
}

/// The getter of `vr` if it is a Real.
pub fn real<M: CoSimModel>(vr: u32) -> Option<fn(&M) -> f64> {
    match M::access(vr)? {
        Access::Real { get, .. } | Access::RealOf(get) => Some(get),
        _ => None,
    }
}

/// The getter of `vr` if it is an Integer.
pub fn integer<M: CoSimModel>(vr: u32) -> Option<fn(&M) -> i32> {
    match M::access(vr)? {
        Access::Integer { get, .. } | Access::IntegerOf(get) => Some(get),
        _ => None,
    }
}

/// The getter of `vr` if it is a Boolean.
pub fn boolean<M: CoSimModel>(vr: u32) -> Option<fn(&M) -> bool> {
    match M::access(vr)? {
        Access::Boolean { get, .. } | Access::BooleanOf(get) => Some(get),
        _ => None,
    }
}

/// The first computed Real (output or local) of `model` that is not finite, as "name =
/// value"; None when all are finite. Formats nothing unless it finds one, so a step may call
/// it without allocating (docs/fmi-conformance.md, "Real-time use").
pub fn first_non_finite<M: CoSimModel>(model: &M) -> Option<String> {
    M::variables()
        .iter()
        .filter(|v| matches!(v.causality, Causality::Output | Causality::Local))
        .find_map(|v| {
            let value = real::<M>(v.value_reference)?(model);
            (!value.is_finite()).then(|| format!("{} = {value}", v.name))
        })
}

/// A value the importer sets, with its base type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    fn kind(self) -> &'static str {
        match self {
            Value::Real(_) => "Real",
            Value::Integer(_) => "Integer",
            Value::Boolean(_) => "Boolean",
        }
    }
}

/// Sets `vr` to `value` through its row's setter, then asks [`CoSimModel::check_set`]; a
/// refused value is set back to the variable's value before the call (through the same
/// setter: no copy of the model, so an input set at every step costs one field write).
pub fn set<M: CoSimModel>(model: &mut M, vr: u32, value: Value) -> Result<(), String> {
    match (M::access(vr), value) {
        (Some(Access::Real { get, set }), Value::Real(v)) => put(model, vr, get, set, v),
        (Some(Access::Integer { get, set }), Value::Integer(v)) => put(model, vr, get, set, v),
        (Some(Access::Boolean { get, set }), Value::Boolean(v)) => put(model, vr, get, set, v),
        _ => Err(format!(
            "value reference {vr} is not a settable {}",
            value.kind()
        )),
    }
}

fn put<M: CoSimModel, T: Copy>(
    model: &mut M,
    vr: u32,
    get: fn(&M) -> T,
    set: fn(&mut M, T),
    value: T,
) -> Result<(), String> {
    let before = get(model);
    set(model, value);
    model.check_set(vr).inspect_err(|_| set(model, before))
}

/// `model` with every settable row at its table start value (a row without one keeps the
/// field's value): the defaults of a model's `new()` come from the table.
pub fn with_starts<M: CoSimModel>(mut model: M) -> M {
    for row in M::variables() {
        let Some(start) = row.start else { continue };
        match M::access(row.value_reference) {
            Some(Access::Real { set, .. }) => set(&mut model, start),
            Some(Access::Integer { set, .. }) => set(&mut model, start as i32),
            Some(Access::Boolean { set, .. }) => set(&mut model, start != 0.0),
            _ => {}
        }
    }
    model
}

/// Appends every settable variable (inputs and parameters: the rows with a setter), in table
/// order, to a model's FMU-state bytes: a new variable needs no change of the layout code
/// (the model's `STATE_VERSION` still changes when the table's settable rows do).
pub fn write_settable<M: CoSimModel>(model: &M, w: &mut Writer) {
    for row in M::variables() {
        match M::access(row.value_reference) {
            Some(Access::Real { get, .. }) => w.f64(get(model)),
            Some(Access::Integer { get, .. }) => w.u32(get(model) as u32),
            Some(Access::Boolean { get, .. }) => w.bool(get(model)),
            _ => {}
        }
    }
}

/// Reads back what [`write_settable`] wrote, into `model`.
pub fn read_settable<M: CoSimModel>(model: &mut M, r: &mut Reader) -> Result<(), String> {
    for row in M::variables() {
        match M::access(row.value_reference) {
            Some(Access::Real { set, .. }) => set(model, r.f64(row.name)?),
            Some(Access::Integer { set, .. }) => set(model, r.u32(row.name)? as i32),
            Some(Access::Boolean { set, .. }) => set(model, r.bool(row.name)?),
            _ => {}
        }
    }
    Ok(())
}

/// The rows of `M`'s table whose accessor does not fit them, each as "name: why" (empty when
/// all fit): every row has one, of its base type (Integer for an enumeration), with a setter
/// exactly when the importer may set it (an input, a parameter or an output with
/// initial="exact"). For a model's own test.
pub fn misfits<M: CoSimModel>() -> Vec<String> {
    misfits_of(M::variables(), M::access)
}

/// [`misfits`] of the rows `variables` with the accessors `access`.
pub fn misfits_of<M>(
    variables: &[model_description::Variable],
    access: impl Fn(u32) -> Option<Access<M>>,
) -> Vec<String> {
    let mut misfits = Vec::new();
    for row in variables {
        let Some(access) = access(row.value_reference) else {
            misfits.push(format!("{}: no accessor", row.name));
            continue;
        };
        let (base_type, settable) = match access {
            Access::Real { .. } => (BaseType::Real, true),
            Access::RealOf(_) => (BaseType::Real, false),
            Access::Integer { .. } => (BaseType::Integer, true),
            Access::IntegerOf(_) => (BaseType::Integer, false),
            Access::Boolean { .. } => (BaseType::Boolean, true),
            Access::BooleanOf(_) => (BaseType::Boolean, false),
        };
        let row_type = match row.base_type {
            BaseType::Enumeration(_) => BaseType::Integer,
            other => other,
        };
        if row_type != base_type {
            misfits.push(format!(
                "{}: a {base_type:?} accessor on a {row_type:?} row",
                row.name
            ));
        }
        // An output with initial="exact" (a continuous state's start) is settable before
        // initialization (FMI 2.0.4 section 4.2.4; `setting::settable`).
        let exact_output = row.causality == Causality::Output
            && row.effective_initial() == Some(model_description::Initial::Exact);
        let importer_sets =
            matches!(row.causality, Causality::Input | Causality::Parameter) || exact_output;
        if settable != importer_sets {
            misfits.push(format!(
                "{}: a {} accessor on a {:?} row",
                row.name,
                if settable { "settable" } else { "read-only" },
                row.causality
            ));
        }
    }
    misfits
}

#[cfg(test)]
mod tests;
