//! The variable-table types of an FMU and the modelDescription.xml writers of FMI 2.0
//! ([`model_description_xml`]) and FMI 3.0 ([`model_description_fmi3_xml`], [`fmi3`]) over one
//! table. The crate knows no model: each FMU's library declares its table with
//! [`variable_table!`] and its enumerations with [`enumeration!`].
//!
//! One table of [`Variable`]s per FMU is the single source of truth for the
//! interface: the FMU's get/set dispatch, both modelDescription.xml files,
//! the GUID ([`interface_guid`]) and the documentation page are all derived from it.

/// Base type of a scalar variable (FMI 2.0's names; FMI 3.0's are [`fmi3::access_type`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    /// An Integer-valued enumeration; the index names an [`Enumeration`] of the FMU.
    Enumeration(usize),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    /// No `initial` attribute (inputs, independent variable).
    Unset,
    Exact,
    Approx,
    Calculated,
}

/// The knowns an output depends on (ModelStructure/Outputs): the inputs it depends on
/// directly and, for Model Exchange, the continuous states it is computed from (FMI 2.0.4
/// section 2.2.8: the knowns of an output are the inputs, the continuous states and time). An
/// output that is itself a continuous state lists itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dependencies {
    /// No attribute: depends on everything.
    All,
    /// `dependencies="…"` listing these value references (possibly none).
    Only(&'static [u32]),
}

/// One scalar variable of the FMU's interface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub base_type: BaseType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Initial,
    /// Start value (Booleans: 0 or 1; Integers and enumerations: a whole number).
    /// `None` for `initial="calculated"`.
    pub start: Option<f64>,
    /// Unit name (Reals only); must be defined in the FMU's unit table.
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Typical magnitude, written as `nominal` for Reals.
    pub nominal: Option<f64>,
    pub description: &'static str,
    /// For outputs: the inputs and (Model Exchange) continuous states it depends on.
    pub dependencies: Dependencies,
}

/// An FMI Enumeration type (e.g. `contact.law`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Enumeration {
    pub name: &'static str,
    pub description: &'static str,
    /// (item name, value, description)
    pub items: &'static [(&'static str, i32, &'static str)],
}

/// A unit of the FMU's UnitDefinitions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unit {
    pub name: &'static str,
    /// SI base-unit exponents (kg, m, s, A, K, mol, cd, rad); `None` where they are not
    /// whole numbers (e.g. N/m^1.5), so no BaseUnit element is written.
    pub base: Option<[i32; 8]>,
}

pub mod builders;
mod check;
mod enumeration;
pub mod fmi3;
mod guid;
mod table;
mod time;
mod xml;
mod xml3;

pub use check::{check_table, check_table_fmi3};
pub use enumeration::{enumeration_index, Enumerated, Placeholder};
pub use guid::{interface_guid, Guid};
pub use table::{
    check_value_references, continuous_states, count_derivatives, row, start_of, str_eq, RowIndex,
};
pub use time::{format_utc, generation_date_and_time};
pub use xml::model_description_xml;
pub use xml3::model_description_fmi3_xml;

/// An FMU's whole interface: what its two descriptions and its GUID are rendered from.
#[derive(Clone, Copy, Debug)]
pub struct Interface {
    pub info: ModelInfo,
    pub variables: &'static [Variable],
    pub enumerations: &'static [Enumeration],
    pub units: &'static [Unit],
}

impl Interface {
    pub const fn new(
        info: ModelInfo,
        variables: &'static [Variable],
        enumerations: &'static [Enumeration],
        units: &'static [Unit],
    ) -> Self {
        Interface {
            info,
            variables,
            enumerations,
            units,
        }
    }

    /// The GUID ([`interface_guid`]); a `const fn`, so the library's is a constant.
    pub const fn guid(&self) -> Guid {
        interface_guid(&self.info, self.variables, self.enumerations, self.units)
    }

