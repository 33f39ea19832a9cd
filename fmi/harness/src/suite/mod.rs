//! The model-independent C-ABI suites every FMU library of this workspace runs (the issue:
//! "the glue's ABI, stress, fuzz and no-allocation tests run against the new library too"):
//! each is a function of a [`Subject`], the library and its variable table, and an FMU's test
//! file is one `#[test]` per suite naming its subject. What a suite needs of a model it reads
//! from the table (causality, variability, types, start values); what only one model has (its
//! physics, its scenarios) stays in that FMU's own tests.
//!
//! - [`fuzz`]: random call sequences of every `fmi2*` and the `fmi3*` Co-Simulation functions;
//! - [`stress`]: NULL for every pointer argument and component, stepping off the rules,
//!   instance names, log categories and `%`, concurrency and FMU states on eight threads, the
//!   valgrind workload;
//! - [`no_alloc`]: a controller's frame (set the inputs, one doStep, get the outputs) does not
//!   allocate.

/// One `#[test]` per function of `$module` (a module of this one), each calling it with
/// `$subject`: `suite_tests!($subject, stress: name, …)`.
#[macro_export]
macro_rules! suite_tests {
    ($subject:expr, $module:ident: $($name:ident),* $(,)?) => {$(
        #[test]
        fn $name() {
            $crate::suite::$module::$name(&$subject);
        }
    )*};
}

/// Every test of [`stress`] for `$subject`, named as its functions (`cargo test
/// null_component_for_every_function` runs that one).
#[macro_export]
macro_rules! stress_suite {
    ($subject:expr) => {
        $crate::suite_tests!($subject, stress:
            eight_instances_on_eight_threads_match_one_instance_bit_for_bit,
            fmu_state_get_set_serialize_deserialize_on_eight_threads_is_bit_identical,
            steps_past_the_stop_time_are_errors_and_change_nothing,
            a_communication_point_off_by_more_than_the_tolerance_is_an_error,
            null_for_every_pointer_argument_is_an_error_naming_it,
            null_component_for_every_function,
            huge_and_odd_instance_names_work,
            unknown_log_categories_are_an_error_naming_them_and_change_nothing,
            percent_signs_in_messages_arrive_literally,
            memcheck_workload,
            fmi3_eight_instances_on_eight_threads_match_one_instance_bit_for_bit,
            fmi3_fmu_state_get_set_serialize_deserialize_on_eight_threads_is_bit_identical,
            fmi3_null_for_every_pointer_argument_is_an_error_naming_it,
            fmi3_null_instance_for_every_function,
        );
    };
}

/// Both tests of [`fuzz`] for `$subject`: `random_call_sequences_keep_every_invariant`
/// (FMI 2.0) and `fmi3_random_call_sequences_keep_every_invariant`.
#[macro_export]
macro_rules! fuzz_suite {
    ($subject:expr) => {
        #[test]
        fn random_call_sequences_keep_every_invariant() {
            $crate::suite::fuzz::fmi2_random_call_sequences(&$subject);
        }

        #[test]
        fn fmi3_random_call_sequences_keep_every_invariant() {
            $crate::suite::fuzz::fmi3_random_call_sequences(&$subject);
        }
    };
}

pub mod fuzz;
pub mod no_alloc;
pub mod stress;

use model_description::{BaseType, Causality, Variability, Variable};

use crate::fmi2::{Fmu, OK};
use crate::fmi3::{self as f3, Fmu3};
use crate::FmuLibrary;

/// One FMU library under test: what the suites know of it.
#[derive(Clone, Copy)]
pub struct Subject {
    pub library: FmuLibrary,
    /// The library's variable table (`interface::VARIABLES`).
    pub variables: &'static [Variable],
    /// Whether the library offers FMI 2.0 Model Exchange (fmi2Instantiate must accept it).
    pub model_exchange: bool,
    /// The start values and inputs of the suites' runs, set before initialization.
    pub scenario: Scenario,
    /// The Integer outputs that count contact onsets (their sum is the run's contacts).
    pub contacts: &'static [u32],
    /// The contacts the scenario has in its first 0.05 s at least (steps of 1e-4 s): the
    /// runs compared bit for bit must cross events.
    pub min_contacts: i32,
    /// A Real input and a value that make the next step a Discard (physics that cannot be
    /// integrated, e.g. an AMB force of 1e20 N); the stress suite needs one, the fuzz suite
    /// does not.
    pub discard_input: Option<(u32, f64)>,
    /// Whether a deserialized FMU state continues bit for bit like the original (it holds the
    /// integrator's step-size history). Without it (RotorTwoBearings, docs/two-planes.md
    /// section 8) the stress suite checks only that every deserialized copy continues bit for
    /// bit like every other; how close it stays to the original is the model's own test.
    pub serialized_continues_bit_for_bit: bool,
}

/// Values set on a new instance before initialization, per type.
#[derive(Clone, Copy, Debug)]
pub struct Scenario {
    pub reals: &'static [(u32, f64)],
    pub integers: &'static [(u32, i32)],
    pub booleans: &'static [(u32, bool)],
}

