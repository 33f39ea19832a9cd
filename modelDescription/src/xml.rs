//! The modelDescription.xml writer (quick-xml events, two-space indentation).

use std::collections::HashMap;
use std::io;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use crate::{BaseType, Causality, Dependencies, Enumeration, Initial, ModelInfo, Unit, Variable};

/// Renders the complete modelDescription.xml of an FMU.
///
/// The `guid` is [`crate::interface_guid`] of the table (the one the library checks);
/// `generation_time` is the `generationDateAndTime` attribute (see
/// [`crate::generation_date_and_time`]). The table is expected to have passed
/// [`crate::check_table`].
pub fn model_description_xml(
    info: &ModelInfo,
    variables: &[Variable],
    enumerations: &[Enumeration],
    units: &[Unit],
    generation_time: &str,
) -> String {
    let guid = crate::interface_guid(info, variables, enumerations, units);
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_document(
        &mut writer,
        info,
        variables,
        enumerations,
        units,
        guid.as_str(),
        generation_time,
    )
    .expect("writing XML into memory cannot fail");
    let mut xml = String::from_utf8(writer.into_inner()).expect("the writer emits UTF-8");
    xml.push('\n');
    xml
}

/// A number as an XML attribute: the shortest text that reads back to the same `f64`, in
/// exponent form for very small or large magnitudes (`2.92e-5`, not `0.0000292`).
pub(crate) fn format_real(value: f64) -> String {
    let magnitude = value.abs();
    if value == 0.0 || (1e-3..1e7).contains(&magnitude) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

pub(crate) fn format_bool(value: bool) -> &'static str {
    if value {
        "true"
    } else {
        "false"
    }
}

pub(crate) type XmlWriter = Writer<Vec<u8>>;

pub(crate) fn empty(writer: &mut XmlWriter, element: BytesStart) -> io::Result<()> {
    writer.write_event(Event::Empty(element))
}

pub(crate) fn start(writer: &mut XmlWriter, element: BytesStart) -> io::Result<()> {
    writer.write_event(Event::Start(element))
}

pub(crate) fn end(writer: &mut XmlWriter, name: &str) -> io::Result<()> {
    writer.write_event(Event::End(BytesEnd::new(name)))
}

/// An interface-type element (`ModelExchange`, `CoSimulation`) with its `modelIdentifier`.
pub(crate) fn interface_element<'a>(name: &'a str, info: &ModelInfo) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    e.push_attribute(("modelIdentifier", info.model_identifier));
    e
}

/// Capability flags as `"true"`/`"false"` attributes, in the order given.
pub(crate) fn push_flags(e: &mut BytesStart, flags: &[(&str, bool)]) {
    for &(name, value) in flags {
        e.push_attribute((name, format_bool(value)));
    }
}

/// The FMI 2.0 capability flags both interface types have (`$c`: their capabilities), in the
/// standard's order.
macro_rules! shared_flags {
    ($c:expr) => {
        [
            (
                "canBeInstantiatedOnlyOncePerProcess",
                $c.can_be_instantiated_only_once_per_process,
            ),
            (
                "canNotUseMemoryManagementFunctions",
                $c.can_not_use_memory_management_functions,
            ),
            ("canGetAndSetFMUstate", $c.can_get_and_set_fmu_state),
            ("canSerializeFMUstate", $c.can_serialize_fmu_state),
            (
                "providesDirectionalDerivative",
                $c.provides_directional_derivative,
            ),
        ]
    };
}

/// The declared type a Real of unit `unit` refers to: the first of the table with that unit.
pub(crate) fn declared_real_type(info: &ModelInfo, unit: &str) -> Option<&'static str> {
    info.real_types
        .iter()
        .find(|t| t.unit == unit)
        .map(|t| t.name)
}

/// A variable's element (`ScalarVariable`; FMI 3.0: the element of its type) with the
/// attributes every variable starts with in both versions: name, valueReference,
/// description, causality, variability and, where the table sets it, initial.
pub(crate) fn variable_element<'a>(element: &'a str, v: &Variable) -> BytesStart<'a> {
    let mut e = BytesStart::new(element);
    e.push_attribute(("name", v.name));
    e.push_attribute(("valueReference", v.value_reference.to_string().as_str()));
    e.push_attribute(("description", v.description));
    e.push_attribute(("causality", v.causality.as_str()));
    e.push_attribute(("variability", v.variability.as_str()));
    if let Some(initial) = v.initial.as_str() {
        e.push_attribute(("initial", initial));
    }
    e
}