    /// The FMI 2.0 modelDescription.xml ([`model_description_xml`]).
    pub fn fmi2_xml(&self, generation_time: &str) -> String {
        model_description_xml(
            &self.info,
            self.variables,
            self.enumerations,
            self.units,
            generation_time,
        )
    }

    /// The FMI 3.0 modelDescription.xml ([`model_description_fmi3_xml`]).
    pub fn fmi3_xml(&self, generation_time: &str) -> String {
        model_description_fmi3_xml(
            &self.info,
            self.variables,
            self.enumerations,
            self.units,
            generation_time,
        )
    }

    /// The FMI 2.0 and FMI 3.0 rules ([`check_table_fmi3`]), every broken one listed.
    pub fn check(&self) -> Result<(), String> {
        check_table_fmi3(&self.info, self.variables, self.enumerations, self.units)
    }
}

/// A declared Real type of the TypeDefinitions (e.g. `Length`, unit `m`).
///
/// A Real variable whose unit equals `unit` refers to the first matching type through
/// `declaredType` (its own `unit` attribute is written too).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RealType {
    pub name: &'static str,
    pub quantity: &'static str,
    pub unit: &'static str,
}

/// A log category of the FMU (`LogCategories`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// The `DefaultExperiment` element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: f64,
}

/// Capability flags of the `CoSimulation` element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CoSimulationCapabilities {
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

impl CoSimulationCapabilities {
    /// Variable communication steps, no input interpolation and no output derivatives, any
    /// number of instances, no memory-management callbacks, FMU states got, set and
    /// serialized, no directional derivatives; an FMU states what it does otherwise with
    /// `..CoSimulationCapabilities::BASE`.
    pub const BASE: Self = CoSimulationCapabilities {
        can_handle_variable_communication_step_size: true,
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        can_run_asynchronuously: false,
        can_be_instantiated_only_once_per_process: false,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: false,
    };
}

/// Capability flags of the `ModelExchange` element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelExchangeCapabilities {
    pub completed_integrator_step_not_needed: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

impl ModelExchangeCapabilities {
    /// What the rotor FMUs declare: fmi2CompletedIntegratorStep is needed (it samples the
    /// peak normal forces at every accepted step), any number of instances, no
    /// memory-management callbacks, FMU states got, set and serialized, no directional
    /// derivatives; an FMU states what it does otherwise with `..ModelExchangeCapabilities::BASE`.
    pub const BASE: Self = ModelExchangeCapabilities {
        completed_integrator_step_not_needed: false,
        can_be_instantiated_only_once_per_process: false,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: false,
    };
}

/// A continuous state of a Model Exchange FMU and the variable holding its derivative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ContinuousState {
    pub state: u32,
    pub derivative: u32,
}

/// Everything of the FMU's description that is not a variable, unit or enumeration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelInfo {
    pub model_name: &'static str,
    /// `modelIdentifier` of every interface type: the shared-library name, a C identifier.
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub author: &'static str,
    pub copyright: &'static str,
    pub license: &'static str,
    pub generation_tool: &'static str,
    pub default_experiment: DefaultExperiment,
    /// `None`: no `CoSimulation` element.
    pub co_simulation: Option<CoSimulationCapabilities>,
    /// `None`: no `ModelExchange` element.
    pub model_exchange: Option<ModelExchangeCapabilities>,
    pub log_categories: &'static [LogCategory],
    /// `numberOfEventIndicators`; written only with a `ModelExchange` element.
    pub number_of_event_indicators: u32,
    /// The event indicators' names and descriptions, in the order of `fmi2GetEventIndicators`
    /// (as many as `number_of_event_indicators` with Model Exchange): FMI 3.0 declares a
    /// variable for each ([`fmi3`]).
    pub event_indicators: &'static [fmi3::EventIndicator],
    /// Continuous states with their derivatives (Model Exchange). Written (as `derivative`
    /// attributes and `ModelStructure/Derivatives`) only with a `ModelExchange` element.
    pub continuous_states: &'static [ContinuousState],
    /// Declared Real types of the TypeDefinitions.
    pub real_types: &'static [RealType],
}