impl Scenario {
    /// Real values only.
    pub const fn reals(reals: &'static [(u32, f64)]) -> Scenario {
        Scenario {
            reals,
            integers: &[],
            booleans: &[],
        }
    }

    /// Sets every value through FMI 2.0; panics unless each set is OK.
    pub fn apply(&self, f: &Fmu) {
        for &(vr, value) in self.reals {
            assert_eq!(f.set_real(&[vr], &[value]), OK, "vr {vr} = {value}");
        }
        for &(vr, value) in self.integers {
            assert_eq!(f.set_integer(&[vr], &[value]), OK, "vr {vr} = {value}");
        }
        for &(vr, value) in self.booleans {
            assert_eq!(f.set_boolean(&[vr], &[value]), OK, "vr {vr} = {value}");
        }
    }

    /// Sets every value through FMI 3.0; panics unless each set is OK.
    pub fn apply3(&self, f: &Fmu3) {
        for &(vr, value) in self.reals {
            assert_eq!(f.set_float64(&[vr], &[value]), f3::OK, "vr {vr} = {value}");
        }
        for &(vr, value) in self.integers {
            assert_eq!(f.set_int32(&[vr], &[value]), f3::OK, "vr {vr} = {value}");
        }
        for &(vr, value) in self.booleans {
            assert_eq!(f.set_boolean(&[vr], &[value]), f3::OK, "vr {vr} = {value}");
        }
    }
}

impl Subject {
    /// A library whose suites run a touchdown (the planar and the two-plane rotor): it offers
    /// Model Exchange, `scenario` has at least 5 contacts (onsets counted by `contacts`) in its
    /// first 0.05 s, an AMB force of 1e20 N in the Real input `amb_force` cannot be integrated
    /// (the stress suite's Discard), and a deserialized FMU state continues bit for bit (else
    /// [`Subject::restarting_from_serialized_states`]).
    pub const fn touchdown(
        library: FmuLibrary,
        variables: &'static [Variable],
        scenario: Scenario,
        contacts: &'static [u32],
        amb_force: u32,
    ) -> Subject {
        Subject {
            library,
            variables,
            model_exchange: true,
            scenario,
            contacts,
            min_contacts: 5,
            discard_input: Some((amb_force, 1e20)),
            serialized_continues_bit_for_bit: true,
        }
    }

    /// This subject with [`Subject::serialized_continues_bit_for_bit`] false: its serialized
    /// FMU state restarts the integrator (RotorTwoBearings, docs/two-planes.md section 8).
    pub const fn restarting_from_serialized_states(self) -> Subject {
        Subject {
            serialized_continues_bit_for_bit: false,
            ..self
        }
    }

    /// The first variable of the table with this causality and base-type kind; panics if
    /// there is none (the suite cannot test that type then).
    pub fn first(&self, causality: Causality, kind: Kind) -> &'static Variable {
        self.variables
            .iter()
            .find(|v| v.causality == causality && kind.holds(&v.base_type))
            .unwrap_or_else(|| {
                panic!(
                    "{}: no {causality:?} variable of {kind:?}",
                    self.library.crate_name
                )
            })
    }

    /// The value references of every variable with this causality and base-type kind, in
    /// the table's order.
    pub fn value_references(&self, causality: Causality, kind: Kind) -> Vec<u32> {
        self.variables
            .iter()
            .filter(|v| v.causality == causality && kind.holds(&v.base_type))
            .map(|v| v.value_reference)
            .collect()
    }

    /// The first parameter of this kind that is not a constant, else the first input of it.
    pub fn settable(&self, kind: Kind) -> &'static Variable {
        self.variables
            .iter()
            .find(|v| {
                v.causality == Causality::Parameter
                    && v.variability != Variability::Constant
                    && kind.holds(&v.base_type)
            })
            .unwrap_or_else(|| self.first(Causality::Input, kind))
    }

    /// A new Co-Simulation instance at the subject's scenario, initialized (start 0, no stop).
    pub fn scenario_instance(&self, name: &str) -> Fmu {
        let f = self.library.instantiate(name, false);
        self.scenario.apply(&f);
        f.initialize();
        f
    }

    /// [`Subject::discard_input`]; panics for a subject without one.
    pub fn discard_input(&self) -> (u32, f64) {
        self.discard_input.unwrap_or_else(|| {
            panic!(
                "{}: the stress suite needs an input that forces a Discard",
                self.library.crate_name
            )
        })
    }

    /// The contact onsets so far (the sum of [`Subject::contacts`]).
    pub fn contact_count(&self, f: &Fmu) -> i32 {
        self.contacts.iter().map(|&vr| f.integer(vr)).sum()
    }
}

/// The base types as the getters and setters group them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    /// Integer and enumeration.
    Integer,
    Boolean,
}

impl Kind {
    pub fn holds(self, t: &BaseType) -> bool {
        match self {
            Kind::Real => matches!(t, BaseType::Real),
            Kind::Integer => matches!(t, BaseType::Integer | BaseType::Enumeration(_)),
            Kind::Boolean => matches!(t, BaseType::Boolean),
        }
    }
}
