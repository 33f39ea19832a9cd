//! The FMI 3.0 modelDescription.xml writer: the same table as the FMI 2.0 one
//! ([`crate::model_description_xml`]), written with FMI 3.0's elements (docs/fmi-conformance.md,
//! "FMI 3.0"):
//! - one element per variable, named by its type (`<Float64>`, `<Int32>`, `<Boolean>`,
//!   `<Enumeration>`; [`fmi3::access_type`]) instead of `<ScalarVariable>` with a child;
//! - the independent variable `time` (vr [`fmi3::TIME_VALUE_REFERENCE`]) and one local
//!   `Float64` per event indicator (vr [`fmi3::event_indicator_value_reference`]) besides the
//!   table's rows;
//! - `<Float64Type>`/`<EnumerationType>` type definitions, `derivative` attributes and
//!   `<ModelStructure>` entries naming value references, not 1-based indices;
//! - the FMI 3.0 capability flags (`hasEventMode`, `mightReturnEarlyFromDoStep`, …,
//!   [`fmi3::CO_SIMULATION`]) and `instantiationToken` (the FMI 2.0 GUID) instead of `guid`.

use std::collections::HashMap;
use std::io;

use quick_xml::events::{BytesDecl, BytesStart, Event};
use quick_xml::Writer;

use crate::fmi3::{self, EventIndicator};
use crate::xml::{
    declared_real_type, empty, end, interface_element, push_flags, root_element, start,
    type_attributes, variable_element, write_categories_and_experiment, write_items, write_units,
    XmlWriter,
};
use crate::{Causality, Dependencies, Enumeration, ModelInfo, Unit, Variable};

/// Renders the complete FMI 3.0 modelDescription.xml of an FMU.
///
/// The `instantiationToken` is the FMI 2.0 GUID ([`crate::interface_guid`]);
/// [`ModelInfo::event_indicators`] name the `numberOfEventIndicators` indicators of a Model
/// Exchange FMU. The table is expected to have passed [`crate::check_table_fmi3`].
pub fn model_description_fmi3_xml(
    info: &ModelInfo,
    variables: &[Variable],
    enumerations: &[Enumeration],
    units: &[Unit],
    generation_time: &str,
) -> String {
    let token = crate::interface_guid(info, variables, enumerations, units);
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', 2);
    let document = Document {
        info,
        variables,
        enumerations,
        units,
        event_indicators: info.event_indicators,
    };
    document
        .write(&mut writer, token.as_str(), generation_time)
        .expect("writing XML into memory cannot fail");
    let mut xml = String::from_utf8(writer.into_inner()).expect("the writer emits UTF-8");
    xml.push('\n');
    xml
}

/// The FMI 3.0 capability flags both interface types have (`$c`: their capabilities), in the
/// standard's order.
macro_rules! shared_flags {
    ($c:expr) => {
        [
            (
                "canBeInstantiatedOnlyOncePerProcess",
                $c.can_be_instantiated_only_once_per_process,
            ),
            ("canGetAndSetFMUState", $c.can_get_and_set_fmu_state),
            ("canSerializeFMUState", $c.can_serialize_fmu_state),
            (
                "providesDirectionalDerivatives",
                $c.provides_directional_derivative,
            ),
        ]
    };
}

/// The `description` of a standard log category in FMI 3.0's words (the table's say
/// `fmi2Warning` and the like).
fn fmi3_wording(description: &str) -> String {
    description.replace("fmi2", "fmi3")
}

/// The knowns an output lists in FMI 3.0: the table's (inputs and, for Model Exchange,
/// states) plus `time`. FMI 2.0 declared no independent variable, which means every output may
/// depend on time (FMI 2.0.4 §2.2.8); FMI 3.0 declares it (§2.4.8), so the FMI 3.0 list names
/// it to say the same. `None`: depends on everything (no attribute).
pub(crate) fn output_dependencies(v: &Variable) -> Option<Vec<u32>> {
    match v.dependencies {
        Dependencies::All => None,
        Dependencies::Only(vrs) => {
            let mut deps: Vec<u32> = vrs.to_vec();
            deps.push(fmi3::TIME_VALUE_REFERENCE);
            deps.sort_unstable();
            deps.dedup();
            Some(deps)
        }
    }
}