/// The log categories every FMU of this project declares (docs/fmi-conformance.md, "Logging").
pub const STANDARD_LOG_CATEGORIES: &[LogCategory] = &[
    LogCategory {
        name: "logEvents",
        description: "Events: contact onset and loss, mode switches, initialization",
    },
    LogCategory {
        name: "logStatusWarning",
        description: "Calls that return fmi2Warning",
    },
    LogCategory {
        name: "logStatusDiscard",
        description: "Calls that return fmi2Discard",
    },
    LogCategory {
        name: "logStatusError",
        description: "Calls that return fmi2Error",
    },
    LogCategory {
        name: "logStatusFatal",
        description: "Calls that return fmi2Fatal",
    },
    LogCategory {
        name: "logAll",
        description: "Everything: every FMI call and every solver step",
    },
];

impl Causality {
    /// The attribute value of FMI 2.0.
    pub const fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

impl Variability {
    /// The attribute value of FMI 2.0.
    pub const fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

impl Initial {
    /// The attribute value of FMI 2.0; `None` for [`Initial::Unset`].
    pub const fn as_str(self) -> Option<&'static str> {
        match self {
            Initial::Unset => None,
            Initial::Exact => Some("exact"),
            Initial::Approx => Some("approx"),
            Initial::Calculated => Some("calculated"),
        }
    }
}

/// Base-unit exponents in the order kg, m, s, A, K, mol, cd, rad, for [`Unit::base`].
pub const fn si(kg: i32, m: i32, s: i32, rad: i32) -> Option<[i32; 8]> {
    Some([kg, m, s, 0, 0, 0, 0, rad])
}

/// Units and declared types that several FMUs of the project use, defined once.
pub mod si_units {
    use super::{si, RealType, Unit};

    /// A unit and its base-unit exponents ([`si`]).
    pub const fn unit(name: &'static str, base: Option<[i32; 8]>) -> Unit {
        Unit { name, base }
    }

    pub const ONE: Unit = unit("1", si(0, 0, 0, 0));
    pub const KILOGRAM: Unit = unit("kg", si(1, 0, 0, 0));
    pub const METRE: Unit = unit("m", si(0, 1, 0, 0));
    pub const SECOND: Unit = unit("s", si(0, 0, 1, 0));
    pub const METRE_PER_SECOND: Unit = unit("m/s", si(0, 1, -1, 0));
    pub const METRE_PER_SECOND2: Unit = unit("m/s2", si(0, 1, -2, 0));
    pub const RADIAN: Unit = unit("rad", si(0, 0, 0, 1));
    pub const RADIAN_PER_SECOND: Unit = unit("rad/s", si(0, 0, -1, 1));
    pub const NEWTON: Unit = unit("N", si(1, 1, -2, 0));
    pub const NEWTON_PER_METRE: Unit = unit("N/m", si(1, 0, -2, 0));
    pub const NEWTON_SECOND_PER_METRE: Unit = unit("N.s/m", si(1, 0, -1, 0));

    /// A declared type whose quantity is its name.
    pub const fn typed(name: &'static str, unit: &'static str) -> RealType {
        RealType {
            name,
            quantity: name,
            unit,
        }
    }
    pub const LENGTH: RealType = typed("Length", "m");
    pub const TIME: RealType = typed("Time", "s");
    pub const ANGULAR_VELOCITY: RealType = typed("AngularVelocity", "rad/s");
    pub const FORCE: RealType = typed("Force", "N");
    pub const SPRING_CONSTANT: RealType = typed("TranslationalSpringConstant", "N/m");
    pub const DAMPING_CONSTANT: RealType = typed("TranslationalDampingConstant", "N.s/m");

