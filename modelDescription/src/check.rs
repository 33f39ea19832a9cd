//! Semantic checks of a variable table against the rules of FMI 2.0 (and docs/fmi-conformance.md).

use std::collections::{HashMap, HashSet};

use crate::{
    fmi3, BaseType, Causality, Dependencies, Enumeration, Initial, ModelInfo, Unit, Variability,
    Variable,
};

/// Checks a complete FMU interface; `Err` lists every violation found, one per line, each
/// naming the variable (or type) and the rule.
///
/// Rules: the legal causality/variability/initial combinations of FMI 2.0 section 2.2.7;
/// unique, well-formed names and unique value references (one numbering space for all base
/// types); inputs have a start and no `initial`; `initial="calculated"` has no start, exact
/// and approx have one; only Reals are continuous; units are defined (and only on Reals);
/// `min <= start <= max`; enumeration starts are items of their enumeration; output
/// dependencies name inputs (or Model Exchange states); the standard log categories exist.
pub fn check_table(
    info: &ModelInfo,
    variables: &[Variable],
    enumerations: &[Enumeration],
    units: &[Unit],
) -> Result<(), String> {
    let mut errors = Vec::new();

    check_info(info, &mut errors);

    let mut unit_names = HashSet::new();
    for unit in units {
        if unit.name.is_empty() || !unit_names.insert(unit.name) {
            errors.push(format!("unit '{}': empty or defined twice", unit.name));
        }
    }
    for real_type in info.real_types {
        if !unit_names.contains(real_type.unit) {
            errors.push(format!(
                "type '{}': unit '{}' is not in the unit table",
                real_type.name, real_type.unit
            ));
        }
    }

    let mut type_names = HashSet::new();
    for t in info.real_types.iter().map(|t| t.name) {
        if !type_names.insert(t) {
            errors.push(format!("type '{t}': declared twice"));
        }
    }
    for enumeration in enumerations {
        if !type_names.insert(enumeration.name) {
            errors.push(format!("type '{}': declared twice", enumeration.name));
        }
        if enumeration.items.is_empty() {
            errors.push(format!("enumeration '{}': has no items", enumeration.name));
        }
        let mut item_names = HashSet::new();
        let mut item_values = HashSet::new();
        for (name, value, _) in enumeration.items {
            if !item_names.insert(*name) || !item_values.insert(*value) {
                errors.push(format!(
                    "enumeration '{}': item '{name}' = {value} repeats a name or value",
                    enumeration.name
                ));
            }
        }
    }

    let mut names = HashSet::new();
    let mut by_vr: HashMap<u32, &Variable> = HashMap::new();
    for v in variables {
        if !names.insert(v.name) {
            errors.push(format!("'{}': name used twice", v.name));
        }
        if let Some(other) = by_vr.insert(v.value_reference, v) {
            errors.push(format!(
                "'{}': value reference {} already used by '{}'",
                v.name, v.value_reference, other.name
            ));
        }
        check_variable(v, enumerations, &unit_names, &mut errors);
    }

    let state_vrs: HashSet<u32> = if info.model_exchange.is_some() {
        info.continuous_states.iter().map(|s| s.state).collect()
    } else {
        HashSet::new()
    };
    for v in variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        if let Dependencies::Only(vrs) = v.dependencies {
            for vr in vrs {
                match by_vr.get(vr) {
                    Some(d) if d.causality == Causality::Input || state_vrs.contains(vr) => {}
                    Some(d) => errors.push(format!(
                        "'{}': depends on '{}' (vr {vr}), which is neither an input nor a state",
                        v.name, d.name
                    )),
                    None => errors.push(format!(
                        "'{}': depends on value reference {vr}, which no variable has",
                        v.name
                    )),
                }
            }
        }
    }

    if info.model_exchange.is_some() {
        for s in info.continuous_states {
            for (role, vr) in [("state", s.state), ("derivative", s.derivative)] {
                match by_vr.get(&vr) {
                    Some(v)
                        if v.base_type == BaseType::Real
                            && v.variability == Variability::Continuous => {}
                    _ => errors.push(format!(
                        "continuous state: {role} value reference {vr} is not a continuous Real"
                    )),
                }
            }
        }
    }

    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors.join("\n"))
    }
}

fn check_info(info: &ModelInfo, errors: &mut Vec<String>) {
    let id = info.model_identifier;
    let c_identifier = id
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !c_identifier {
        errors.push(format!("modelIdentifier '{id}': not a C identifier"));
    }
    if info.model_name.is_empty() {
        errors.push("modelName: empty".to_string());
    }
    if info.co_simulation.is_none() && info.model_exchange.is_none() {
        errors.push("neither Co-Simulation nor Model Exchange is enabled".to_string());
    }
    let e = &info.default_experiment;
    if !(e.start_time < e.stop_time && e.step_size > 0.0 && e.tolerance > 0.0) {
        errors.push(format!("DefaultExperiment: inconsistent {e:?}"));
    }
    for standard in crate::STANDARD_LOG_CATEGORIES {
        if !info.log_categories.iter().any(|c| c.name == standard.name) {
            errors.push(format!("log category '{}': missing", standard.name));
        }
    }
}