/// The unit `time` is declared with: `s` when the unit table has it.
fn time_unit(units: &[Unit]) -> Option<&'static str> {
    units.iter().find(|u| u.name == "s").map(|u| u.name)
}

struct Document<'a> {
    info: &'a ModelInfo,
    variables: &'a [Variable],
    enumerations: &'a [Enumeration],
    units: &'a [Unit],
    event_indicators: &'a [EventIndicator],
}

impl Document<'_> {
    fn write(&self, writer: &mut XmlWriter, token: &str, generation_time: &str) -> io::Result<()> {
        let info = self.info;
        writer.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;

        let token = ("instantiationToken", token);
        start(writer, root_element(info, "3.0", token, generation_time))?;

        if let Some(me) = &info.model_exchange {
            let mut e = interface_element("ModelExchange", info);
            push_flags(&mut e, &shared_flags!(me));
            let completed = me.completed_integrator_step_not_needed;
            let evaluate = fmi3::CO_SIMULATION.provides_evaluate_discrete_states;
            push_flags(
                &mut e,
                &[
                    ("needsCompletedIntegratorStep", !completed),
                    ("providesEvaluateDiscreteStates", evaluate),
                ],
            );
            empty(writer, e)?;
        }

        if let Some(cs) = &info.co_simulation {
            let flags = fmi3::CO_SIMULATION;
            let order = cs.max_output_derivative_order.to_string();
            let mut e = interface_element("CoSimulation", info);
            push_flags(&mut e, &shared_flags!(cs));
            let variable_step = cs.can_handle_variable_communication_step_size;
            push_flags(
                &mut e,
                &[("canHandleVariableCommunicationStepSize", variable_step)],
            );
            e.push_attribute(("maxOutputDerivativeOrder", order.as_str()));
            push_flags(
                &mut e,
                &[
                    (
                        "providesIntermediateUpdate",
                        flags.provides_intermediate_update,
                    ),
                    (
                        "mightReturnEarlyFromDoStep",
                        flags.might_return_early_from_do_step,
                    ),
                    (
                        "canReturnEarlyAfterIntermediateUpdate",
                        flags.can_return_early_after_intermediate_update,
                    ),
                    ("hasEventMode", flags.has_event_mode),
                    (
                        "providesEvaluateDiscreteStates",
                        flags.provides_evaluate_discrete_states,
                    ),
                ],
            );
            empty(writer, e)?;
        }

        write_units(writer, self.units)?;
        self.write_type_definitions(writer)?;

        write_categories_and_experiment(writer, info, fmi3_wording)?;

        self.write_variables(writer)?;
        self.write_model_structure(writer)?;

        end(writer, "fmiModelDescription")
    }

    fn write_type_definitions(&self, writer: &mut XmlWriter) -> io::Result<()> {
        if self.info.real_types.is_empty() && self.enumerations.is_empty() {
            return Ok(());
        }
        start(writer, BytesStart::new("TypeDefinitions"))?;
        for real in self.info.real_types {
            let mut e = BytesStart::new("Float64Type");
            e.push_attribute(("name", real.name));
            e.push_attribute(("quantity", real.quantity));
            e.push_attribute(("unit", real.unit));
            empty(writer, e)?;
        }
        for enumeration in self.enumerations {
            let mut e = BytesStart::new("EnumerationType");
            e.push_attribute(("name", enumeration.name));
            e.push_attribute(("description", enumeration.description));
            start(writer, e)?;
            write_items(writer, enumeration)?;
            end(writer, "EnumerationType")?;
        }
        end(writer, "TypeDefinitions")
    }

    /// `time` first, the table's rows in table order, then the event indicators.
    fn write_variables(&self, writer: &mut XmlWriter) -> io::Result<()> {
        // derivative variable -> value reference of its state (Model Exchange only)
        let derivative_of: HashMap<u32, u32> = if self.info.model_exchange.is_some() {
            self.info
                .continuous_states
                .iter()
                .map(|s| (s.derivative, s.state))
                .collect()
        } else {
            HashMap::new()
        };

        start(writer, BytesStart::new("ModelVariables"))?;

        let time_vr = fmi3::TIME_VALUE_REFERENCE.to_string();
        let mut time = BytesStart::new("Float64");
        time.push_attribute(("name", "time"));
        time.push_attribute(("valueReference", time_vr.as_str()));
        time.push_attribute(("description", "Simulation time"));
        time.push_attribute(("causality", Causality::Independent.as_str()));
        time.push_attribute(("variability", "continuous"));
        if let Some(unit) = time_unit(self.units) {
            if let Some(t) = declared_real_type(self.info, unit) {
                time.push_attribute(("declaredType", t));
            }
            time.push_attribute(("unit", unit));
        }
        empty(writer, time)?;

        for v in self.variables {
            self.write_row(writer, v, &derivative_of)?;
        }

        if self.info.model_exchange.is_some() {
            for (i, indicator) in self.event_indicators.iter().enumerate() {
                let vr = fmi3::event_indicator_value_reference(i as u32).to_string();
                let mut e = BytesStart::new("Float64");
                e.push_attribute(("name", indicator.name));
                e.push_attribute(("valueReference", vr.as_str()));
                e.push_attribute(("description", indicator.description));
                e.push_attribute(("causality", "local"));
                e.push_attribute(("variability", "continuous"));
                e.push_attribute(("initial", "calculated"));
                empty(writer, e)?;
            }
        }
        end(writer, "ModelVariables")
    }

    fn write_row(
        &self,
        writer: &mut XmlWriter,
        v: &Variable,
        derivative_of: &HashMap<u32, u32>,
    ) -> io::Result<()> {
        let access = fmi3::access_type(v.base_type);
        let mut e = variable_element(access.element(), v);
        let derivative = derivative_of.get(&v.value_reference).map(u32::to_string);
        let attrs = type_attributes(v, self.info, self.enumerations, derivative);
        for (name, value) in &attrs {
            e.push_attribute((*name, value.as_str()));
        }
        empty(writer, e)
    }

    fn write_model_structure(&self, writer: &mut XmlWriter) -> io::Result<()> {
        let info = self.info;
        start(writer, BytesStart::new("ModelStructure"))?;
        let unknown = |element: &str, vr: u32, deps: Option<Vec<u32>>| {
            let mut e = BytesStart::new(element.to_string());
            e.push_attribute(("valueReference", vr.to_string().as_str()));
            if let Some(deps) = deps {
                let text: Vec<String> = deps.iter().map(u32::to_string).collect();
                e.push_attribute(("dependencies", text.join(" ").as_str()));
            }
            e
        };

        for v in self
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
        {
            let e = unknown("Output", v.value_reference, output_dependencies(v));
            empty(writer, e)?;
        }
        if info.model_exchange.is_some() {
            for state in info.continuous_states {
                let e = unknown("ContinuousStateDerivative", state.derivative, None);
                empty(writer, e)?;
            }
        }
        for i in crate::xml::initial_unknowns(info, self.variables) {
            let e = unknown(
                "InitialUnknown",
                self.variables[i - 1].value_reference,
                None,
            );
            empty(writer, e)?;
        }
        if info.model_exchange.is_some() {
            for i in 0..self.event_indicators.len() as u32 {
                let vr = fmi3::event_indicator_value_reference(i);
                empty(writer, unknown("EventIndicator", vr, None))?;
            }
        }
        end(writer, "ModelStructure")
    }
}