    // Rotational units.
    pub const KILOGRAM_METRE2: Unit = unit("kg.m2", si(1, 2, 0, 0));
    pub const NEWTON_METRE: Unit = unit("N.m", si(1, 2, -2, 0));
    pub const NEWTON_METRE_SECOND_PER_RADIAN: Unit = unit("N.m.s/rad", si(1, 2, -1, -1));

    // Contact units. The Hertz stiffness is kg m^-0.5 s^-2: no whole-number exponents, so no
    // BaseUnit element.
    pub const HERTZ_STIFFNESS: Unit = unit("N/m1.5", None);
    pub const SECOND_PER_METRE: Unit = unit("s/m", si(0, -1, 1, 0));
    pub const JOULE: Unit = unit("J", si(1, 2, -2, 0));

    // Actuator units (docs/actuator.md). Exponents in the order kg, m, s, A, K, mol, cd, rad.
    pub const AMPERE: Unit = unit("A", Some([0, 0, 0, 1, 0, 0, 0, 0]));
    pub const AMPERE_PER_SECOND: Unit = unit("A/s", Some([0, 0, -1, 1, 0, 0, 0, 0]));
    pub const NEWTON_PER_AMPERE: Unit = unit("N/A", Some([1, 1, -2, -1, 0, 0, 0, 0]));
    /// The actuator constant k_a of f = k_a i² / g² (N m²/A²).
    pub const ACTUATOR_CONSTANT: Unit = unit("N.m2/A2", Some([1, 3, -2, -2, 0, 0, 0, 0]));

    /// The unit list of a rotor-in-contact FMU (RotorAuxBearing, RotorTwoBearings): the units
    /// both use, then `extra`, as a `&'static [Unit]`.
    #[macro_export]
    macro_rules! rotor_units {
        ($($extra:expr),* $(,)?) => {
            &[
                $crate::si_units::ONE,
                $crate::si_units::KILOGRAM,
                $crate::si_units::KILOGRAM_METRE2,
                $crate::si_units::METRE,
                $crate::si_units::SECOND,
                $crate::si_units::METRE_PER_SECOND,
                $crate::si_units::METRE_PER_SECOND2,
                $crate::si_units::RADIAN,
                $crate::si_units::RADIAN_PER_SECOND,
                $crate::si_units::NEWTON,
                $crate::si_units::NEWTON_PER_METRE,
                $crate::si_units::NEWTON_SECOND_PER_METRE,
                $crate::si_units::HERTZ_STIFFNESS,
                $crate::si_units::SECOND_PER_METRE,
                $crate::si_units::JOULE,
                $($extra),*
            ]
        };
    }
}

/// The declared types of a rotor-in-contact FMU (RotorAuxBearing, RotorTwoBearings), then
/// `extra`, as a `&'static [RealType]`.
#[macro_export]
macro_rules! rotor_real_types {
    ($($extra:expr),* $(,)?) => {
        &[
            $crate::si_units::typed("Mass", "kg"),
            $crate::si_units::LENGTH,
            $crate::si_units::TIME,
            $crate::si_units::typed("Velocity", "m/s"),
            $crate::si_units::typed("Acceleration", "m/s2"),
            $crate::si_units::typed("Angle", "rad"),
            $crate::si_units::ANGULAR_VELOCITY,
            $crate::si_units::FORCE,
            $crate::si_units::SPRING_CONSTANT,
            $crate::si_units::DAMPING_CONSTANT,
            $crate::si_units::typed("Energy", "J"),
            $($extra),*
        ]
    };
}

/// Declares an FMU's `INTERFACE` (what both modelDescription.xml files are rendered from)
/// and its `GUID` (computed at compile time from the table by the function the XML writers
/// use), from the `model_info()` const fn and the tables of the module it stands in.
#[macro_export]
macro_rules! declare_interface {
    () => {
        /// The whole interface, what both modelDescription.xml files are rendered from.
        pub const INTERFACE: $crate::Interface =
            $crate::Interface::new(model_info(), VARIABLES, ENUMERATIONS, UNITS);

        /// The interface GUID (FMI 2.0 `guid`, FMI 3.0 `instantiationToken`), computed at
        /// compile time from the table by the function the XML writers use.
        pub const GUID: $crate::Guid = INTERFACE.guid();
    };
}

impl DefaultExperiment {
    /// From `start_time` to `stop_time` in steps of `step_size` at relative tolerance
    /// `tolerance`.
    pub const fn new(start_time: f64, stop_time: f64, step_size: f64, tolerance: f64) -> Self {
        DefaultExperiment {
            start_time,
            stop_time,
            step_size,
            tolerance,
        }
    }
}

impl ModelInfo {
    /// An FMU of this project whose model name is its identifier: version 0.1.0, the project's
    /// author, copyright and licence, the standard log categories, Co-Simulation with the base
    /// capabilities and nothing of Model Exchange (no event indicators or continuous states).
    /// An FMU that has more sets those fields and takes the rest from here (`..`).
    pub const fn project(
        identifier: &'static str,
        description: &'static str,
        generation_tool: &'static str,
        default_experiment: DefaultExperiment,
        real_types: &'static [RealType],
    ) -> ModelInfo {
        ModelInfo {
            model_name: identifier,
            model_identifier: identifier,
            description,
            version: "0.1.0",
            author: "RotorAuxBearing developers",
            copyright: "Copyright (c) RotorAuxBearing developers",
            license: "MIT OR Apache-2.0",
            generation_tool,
            default_experiment,
            co_simulation: Some(CoSimulationCapabilities::BASE),
            model_exchange: None,
            log_categories: STANDARD_LOG_CATEGORIES,
            number_of_event_indicators: 0,
            event_indicators: &[],
            continuous_states: &[],
            real_types,
        }
    }
}

impl Variable {
    /// A variable with no start value, unit, bounds or nominal, depending on every input;
    /// the `with_*` methods fill those in (all `const`, for static tables).
    pub const fn new(
        name: &'static str,
        value_reference: u32,
        base_type: BaseType,
        causality: Causality,
        variability: Variability,
        initial: Initial,
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            value_reference,
            base_type,
            causality,
            variability,
            initial,
            start: None,
            unit: None,
            min: None,
            max: None,
            nominal: None,
            description,
            dependencies: Dependencies::All,
        }
    }