/// The attributes of a variable's type, the same in both versions and in this order:
/// declaredType, unit, start, `derivative` (what the version's attribute says: FMI 2.0 the
/// state's index, FMI 3.0 its value reference), min, max and nominal, each where the table
/// sets it (Integers and Enumerations as whole numbers, Booleans `true`/`false`).
pub(crate) fn type_attributes(
    v: &Variable,
    info: &ModelInfo,
    enumerations: &[Enumeration],
    derivative: Option<String>,
) -> Vec<(&'static str, String)> {
    let declared_type = match v.base_type {
        BaseType::Real => v.unit.and_then(|unit| declared_real_type(info, unit)),
        BaseType::Enumeration(e) => Some(enumerations.get(e).map_or("", |e| e.name)),
        BaseType::Integer | BaseType::Boolean => None,
    };
    let (real, boolean) = (
        v.base_type == BaseType::Real,
        v.base_type == BaseType::Boolean,
    );
    let format: fn(f64) -> String = match v.base_type {
        BaseType::Real => format_real,
        BaseType::Integer | BaseType::Enumeration(_) => |x| format!("{}", x as i64),
        BaseType::Boolean => |x| format_bool(x != 0.0).to_string(),
    };
    // A Real has a unit, a derivative and a nominal; a Boolean only a start.
    let attributes = [
        ("declaredType", declared_type.map(str::to_string)),
        ("unit", v.unit.filter(|_| real).map(str::to_string)),
        ("start", v.start.map(format)),
        ("derivative", derivative.filter(|_| real)),
        ("min", v.min.filter(|_| !boolean).map(format)),
        ("max", v.max.filter(|_| !boolean).map(format)),
        ("nominal", v.nominal.filter(|_| real).map(format)),
    ];
    attributes
        .into_iter()
        .filter_map(|(name, value)| Some((name, value?)))
        .collect()
}

/// An enumeration's `Item` elements.
pub(crate) fn write_items(writer: &mut XmlWriter, enumeration: &Enumeration) -> io::Result<()> {
    for (name, value, description) in enumeration.items {
        let mut item = BytesStart::new("Item");
        item.push_attribute(("name", *name));
        item.push_attribute(("value", value.to_string().as_str()));
        item.push_attribute(("description", *description));
        empty(writer, item)?;
    }
    Ok(())
}

/// 1-based indices of the variables in ModelVariables order, by value reference.
fn indices(variables: &[Variable]) -> HashMap<u32, usize> {
    variables
        .iter()
        .enumerate()
        .map(|(i, v)| (v.value_reference, i + 1))
        .collect()
}

fn write_document(
    writer: &mut XmlWriter,
    info: &ModelInfo,
    variables: &[Variable],
    enumerations: &[Enumeration],
    units: &[Unit],
    guid: &str,
    generation_time: &str,
) -> io::Result<()> {
    writer.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;

    let event_indicators = info.number_of_event_indicators.to_string();
    let mut root = root_element(info, "2.0", ("guid", guid), generation_time);
    if info.model_exchange.is_some() {
        root.push_attribute(("numberOfEventIndicators", event_indicators.as_str()));
    }
    start(writer, root)?;

    if let Some(me) = &info.model_exchange {
        let mut e = interface_element("ModelExchange", info);
        let completed = me.completed_integrator_step_not_needed;
        push_flags(&mut e, &[("completedIntegratorStepNotNeeded", completed)]);
        push_flags(&mut e, &shared_flags!(me));
        empty(writer, e)?;
    }

    if let Some(cs) = &info.co_simulation {
        let order = cs.max_output_derivative_order.to_string();
        let mut e = interface_element("CoSimulation", info);
        push_flags(
            &mut e,
            &[
                (
                    "canHandleVariableCommunicationStepSize",
                    cs.can_handle_variable_communication_step_size,
                ),
                ("canInterpolateInputs", cs.can_interpolate_inputs),
            ],
        );
        e.push_attribute(("maxOutputDerivativeOrder", order.as_str()));
        push_flags(
            &mut e,
            &[("canRunAsynchronuously", cs.can_run_asynchronuously)],
        );
        push_flags(&mut e, &shared_flags!(cs));
        empty(writer, e)?;
    }

    write_units(writer, units)?;
    write_type_definitions(writer, info, enumerations)?;

    write_categories_and_experiment(writer, info, |d| d.to_string())?;

    write_variables(writer, info, variables, enumerations)?;
    write_model_structure(writer, info, variables)?;

    end(writer, "fmiModelDescription")
}