/// A structured name of FMI 2.0 section 2.2.9 in the subset this project uses:
/// dot-separated identifiers (letters, digits, `_`), each starting with a letter or `_`, or
/// the derivative `der(name)` of such a name (the grammar's `"der(" name ["," unsignedInteger]
/// ")"`; the order is written only when it is above 1).
fn is_structured_name(name: &str) -> bool {
    if let Some(inner) = name.strip_prefix("der(").and_then(|n| n.strip_suffix(')')) {
        let (of, order) = match inner.split_once(',') {
            Some((of, order)) => (of, Some(order)),
            None => (inner, None),
        };
        let order_ok = order.is_none_or(|o| {
            !o.is_empty() && o.chars().all(|c| c.is_ascii_digit()) && !o.starts_with('0')
        });
        return order_ok && is_dotted_name(of);
    }
    is_dotted_name(name)
}

fn is_dotted_name(name: &str) -> bool {
    !name.is_empty()
        && name.split('.').all(|part| {
            part.chars()
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                && part.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        })
}

fn check_variable(
    v: &Variable,
    enumerations: &[Enumeration],
    unit_names: &HashSet<&str>,
    errors: &mut Vec<String>,
) {
    let mut fail =
        |rule: String| errors.push(format!("'{}' (vr {}): {rule}", v.name, v.value_reference));

    if !is_structured_name(v.name) {
        fail("not a structured name (dot-separated identifiers)".to_string());
    }
    if v.description.trim().is_empty() {
        fail("has no description".to_string());
    }

    // FMI 2.0 section 2.2.7: which (causality, variability) pairs are legal, and the
    // `initial` values each allows.
    use Causality as C;
    use Initial as I;
    use Variability as V;
    let allowed_initial: Option<&[Initial]> = match (v.causality, v.variability) {
        (C::Output | C::Local, V::Constant) => Some(&[I::Unset, I::Exact]), // (A)
        (C::Parameter, V::Fixed | V::Tunable) => Some(&[I::Unset, I::Exact]), // (B)
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => {
            Some(&[I::Unset, I::Approx, I::Calculated]) // (C)
        }
        (C::Input, V::Discrete | V::Continuous) => Some(&[I::Unset]), // (D)
        (C::Output | C::Local, V::Discrete | V::Continuous) => {
            Some(&[I::Unset, I::Exact, I::Approx, I::Calculated]) // (E)
        }
        (C::Independent, V::Continuous) => Some(&[I::Unset]), // (F)
        _ => None,
    };
    match allowed_initial {
        None => fail(format!(
            "causality {} with variability {} is not allowed",
            v.causality.as_str(),
            v.variability.as_str()
        )),
        Some(allowed) if !allowed.contains(&v.initial) => fail(format!(
            "initial {} is not allowed for causality {} with variability {}",
            v.initial.as_str().unwrap_or("(unset)"),
            v.causality.as_str(),
            v.variability.as_str()
        )),
        Some(_) => {}
    }

    match (v.causality, v.effective_initial(), v.start) {
        (C::Input, _, None) => fail("an input needs a start value".to_string()),
        (C::Independent, _, Some(_)) => {
            fail("the independent variable has no start value".to_string())
        }
        (_, Some(I::Calculated), Some(_)) => {
            fail("initial=\"calculated\" must not have a start value".to_string())
        }
        (_, Some(I::Exact | I::Approx), None) => {
            fail("initial exact or approx needs a start value".to_string())
        }
        _ => {}
    }
    if v.causality == C::Independent
        && (v.base_type != BaseType::Real || v.variability != V::Continuous)
    {
        fail("the independent variable must be a continuous Real".to_string());
    }

    if v.variability == V::Continuous && v.base_type != BaseType::Real {
        fail("only Real variables can be continuous".to_string());
    }

    match (v.base_type, v.unit) {
        (BaseType::Real, Some(unit)) if !unit_names.contains(unit) => {
            fail(format!("unit '{unit}' is not in the unit table"))
        }
        (BaseType::Real, _) => {}
        (_, Some(unit)) => fail(format!("unit '{unit}' on a variable that is not Real")),
        (_, None) => {}
    }
    if v.base_type != BaseType::Real && v.nominal.is_some() {
        fail("nominal on a variable that is not Real".to_string());
    }
    if let Some(nominal) = v.nominal {
        if !(nominal > 0.0 && nominal.is_finite()) {
            fail(format!("nominal {nominal} must be positive and finite"));
        }
    }

    for (what, value) in [("start", v.start), ("min", v.min), ("max", v.max)] {
        if let Some(x) = value {
            if !x.is_finite() {
                fail(format!("{what} {x} is not finite"));
            } else if v.base_type != BaseType::Real && x.fract() != 0.0 {
                fail(format!("{what} {x} is not a whole number"));
            }
        }
    }
    if let (Some(min), Some(max)) = (v.min, v.max) {
        if min > max {
            fail(format!("min {min} > max {max}"));
        }
    }
    if let Some(start) = v.start {
        if v.min.is_some_and(|min| start < min) || v.max.is_some_and(|max| start > max) {
            fail(format!("start {start} is outside [min, max]"));
        }
    }

    match v.base_type {
        BaseType::Boolean => {
            if v.start.is_some_and(|s| s != 0.0 && s != 1.0) {
                fail("a Boolean start must be 0 or 1".to_string());
            }
            if v.min.is_some() || v.max.is_some() {
                fail("a Boolean has no min or max".to_string());
            }
        }
        BaseType::Enumeration(index) => match enumerations.get(index) {
            None => fail(format!("enumeration type {index} does not exist")),
            Some(e) => {
                if let Some(start) = v.start {
                    if !e
                        .items
                        .iter()
                        .any(|(_, value, _)| f64::from(*value) == start)
                    {
                        fail(format!("start {start} is no item of '{}'", e.name));
                    }
                }
            }
        },
        BaseType::Real | BaseType::Integer => {}
    }
}