    /// This variable with value reference `value_reference` (what
    /// [`variable_table!`](crate::variable_table) gives each row).
    pub const fn at(mut self, value_reference: u32) -> Self {
        self.value_reference = value_reference;
        self
    }

    pub const fn with_start(mut self, start: f64) -> Self {
        self.start = Some(start);
        self
    }

    pub const fn with_unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    pub const fn with_min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    pub const fn with_bounds(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }

    pub const fn with_nominal(mut self, nominal: f64) -> Self {
        self.nominal = Some(nominal);
        self
    }

    /// `variability="discrete"`: a value that changes only at events (and so depends on no
    /// input or continuous state between them: `dependencies` empty).
    pub const fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self.dependencies = Dependencies::Only(&[]);
        self
    }

    /// `dependencies` listing these value references (inputs and continuous states).
    pub const fn with_dependencies(mut self, value_references: &'static [u32]) -> Self {
        self.dependencies = Dependencies::Only(value_references);
        self
    }

    /// The `initial` value in force: the attribute if given, else the default of FMI 2.0
    /// section 2.2.7 for this causality and variability (`None` where no `initial` applies).
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial != Initial::Unset {
            return Some(self.initial);
        }
        match (self.causality, self.variability) {
            (Causality::Input, _) | (Causality::Independent, _) => None,
            (Causality::Parameter, _) | (_, Variability::Constant) => Some(Initial::Exact),
            _ => Some(Initial::Calculated),
        }
    }
}

#[cfg(test)]
mod tests;