/// The root element's attributes both versions share: `fmiVersion` `version`, the interface's
/// identity, `token` (FMI 2.0 `guid`, FMI 3.0 `instantiationToken`) and the generation.
pub(crate) fn root_element<'a>(
    info: &'a ModelInfo,
    version: &'a str,
    token: (&'a str, &'a str),
    generation_time: &'a str,
) -> BytesStart<'a> {
    let mut root = BytesStart::new("fmiModelDescription");
    root.push_attribute(("fmiVersion", version));
    root.push_attribute(("modelName", info.model_name));
    root.push_attribute(token);
    root.push_attribute(("description", info.description));
    root.push_attribute(("author", info.author));
    root.push_attribute(("version", info.version));
    if !info.copyright.is_empty() {
        root.push_attribute(("copyright", info.copyright));
    }
    if !info.license.is_empty() {
        root.push_attribute(("license", info.license));
    }
    root.push_attribute(("generationTool", info.generation_tool));
    root.push_attribute(("generationDateAndTime", generation_time));
    root.push_attribute(("variableNamingConvention", "structured"));
    root
}

/// `LogCategories` (each description in the version's words, `wording`) and
/// `DefaultExperiment`, the same in both versions.
pub(crate) fn write_categories_and_experiment(
    writer: &mut XmlWriter,
    info: &ModelInfo,
    wording: fn(&str) -> String,
) -> io::Result<()> {
    if !info.log_categories.is_empty() {
        start(writer, BytesStart::new("LogCategories"))?;
        for category in info.log_categories {
            let mut e = BytesStart::new("Category");
            e.push_attribute(("name", category.name));
            e.push_attribute(("description", wording(category.description).as_str()));
            empty(writer, e)?;
        }
        end(writer, "LogCategories")?;
    }

    let experiment = &info.default_experiment;
    let mut e = BytesStart::new("DefaultExperiment");
    for (name, value) in [
        ("startTime", experiment.start_time),
        ("stopTime", experiment.stop_time),
        ("stepSize", experiment.step_size),
        ("tolerance", experiment.tolerance),
    ] {
        e.push_attribute((name, format_real(value).as_str()));
    }
    empty(writer, e)
}

pub(crate) fn write_units(writer: &mut XmlWriter, units: &[Unit]) -> io::Result<()> {
    if units.is_empty() {
        return Ok(());
    }
    const BASE_NAMES: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
    start(writer, BytesStart::new("UnitDefinitions"))?;
    for unit in units {
        let mut e = BytesStart::new("Unit");
        e.push_attribute(("name", unit.name));
        match unit.base {
            None => empty(writer, e)?,
            Some(exponents) => {
                start(writer, e)?;
                let mut base = BytesStart::new("BaseUnit");
                for (name, exponent) in BASE_NAMES.iter().zip(exponents) {
                    if exponent != 0 {
                        base.push_attribute((*name, exponent.to_string().as_str()));
                    }
                }
                empty(writer, base)?;
                end(writer, "Unit")?;
            }
        }
    }
    end(writer, "UnitDefinitions")
}

fn write_type_definitions(
    writer: &mut XmlWriter,
    info: &ModelInfo,
    enumerations: &[Enumeration],
) -> io::Result<()> {
    if info.real_types.is_empty() && enumerations.is_empty() {
        return Ok(());
    }
    start(writer, BytesStart::new("TypeDefinitions"))?;
    for real in info.real_types {
        let mut e = BytesStart::new("SimpleType");
        e.push_attribute(("name", real.name));
        start(writer, e)?;
        let mut r = BytesStart::new("Real");
        r.push_attribute(("quantity", real.quantity));
        r.push_attribute(("unit", real.unit));
        empty(writer, r)?;
        end(writer, "SimpleType")?;
    }
    for enumeration in enumerations {
        let mut e = BytesStart::new("SimpleType");
        e.push_attribute(("name", enumeration.name));
        e.push_attribute(("description", enumeration.description));
        start(writer, e)?;
        start(writer, BytesStart::new("Enumeration"))?;
        write_items(writer, enumeration)?;
        end(writer, "Enumeration")?;
        end(writer, "SimpleType")?;
    }
    end(writer, "TypeDefinitions")
}