/// [`check_table`], plus what the FMI 3.0 description of the same table needs
/// (docs/fmi-conformance.md, "FMI 3.0"): the value references and names the FMI 3.0 writer
/// adds are free (no row uses [`fmi3::TIME_VALUE_REFERENCE`] or a value reference from
/// [`fmi3::EVENT_INDICATOR_BASE`] on, none is named `time` or like an event indicator, no row is
/// the independent variable: the writer declares `time`); a Model Exchange FMU names each of its
/// `numberOfEventIndicators` indicators with a unique structured name and a description;
/// Integers fit the `Int32` they become.
pub fn check_table_fmi3(
    info: &ModelInfo,
    variables: &[Variable],
    enumerations: &[Enumeration],
    units: &[Unit],
) -> Result<(), String> {
    let event_indicators = info.event_indicators;
    let mut errors: Vec<String> = match check_table(info, variables, enumerations, units) {
        Ok(()) => Vec::new(),
        Err(e) => e.lines().map(str::to_string).collect(),
    };

    let indicator_names: HashSet<&str> = event_indicators.iter().map(|e| e.name).collect();
    for v in variables {
        let mut fail =
            |rule: String| errors.push(format!("'{}' (vr {}): {rule}", v.name, v.value_reference));
        if v.value_reference == fmi3::TIME_VALUE_REFERENCE {
            fail(format!(
                "value reference {} is the FMI 3.0 independent variable time's",
                fmi3::TIME_VALUE_REFERENCE
            ));
        }
        if v.value_reference >= fmi3::EVENT_INDICATOR_BASE {
            fail(format!(
                "value references from {} on are the FMI 3.0 event indicators'",
                fmi3::EVENT_INDICATOR_BASE
            ));
        }
        if v.name == "time" || indicator_names.contains(v.name) {
            fail("the FMI 3.0 description declares a variable of that name".to_string());
        }
        if v.causality == Causality::Independent {
            fail("the FMI 3.0 description declares the independent variable time".to_string());
        }
        if v.base_type == BaseType::Integer {
            for (what, value) in [("start", v.start), ("min", v.min), ("max", v.max)] {
                if value.is_some_and(|x| x < f64::from(i32::MIN) || x > f64::from(i32::MAX)) {
                    fail(format!("{what} does not fit the Int32 of FMI 3.0"));
                }
            }
        }
    }

    let expected = if info.model_exchange.is_some() {
        info.number_of_event_indicators as usize
    } else {
        0
    };
    if event_indicators.len() != expected {
        errors.push(format!(
            "event indicators: {} named (ModelInfo::event_indicators) but the FMI \
             3.0 description needs {expected} (numberOfEventIndicators {} with{} Model Exchange)",
            event_indicators.len(),
            info.number_of_event_indicators,
            if info.model_exchange.is_some() {
                ""
            } else {
                "out"
            }
        ));
    }
    let mut seen = HashSet::new();
    for (i, e) in event_indicators.iter().enumerate() {
        if !is_structured_name(e.name) || !seen.insert(e.name) {
            errors.push(format!(
                "event indicator {i} '{}': not a structured name, or used twice",
                e.name
            ));
        }
        if e.description.trim().is_empty() {
            errors.push(format!(
                "event indicator {i} '{}': has no description",
                e.name
            ));
        }
    }

    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors.join("\n"))
    }
}

#[cfg(test)]
mod name_tests {
    use super::is_structured_name;

    #[test]
    fn structured_names_and_their_derivatives() {
        for good in ["rotor.x", "_a.b1", "der(rotor.x)", "der(energy.friction,2)"] {
            assert!(is_structured_name(good), "{good}");
        }
        for bad in [
            "",
            "rotor.",
            "1x",
            "der()",
            "der(rotor.x",
            "der(rotor.x,0)",
            "der(rotor.x,)",
            "der(der(x))",
            "rotor x",
        ] {
            assert!(!is_structured_name(bad), "{bad}");
        }
    }
}
