//! The value-reference index of a model's variable table: `(type, value reference) →
//! variable`, and the way every message names a variable.

use model_description::{BaseType, Variable};

/// The FMI base types as far as value references are concerned (enumerations are Integers;
/// each type has its own value-reference space).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum ValueType {
    Real,
    Integer,
    Boolean,
    String,
}

impl ValueType {
    pub fn of(base_type: BaseType) -> Self {
        match base_type {
            BaseType::Real => ValueType::Real,
            BaseType::Integer | BaseType::Enumeration(_) => ValueType::Integer,
            BaseType::Boolean => ValueType::Boolean,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            ValueType::Real => "Real",
            ValueType::Integer => "Integer",
            ValueType::Boolean => "Boolean",
            ValueType::String => "String",
        }
    }
}

/// `(type, value reference) → variable`, sorted for binary search. With aliases (several
/// variables sharing a value reference) the first in table order wins.
pub struct VariableIndex {
    variables: &'static [Variable],
    sorted: Vec<(ValueType, u32, usize)>,
}

impl VariableIndex {
    pub fn new(variables: &'static [Variable]) -> Self {
        let mut sorted: Vec<_> = variables
            .iter()
            .enumerate()
            .map(|(i, v)| (ValueType::of(v.base_type), v.value_reference, i))
            .collect();
        sorted.sort();
        VariableIndex { variables, sorted }
    }

    pub fn find(&self, value_type: ValueType, vr: u32) -> Option<&'static Variable> {
        let start = self
            .sorted
            .partition_point(|&(t, r, _)| (t, r) < (value_type, vr));
        match self.sorted.get(start) {
            Some(&(t, r, i)) if t == value_type && r == vr => Some(&self.variables[i]),
            _ => None,
        }
    }

    /// The variable, or a message that says no variable of that type has `vr` (mentioning a
    /// variable of another type with that value reference, a likely mix-up).
    pub fn lookup(&self, value_type: ValueType, vr: u32) -> Result<&'static Variable, String> {
        self.find(value_type, vr).ok_or_else(|| {
            let mut message = format!(
                "unknown value reference {vr}: no {} variable has it",
                value_type.name()
            );
            if let Some(other) = self.variables.iter().find(|v| v.value_reference == vr) {
                message += &format!(
                    " (vr {vr} is the {} variable '{}')",
                    ValueType::of(other.base_type).name(),
                    other.name
                );
            }
            message
        })
    }
}

/// `variable 'name' (vr 3)`, the way every message names a variable.
pub fn describe(variable: &Variable) -> String {
    format!(
        "variable '{}' (vr {})",
        variable.name, variable.value_reference
    )
}