fn write_variables(
    writer: &mut XmlWriter,
    info: &ModelInfo,
    variables: &[Variable],
    enumerations: &[Enumeration],
) -> io::Result<()> {
    let index = indices(variables);
    // derivative variable -> 1-based index of its state (Model Exchange only)
    let derivative_of: HashMap<u32, usize> = if info.model_exchange.is_some() {
        info.continuous_states
            .iter()
            .filter_map(|s| index.get(&s.state).map(|&i| (s.derivative, i)))
            .collect()
    } else {
        HashMap::new()
    };

    start(writer, BytesStart::new("ModelVariables"))?;
    for (i, v) in variables.iter().enumerate() {
        let sv = variable_element("ScalarVariable", v);
        writer.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " index {} ",
            i + 1
        ))))?;
        start(writer, sv)?;

        let element = match v.base_type {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Enumeration(_) => "Enumeration",
            BaseType::Boolean => "Boolean",
        };
        let derivative = derivative_of.get(&v.value_reference).map(usize::to_string);
        let mut typed = BytesStart::new(element);
        for (name, value) in &type_attributes(v, info, enumerations, derivative) {
            typed.push_attribute((*name, value.as_str()));
        }
        empty(writer, typed)?;
        end(writer, "ScalarVariable")?;
    }
    end(writer, "ModelVariables")
}

/// The 1-based indices of ModelStructure/InitialUnknowns (FMI 2.0.4 section 2.2.8): outputs
/// with `initial` approx or calculated, calculated parameters, and (with Model Exchange) the
/// continuous states and state derivatives with `initial` approx or calculated. Ascending.
pub(crate) fn initial_unknowns(info: &ModelInfo, variables: &[Variable]) -> Vec<usize> {
    let states_and_derivatives: Vec<u32> = if info.model_exchange.is_some() {
        info.continuous_states
            .iter()
            .flat_map(|s| [s.state, s.derivative])
            .collect()
    } else {
        Vec::new()
    };
    let not_exact = |v: &Variable| {
        matches!(
            v.effective_initial(),
            Some(Initial::Approx) | Some(Initial::Calculated)
        )
    };
    let mut unknowns: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| match v.causality {
            Causality::Output => not_exact(v),
            Causality::CalculatedParameter => true,
            _ => states_and_derivatives.contains(&v.value_reference) && not_exact(v),
        })
        .map(|(i, _)| i + 1)
        .collect();
    unknowns.sort_unstable();
    unknowns.dedup();
    unknowns
}

fn write_model_structure(
    writer: &mut XmlWriter,
    info: &ModelInfo,
    variables: &[Variable],
) -> io::Result<()> {
    let index = indices(variables);
    start(writer, BytesStart::new("ModelStructure"))?;

    let outputs: Vec<(usize, &Variable)> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
        .collect();
    if !outputs.is_empty() {
        start(writer, BytesStart::new("Outputs"))?;
        for (i, v) in outputs {
            let mut unknown = BytesStart::new("Unknown");
            unknown.push_attribute(("index", i.to_string().as_str()));
            if let Dependencies::Only(vrs) = v.dependencies {
                let mut deps: Vec<usize> =
                    vrs.iter().filter_map(|vr| index.get(vr)).copied().collect();
                deps.sort_unstable();
                deps.dedup();
                let text: Vec<String> = deps.iter().map(usize::to_string).collect();
                unknown.push_attribute(("dependencies", text.join(" ").as_str()));
            }
            empty(writer, unknown)?;
        }
        end(writer, "Outputs")?;
    }

    if info.model_exchange.is_some() && !info.continuous_states.is_empty() {
        start(writer, BytesStart::new("Derivatives"))?;
        for state in info.continuous_states {
            if let Some(i) = index.get(&state.derivative) {
                let mut unknown = BytesStart::new("Unknown");
                unknown.push_attribute(("index", i.to_string().as_str()));
                empty(writer, unknown)?;
            }
        }
        end(writer, "Derivatives")?;
    }

    let unknowns = initial_unknowns(info, variables);
    if !unknowns.is_empty() {
        start(writer, BytesStart::new("InitialUnknowns"))?;
        for i in unknowns {
            let mut unknown = BytesStart::new("Unknown");
            unknown.push_attribute(("index", i.to_string().as_str()));
            empty(writer, unknown)?;
        }
        end(writer, "InitialUnknowns")?;
    }

    end(writer, "ModelStructure")
}
