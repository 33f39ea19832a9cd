//! The real RotorAuxBearing FMU through its C ABI: the cdylib that cargo builds next to this
//! test is loaded with `dlopen`, every `fmi2*` function is resolved by its C name, and the
//! rules of docs/fmi-conformance.md are checked with a recording logger: the status of each call
//! and exactly one log message naming the function and the variable or value.
//!
//! Run with `cargo test --release --test fmi2_abi` (the library must exist: `cargo test`
//! builds it together with this test).

use std::collections::BTreeSet;
use std::ffi::{CStr, CString};
use std::ptr;

use fmi_harness::fmi2::*;
use model_description::{BaseType, Causality, Variable};
use rotor_aux_bearing::interface::{self, vr};

const CLEARANCE: f64 = 3e-4;
const H: f64 = 1e-4;
const UNKNOWN_VR: u32 = 9999;

/// The RotorAuxBearing FMU: the cdylib of this package.
const ROTOR: FmuLibrary = FmuLibrary::new("rotor_aux_bearing_fmu", rotor_aux_bearing::GUID);

const LAST_SUCCESSFUL_TIME: fmi2StatusKind = fmi2StatusKind_fmi2LastSuccessfulTime;
const DO_STEP_STATUS: fmi2StatusKind = fmi2StatusKind_fmi2DoStepStatus;
const TERMINATED: fmi2StatusKind = fmi2StatusKind_fmi2Terminated;
const PENDING_STATUS: fmi2StatusKind = fmi2StatusKind_fmi2PendingStatus;

// ----- the interface as the variable table states it -------------------------------------------

fn variables() -> &'static [Variable] {
    interface::VARIABLES
}

fn vrs_of(base: fn(&BaseType) -> bool, keep: fn(&Variable) -> bool) -> Vec<u32> {
    variables()
        .iter()
        .filter(|v| base(&v.base_type) && keep(v))
        .map(|v| v.value_reference)
        .collect()
}

fn is_real(t: &BaseType) -> bool {
    matches!(t, BaseType::Real)
}
fn is_integer(t: &BaseType) -> bool {
    matches!(t, BaseType::Integer | BaseType::Enumeration(_))
}
fn is_boolean(t: &BaseType) -> bool {
    matches!(t, BaseType::Boolean)
}

/// Every Real output (the states are outputs too).
fn real_outputs() -> Vec<u32> {
    vrs_of(is_real, |v| v.causality == Causality::Output)
}

/// Every variable's value, bit for bit: (Reals as bits, Integers, Booleans).
type Snapshot = (Vec<u64>, Vec<i32>, Vec<i32>);

fn snapshot(f: &Fmu) -> Snapshot {
    let (s, reals) = f.get_real(&vrs_of(is_real, |_| true));
    assert_eq!(s, OK, "{:#?}", f.log.take());
    let (s, ints) = f.get_integer(&vrs_of(is_integer, |_| true));
    assert_eq!(s, OK, "{:#?}", f.log.take());
    let (s, bools) = f.get_boolean(&vrs_of(is_boolean, |_| true));
    assert_eq!(s, OK, "{:#?}", f.log.take());
    (reals.iter().map(|x| x.to_bits()).collect(), ints, bools)
}

/// The standard's scenario of this suite: default parameters, Ω = 857 rad/s, rotor released
/// at x = 0.9 c (set before initialization), initialized at t = 0.
fn touchdown(name: &str) -> Fmu {
    let f = ROTOR.instantiate(name, false);
    assert_eq!(f.set_real(&[vr::DRIVE_OMEGA], &[857.0]), OK);
    assert_eq!(f.set_real(&[vr::ROTOR_X], &[0.9 * CLEARANCE]), OK);
    f.initialize();
    f
}

/// `n` steps of `h` from `t`, each OK; the end time.
fn steps(f: &Fmu, mut t: f64, h: f64, n: usize) -> f64 {
    for _ in 0..n {
        let s = f.do_step(t, h);
        assert_eq!(s, OK, "step at t = {t}: {:#?}", f.log.take());
        t += h;
    }
    f.log.expect_silent();
    t
}

/// The end time of `n` steps of `H` from 0, accumulated as an importer (and [`steps`]) does.
fn t_after(n: usize) -> f64 {
    (0..n).fold(0.0, |t, _| t + H)
}

/// Every Real output after each of `n` steps of `h`, as bits.
fn trajectory(f: &Fmu, n: usize) -> Vec<Vec<u64>> {
    let outputs = real_outputs();
    let mut t = 0.0;
    (0..n)
        .map(|_| {
            assert_eq!(f.do_step(t, H), OK, "{:#?}", f.log.take());
            t += H;
            let (s, values) = f.get_real(&outputs);
            assert_eq!(s, OK);
            values.iter().map(|x| x.to_bits()).collect()
        })
        .collect()
}

/// A Real that no run could produce, to make the input reaching the model unmistakable:
/// an AMB force so large that the integrator cannot take a single step.
const IMPOSSIBLE_FORCE: f64 = 1e20;

// ----- raw instantiation ------------------------------------------------------------------------

fn try_instantiate(
    name: Option<&CStr>,
    fmu_type: fmi2Type,
    guid: Option<&CStr>,
    functions: Option<&fmi2CallbackFunctions>,
) -> fmi2Component {
    let api = ROTOR.api();
    unsafe {
        (api.instantiate.unwrap())(
            name.map_or(ptr::null(), CStr::as_ptr),
            fmu_type,
            guid.map_or(ptr::null(), CStr::as_ptr),
            c"file:///nonexistent/resources".as_ptr(),
            functions.map_or(ptr::null(), |f| f as *const _),
            0,
            0,
        )
    }
}

// ----- the library ------------------------------------------------------------------------------

/// The functions this library must export: the FMI 2.0 common, Co-Simulation and Model
/// Exchange functions (25 + 9 + 10).
fn expected_symbols() -> BTreeSet<&'static str> {
    let groups = [Group::Common, Group::CoSimulation, Group::ModelExchange];
    groups.into_iter().flat_map(symbols).collect()
}

#[test]
fn every_fmi2_function_resolves_by_its_c_name() {
    let api = ROTOR.api();
    assert_eq!(expected_symbols().len(), 44);
    assert!(api.set_time.is_some() && api.get_nominals_of_continuous_states.is_some());
    let version = unsafe { CStr::from_ptr((api.get_version.unwrap())()) };
    assert_eq!(version.to_str(), Ok("2.0"));
    let platform = unsafe { CStr::from_ptr((api.get_types_platform.unwrap())()) };
    assert_eq!(platform.to_str(), Ok("default"));
}

/// With the controller's `the_dynamic_symbol_table_exports_only_fmi_functions`
/// (fmu/amb_controller/tests/fmi2_abi.rs), this is what proves that `cargo build --workspace
/// --release` builds both FMU libraries with exactly their standard exports: the FMI 2.0
/// functions above and every function of the FMI 3.0 header (the same library serves both
/// archives; its FMI 3.0 side is tested in tests/fmi3_abi.rs), nothing else.
#[test]
fn the_dynamic_symbol_table_exports_only_fmi_functions() {
    fmi_harness::assert_exports_fmi2_and_all_of_fmi3(
        &ROTOR.path().unwrap(),
        expected_symbols(),
        44,
    );
}

// ----- fmi2Instantiate --------------------------------------------------------------------------

#[test]
fn instantiate_refuses_bad_arguments_with_one_message() {
    let recorder = Recorder::default();
    let functions = recorder.callbacks();
    let guid = ROTOR.guid();
    let cs = fmi2Type_fmi2CoSimulation;

    let wrong = c"{00000000-0000-0000-0000-000000000000}";
    assert!(try_instantiate(Some(c"rotor"), cs, Some(wrong), Some(&functions)).is_null());
    let r = recorder.expect_one(
        ERROR,
        &[
            "fmi2Instantiate",
            "fmuGUID",
            wrong.to_str().unwrap(),
            &guid.to_string_lossy(),
        ],
    );
    assert_eq!(r.instance, "rotor");

    assert!(try_instantiate(Some(c"rotor"), cs, None, Some(&functions)).is_null());
    recorder.expect_one(ERROR, &["fmi2Instantiate", "fmuGUID", "NULL"]);

    assert!(try_instantiate(Some(c""), cs, Some(&guid), Some(&functions)).is_null());
    recorder.expect_one(ERROR, &["fmi2Instantiate", "instanceName", "empty"]);

    assert!(try_instantiate(None, cs, Some(&guid), Some(&functions)).is_null());
    recorder.expect_one(ERROR, &["fmi2Instantiate", "instanceName", "NULL"]);

    // Model Exchange is offered in the same library.
    let me = fmi2Type_fmi2ModelExchange;
    let c = try_instantiate(Some(c"rotor"), me, Some(&guid), Some(&functions));
    assert!(!c.is_null());
    unsafe { (ROTOR.api().free_instance.unwrap())(c) };
    recorder.expect_silent();
    assert!(try_instantiate(Some(c"rotor"), 7, Some(&guid), Some(&functions)).is_null());
    recorder.expect_one(
        ERROR,
        &["fmi2Instantiate", "fmuType = 7", "not an fmi2Type"],
    );

    // Without callbacks or without a logger nothing can be reported: NULL, and no crash.
    assert!(try_instantiate(Some(c"rotor"), cs, Some(&guid), None).is_null());
    let no_logger = fmi2CallbackFunctions {
        logger: None,
        ..functions
    };
    assert!(try_instantiate(Some(c"rotor"), cs, Some(&guid), Some(&no_logger)).is_null());
    recorder.expect_silent();

    // The good call (with a resource URI) works, and the strings need not outlive it.
    let name = CString::new("rotor").unwrap();
    let c = try_instantiate(Some(&name), cs, Some(&guid), Some(&functions));
    drop(name);
    assert!(!c.is_null());
    unsafe { (ROTOR.api().free_instance.unwrap())(c) };
    recorder.expect_silent();
}

// ----- the state machine ----------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq)]
enum St {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

const ALL_STATES: [St; 6] = [
    St::Instantiated,
    St::InitializationMode,
    St::StepComplete,
    St::StepFailed,
    St::Terminated,
    St::Error,
];

impl St {
    fn name(self) -> &'static str {
        match self {
            St::Instantiated => "Instantiated",
            St::InitializationMode => "InitializationMode",
            St::StepComplete => "StepComplete",
            St::StepFailed => "StepFailed",
            St::Terminated => "Terminated",
            St::Error => "Error",
        }
    }
}

/// An instance of the touchdown scenario brought into `state`, with an empty log. Beyond
/// initialization `amb.Fx` and the tunable `amb.k` differ from their start values.
fn in_state(state: St) -> Fmu {
    let f = ROTOR.instantiate(state.name(), false);
    assert_eq!(
        f.set_real(&[vr::DRIVE_OMEGA, vr::AMB_FX], &[500.0, 7.0]),
        OK
    );
    assert_eq!(f.set_real(&[vr::ROTOR_X], &[0.9 * CLEARANCE]), OK);
    assert_eq!(f.set_boolean(&[vr::AMB_ACTIVE], &[false]), OK);
    if state == St::Instantiated {
        return f;
    }
    assert_eq!(f.setup(None, 0.0, Some(1.0)), OK);
    assert_eq!(f.enter_init(), OK);
    if state == St::InitializationMode {
        f.log.expect_silent();
        return f;
    }
    assert_eq!(f.exit_init(), OK, "{:#?}", f.log.take());
    assert_eq!(f.set_real(&[vr::AMB_K], &[3e6]), OK);
    let t = steps(&f, 0.0, H, 20);
    match state {
        St::StepComplete => {}
        St::StepFailed => {
            assert_eq!(f.set_real(&[vr::AMB_FX], &[IMPOSSIBLE_FORCE]), OK);
            assert_eq!(f.do_step(t, H), DISCARD);
        }
        St::Terminated => assert_eq!(f.terminate(), OK),
        St::Error => {
            assert_eq!(f.do_step(t, -H), ERROR);
        }
        _ => unreachable!(),
    }
    f.log.take();
    f
}

type Call = (&'static str, fn(&Fmu) -> fmi2Status);

/// One call of every function that takes an instance (arguments valid where the call is legal).
const CALLS: &[Call] = &[
    ("fmi2SetupExperiment", |f| f.setup(None, 0.0, None)),
    ("fmi2EnterInitializationMode", |f| f.enter_init()),
    ("fmi2ExitInitializationMode", |f| f.exit_init()),
    ("fmi2Terminate", |f| f.terminate()),
    ("fmi2DoStep", |f| f.do_step(0.0, H)),
    ("fmi2CancelStep", |f| f.cancel_step()),
    ("fmi2GetReal", |f| f.get_real(&[vr::AMB_FX]).0),
    ("fmi2GetInteger", |f| f.get_integer(&[vr::CONTACT_COUNT]).0),
    ("fmi2GetBoolean", |f| f.get_boolean(&[vr::AMB_ACTIVE]).0),
    ("fmi2GetString", |f| f.get_string(&[]).0),
    ("fmi2SetReal", |f| f.set_real(&[vr::AMB_FX], &[1.0])),
    ("fmi2SetInteger", |f| f.set_integer(&[], &[])),
    ("fmi2SetBoolean", |f| {
        f.set_boolean(&[vr::AMB_ACTIVE], &[true])
    }),
    ("fmi2SetString", |f| f.set_string(&[], &[])),
    ("fmi2SetRealInputDerivatives", |f| {
        f.set_real_input_derivatives(vr::AMB_FX, 1, 0.0)
    }),
    ("fmi2GetRealOutputDerivatives", |f| {
        f.get_real_output_derivatives(vr::CONTACT_N, 1).0
    }),
    ("fmi2GetDirectionalDerivative", |f| {
        f.get_directional_derivative(vr::CONTACT_N, vr::AMB_FX).0
    }),
    ("fmi2GetStatus", |f| f.status(DO_STEP_STATUS).0),
    ("fmi2GetRealStatus", |f| {
        f.real_status(LAST_SUCCESSFUL_TIME).0
    }),
    ("fmi2GetIntegerStatus", |f| {
        f.integer_status(DO_STEP_STATUS).0
    }),
    ("fmi2GetBooleanStatus", |f| f.boolean_status(TERMINATED).0),
    ("fmi2GetStringStatus", |f| f.string_status(PENDING_STATUS).0),
];

/// The calls that FMI 2.0.4 §4.2.4 (Co-Simulation state machine) forbids in each state,
/// written from the standard's table rather than from the glue's masks.
fn illegal_in(state: St) -> Vec<&'static str> {
    const STATUS: [&str; 5] = [
        "fmi2GetStatus",
        "fmi2GetRealStatus",
        "fmi2GetIntegerStatus",
        "fmi2GetBooleanStatus",
        "fmi2GetStringStatus",
    ];
    match state {
        St::Instantiated => vec![
            "fmi2ExitInitializationMode",
            "fmi2Terminate",
            "fmi2DoStep",
            "fmi2CancelStep",
            "fmi2GetReal",
            "fmi2GetInteger",
            "fmi2GetBoolean",
            "fmi2GetString",
            "fmi2GetRealOutputDerivatives",
            "fmi2GetDirectionalDerivative",
            STATUS[0],
            STATUS[1],
            STATUS[2],
            STATUS[3],
            STATUS[4],
        ],
        St::InitializationMode => vec![
            "fmi2SetupExperiment",
            "fmi2EnterInitializationMode",
            "fmi2Terminate",
            "fmi2DoStep",
            "fmi2CancelStep",
            "fmi2GetRealOutputDerivatives",
            STATUS[0],
            STATUS[1],
            STATUS[2],
            STATUS[3],
            STATUS[4],
        ],
        St::StepComplete => vec![
            "fmi2SetupExperiment",
            "fmi2EnterInitializationMode",
            "fmi2ExitInitializationMode",
            "fmi2CancelStep",
        ],
        // As after fmi2Terminate, but fmi2Terminate itself is legal in Step Failed.
        St::StepFailed => REFUSED_WHEN_TERMINATED_OR_IN_ERROR
            .iter()
            .filter(|&&name| name != "fmi2Terminate")
            .copied()
            .collect(),
        St::Terminated | St::Error => REFUSED_WHEN_TERMINATED_OR_IN_ERROR.to_vec(),
    }
}

#[test]
fn every_function_in_a_wrong_state_is_an_illegal_call_sequence() {
    let mut checked = 0;
    for state in ALL_STATES {
        for name in illegal_in(state) {
            let (_, call) = CALLS
                .iter()
                .find(|(n, _)| *n == name)
                .unwrap_or_else(|| panic!("no call for {name}"));
            let f = in_state(state);
            assert_eq!(call(&f), ERROR, "{name} in {state:?}");
            let r = f.expect_one(
                ERROR,
                &[
                    &format!("{name}: "),
                    "illegal call sequence",
                    &format!("state {}", state.name()),
                ],
            );
            assert!(r.message.starts_with(name), "{r:?}");
            // The instance is now in Error: only reset, free, set-state and getters are
            // accepted, and fmi2Reset makes it usable again.
            assert_eq!(f.do_step(0.0, H), ERROR, "{name} in {state:?}");
            f.expect_one(
                ERROR,
                &["fmi2DoStep", "illegal call sequence", "state Error"],
            );
            assert_eq!(f.reset(), OK);
            f.initialize();
            steps(&f, 0.0, H, 2);
            checked += 1;
        }
    }
    assert!(checked >= 50, "{checked}");
}

#[test]
fn do_step_before_initialization_and_set_after_terminate() {
    let f = ROTOR.instantiate("early", false);
    assert_eq!(f.do_step(0.0, H), ERROR);
    f.expect_one(
        ERROR,
        &["fmi2DoStep", "illegal call sequence", "state Instantiated"],
    );

    let f = touchdown("late");
    steps(&f, 0.0, H, 3);
    assert_eq!(f.terminate(), OK);
    assert_eq!(f.set_real(&[vr::AMB_FX], &[1.0]), ERROR);
    f.expect_one(
        ERROR,
        &["fmi2SetReal", "illegal call sequence", "state Terminated"],
    );
}

#[test]
fn getters_and_status_answer_in_the_error_state() {
    let f = in_state(St::Error);
    let (s, fx) = f.get_real(&[vr::AMB_FX]);
    assert_eq!((s, fx[0]), (OK, 7.0));
    assert_eq!(f.real_status(LAST_SUCCESSFUL_TIME), (OK, t_after(20)));
    f.log.expect_silent();
}

// ----- value references and values -------------------------------------------------------------

#[test]
fn unknown_value_references_are_errors_naming_them() {
    let unknown = UNKNOWN_VR.to_string();
    let unknown = format!("unknown value reference {unknown}");
    type Probe = (&'static str, fn(&Fmu) -> fmi2Status);
    let getters: &[Probe] = &[
        ("fmi2GetReal", |f| f.get_real(&[vr::AMB_FX, UNKNOWN_VR]).0),
        ("fmi2GetInteger", |f| f.get_integer(&[UNKNOWN_VR]).0),
        ("fmi2GetBoolean", |f| f.get_boolean(&[UNKNOWN_VR]).0),
        ("fmi2GetString", |f| f.get_string(&[UNKNOWN_VR]).0),
    ];
    for (name, get) in getters {
        let f = in_state(St::InitializationMode);
        assert_eq!(get(&f), ERROR, "{name}");
        f.expect_one(ERROR, &[name, &unknown]);
    }
    let setters: &[Probe] = &[
        ("fmi2SetReal", |f| f.set_real(&[UNKNOWN_VR], &[1.0])),
        ("fmi2SetInteger", |f| f.set_integer(&[UNKNOWN_VR], &[1])),
        ("fmi2SetBoolean", |f| f.set_boolean(&[UNKNOWN_VR], &[true])),
        ("fmi2SetString", |f| f.set_string(&[UNKNOWN_VR], &[c"x"])),
    ];
    for (name, set) in setters {
        for state in [St::Instantiated, St::StepComplete] {
            let f = in_state(state);
            assert_eq!(set(&f), ERROR, "{name} in {state:?}");
            f.expect_one(ERROR, &[name, &unknown]);
        }
    }

    // A value reference of another type: named as the likely mix-up.
    let f = in_state(St::StepComplete);
    assert_eq!(f.get_real(&[vr::AMB_ACTIVE]).0, ERROR);
    f.expect_one(
        ERROR,
        &["fmi2GetReal", "unknown value reference 3", "'amb.active'"],
    );
    let f = in_state(St::StepComplete);
    assert_eq!(f.set_boolean(&[vr::AMB_FX], &[true]), ERROR);
    f.expect_one(
        ERROR,
        &["fmi2SetBoolean", "unknown value reference 1", "'amb.Fx'"],
    );
    let f = in_state(St::StepComplete);
    assert_eq!(f.get_integer(&[vr::CLEARANCE]).0, ERROR);
    f.expect_one(ERROR, &["fmi2GetInteger", "vr 105", "'clearance'"]);
}

#[test]
fn a_refused_set_changes_nothing() {
    let f = in_state(St::StepComplete);
    // The first element is fine, the second unknown: neither is applied.
    assert_eq!(f.set_real(&[vr::AMB_FY, UNKNOWN_VR], &[123.0, 1.0]), ERROR);
    f.expect_one(ERROR, &["fmi2SetReal", "unknown value reference 9999"]);
    assert_eq!(f.real(vr::AMB_FY), 0.0);
    let f = in_state(St::StepComplete);
    assert_eq!(
        f.set_real(&[vr::AMB_FY, vr::AMB_K], &[123.0, f64::NAN]),
        ERROR
    );
    f.expect_one(ERROR, &["fmi2SetReal", "'amb.k'", "NaN"]);
    assert_eq!(f.real(vr::AMB_FY), 0.0);
    assert_eq!(f.real(vr::AMB_K), 3e6);
}

#[test]
fn a_fixed_parameter_cannot_be_set_after_initialization() {
    for (vr, name) in [
        (vr::CLEARANCE, "'clearance' (vr 105)"),
        (vr::ROTOR_M, "'rotor.m' (vr 100)"),
        (vr::SOLVER_RTOL, "'solver.rtol' (vr 150)"),
    ] {
        let f = in_state(St::StepComplete);
        assert_eq!(f.set_real(&[vr], &[1e-3]), ERROR, "{name}");
        f.expect_one(ERROR, &["fmi2SetReal", name, "fixed parameter"]);
    }
    let f = in_state(St::StepComplete);
    assert_eq!(f.set_integer(&[vr::CONTACT_LAW], &[1]), ERROR);
    f.expect_one(
        ERROR,
        &[
            "fmi2SetInteger",
            "'contact.law' (vr 113)",
            "fixed parameter",
        ],
    );
    // A state is an output: settable before initialization only.
    let f = in_state(St::StepComplete);
    assert_eq!(f.set_real(&[vr::ROTOR_X], &[0.0]), ERROR);
    f.expect_one(ERROR, &["fmi2SetReal", "'rotor.x' (vr 200)"]);
    // Tunable parameters and inputs can be set between steps, and act.
    let f = in_state(St::StepComplete);
    assert_eq!(f.set_real(&[vr::AMB_K, vr::CONTACT_MU], &[2e6, 0.02]), OK);
    assert_eq!(f.set_boolean(&[vr::AMB_ACTIVE], &[true]), OK);
    assert_eq!(f.real(vr::AMB_K), 2e6);
    steps(&f, t_after(20), H, 2);
}

/// Fixed parameters (`causality="parameter" variability="fixed"`, no `initial` attribute, so
/// `initial="exact"` by FMI 2.0 §2.2.7) are settable in Instantiated and in initialization
/// mode.
#[test]
fn fixed_parameters_can_be_set_before_initialization() {
    let f = ROTOR.instantiate("params", false);
    assert_eq!(
        f.set_real(&[vr::ROTOR_M], &[4.0]),
        OK,
        "{:#?}",
        f.log.take()
    );
    assert_eq!(
        f.set_integer(&[vr::CONTACT_LAW], &[1]),
        OK,
        "{:#?}",
        f.log.take()
    );
    assert_eq!(f.set_real(&[vr::AMB_K], &[2e6]), OK, "{:#?}", f.log.take());
    assert_eq!(f.setup(None, 0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(
        f.set_real(&[vr::CLEARANCE], &[4e-4]),
        OK,
        "{:#?}",
        f.log.take()
    );
    assert_eq!(f.real(vr::ROTOR_M), 4.0);
    assert_eq!(f.real(vr::CLEARANCE), 4e-4);
    assert_eq!(f.integer(vr::CONTACT_LAW), 1);
    assert_eq!(f.exit_init(), OK);
    steps(&f, 0.0, H, 2);
}

#[test]
fn non_finite_reals_are_refused_naming_the_variable_and_value() {
    for state in [St::Instantiated, St::InitializationMode, St::StepComplete] {
        assert_non_finite_refused(|| in_state(state), vr::AMB_FX, "'amb.Fx' (vr 1)", 7.0);
    }
    // A tunable parameter between steps.
    let between_steps = || in_state(St::StepComplete);
    assert_non_finite_refused(between_steps, vr::AMB_K, "'amb.k' (vr 103)", 3e6);
}

#[test]
fn non_finite_reals_are_refused_for_a_fixed_parameter() {
    for (value, text) in NON_FINITE {
        let f = ROTOR.instantiate("nan", false);
        assert_eq!(f.set_real(&[vr::ROTOR_M], &[value]), ERROR);
        f.expect_one(
            ERROR,
            &["fmi2SetReal", "'rotor.m' (vr 100)", text, "finite"],
        );
    }
}

#[test]
fn out_of_range_enumerations_are_errors_naming_the_variable() {
    for (vr, value, name) in [
        (vr::CONTACT_LAW, 3, "contact.law"),
        (vr::CONTACT_LAW, 0, "contact.law"),
        (vr::BEARING_MOUNT, 0, "bearing.mount"),
        (vr::BEARING_MOUNT, -1, "bearing.mount"),
    ] {
        let f = ROTOR.instantiate("enum", false);
        assert_eq!(f.set_integer(&[vr], &[value]), ERROR, "{name} = {value}");
        f.expect_one(
            ERROR,
            &["fmi2SetInteger", name, &format!("= {value}"), "not one of"],
        );
    }
}

#[test]
fn impossible_parameters_are_rejected_at_exit_initialization() {
    for (vr, value, name) in [
        (vr::ROTOR_M, -1.0, "rotor.m"),
        (vr::CLEARANCE, 0.0, "clearance"),
    ] {
        let f = ROTOR.instantiate("impossible", false);
        assert_eq!(f.set_real(&[vr], &[value]), OK, "{:#?}", f.log.take());
        assert_eq!(f.setup(None, 0.0, None), OK);
        assert_eq!(f.enter_init(), OK);
        assert_eq!(f.exit_init(), ERROR, "{name} = {value}");
        f.expect_one(
            ERROR,
            &["fmi2ExitInitializationMode", name, &format!("{value}")],
        );
    }
}

#[test]
fn an_impossible_tunable_parameter_is_refused_between_steps() {
    let f = in_state(St::StepComplete);
    assert_eq!(f.set_real(&[vr::AMB_K], &[-1.0]), ERROR);
    f.expect_one(ERROR, &["fmi2SetReal", "amb.k", "-1"]);
    assert_eq!(f.real(vr::AMB_K), 3e6, "unchanged");
}

// ----- fmi2DoStep arguments ---------------------------------------------------------------------

#[test]
fn the_step_size_must_be_positive_and_finite() {
    for (h, text) in [
        (0.0, "0.0"),
        (-1e-4, "-0.0001"),
        (f64::NAN, "NaN"),
        (f64::INFINITY, "inf"),
    ] {
        let f = in_state(St::StepComplete);
        assert_eq!(f.do_step(t_after(20), h), ERROR, "h = {h}");
        f.expect_one(
            ERROR,
            &[
                "fmi2DoStep",
                &format!("communicationStepSize = {text}"),
                "> 0",
            ],
        );
    }
}

#[test]
fn a_step_must_start_at_the_end_of_the_previous_one() {
    for t in [0.0, 10.0 * H, 21.0 * H, f64::NAN] {
        let f = in_state(St::StepComplete); // at t = 20 H
        assert_eq!(f.do_step(t, H), ERROR, "t = {t}");
        f.expect_one(
            ERROR,
            &[
                "fmi2DoStep",
                &format!("currentCommunicationPoint = {t:?}"),
                &format!("t = {:?}", t_after(20)),
            ],
        );
    }
    // Round-off of an importer's `t += h` is tolerated.
    let f = touchdown("roundoff");
    let t = steps(&f, 0.0, H, 10); // 0.0009999999999999998 or so
    assert_eq!(f.do_step(10.0 * H, H), OK, "{:#?}", f.log.take());
    assert_eq!(
        f.do_step(t + H * (1.0 + 1e-12), H),
        OK,
        "{:#?}",
        f.log.take()
    );
}

#[test]
fn no_step_may_end_past_the_stop_time() {
    let stop = 1e-3;
    let f = ROTOR.instantiate("stop", false);
    f.initialize_until(stop);
    // Ten steps of t += h reach the stop time up to round-off: accepted.
    let t = steps(&f, 0.0, H, 10);
    assert_eq!(f.real_status(LAST_SUCCESSFUL_TIME).0, OK);
    assert_eq!(f.do_step(t, H), ERROR);
    f.expect_one(ERROR, &["fmi2DoStep", "stopTime = 0.001"]);

    let f = ROTOR.instantiate("stop", false);
    f.initialize_until(stop);
    assert_eq!(f.do_step(0.0, 2.0 * stop), ERROR);
    f.expect_one(ERROR, &["fmi2DoStep", "ends at 0.002", "stopTime = 0.001"]);
}

// ----- reset and free -----------------------------------------------------------------------

#[test]
fn reset_returns_to_the_start_values_from_every_state() {
    let fresh = ROTOR.instantiate("fresh", false);
    assert_eq!(fresh.enter_init(), OK);
    let start = snapshot(&fresh);
    // The start values of the table, where it states them.
    let (s, reals) = fresh.get_real(&vrs_of(is_real, |v| v.start.is_some()));
    assert_eq!(s, OK);
    let table: Vec<f64> = variables()
        .iter()
        .filter(|v| is_real(&v.base_type) && v.start.is_some())
        .map(|v| v.start.unwrap())
        .collect();
    assert_eq!(reals, table);
    drop(fresh);
    let reference = trajectory(&touchdown("reference"), 100);

    for state in ALL_STATES {
        let f = in_state(state);
        assert_eq!(f.reset(), OK, "{state:?}");
        f.log.expect_silent();
        // Instantiated again: getters are illegal there, so look in initialization mode.
        assert_eq!(f.enter_init(), OK, "{state:?}");
        assert!(snapshot(&f) == start, "{state:?}: values after fmi2Reset");
        // And it runs exactly like a new instance.
        assert_eq!(f.reset(), OK);
        assert_eq!(f.set_real(&[vr::DRIVE_OMEGA], &[857.0]), OK);
        assert_eq!(f.set_real(&[vr::ROTOR_X], &[0.9 * CLEARANCE]), OK);
        f.initialize();
        assert!(
            trajectory(&f, 100) == reference,
            "{state:?}: run after fmi2Reset"
        );
    }
}

#[test]
fn free_without_terminate_in_every_state() {
    for state in ALL_STATES {
        in_state(state).free();
    }
    // NULL is a no-op; the other functions refuse it.
    let api = ROTOR.api();
    unsafe {
        (api.free_instance.unwrap())(ptr::null_mut());
        assert_eq!((api.reset.unwrap())(ptr::null_mut()), ERROR);
        assert_eq!((api.do_step.unwrap())(ptr::null_mut(), 0.0, H, 1), ERROR);
    }
}

fn resident_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

#[test]
fn two_thousand_instantiate_free_cycles() {
    let cycle = |i: usize| {
        let f = ROTOR.instantiate(&format!("cycle{i}"), i.is_multiple_of(2));
        f.initialize();
        assert_eq!(f.do_step(0.0, H), OK);
        f.log.take();
        if i.is_multiple_of(3) {
            assert_eq!(f.terminate(), OK);
        }
        f.free();
    };
    for i in 0..200 {
        cycle(i);
    }
    let before = resident_kib();
    for i in 200..2000 {
        cycle(i);
    }
    if let (Some(before), Some(after)) = (before, resident_kib()) {
        // 1800 leaked instances would be tens of MB; the allocator's noise is far less.
        assert!(
            after < before + 4096,
            "resident memory grew from {before} KiB to {after} KiB over 1800 cycles"
        );
    }
}

// ----- a step the solver cannot finish ----------------------------------------------------------

#[test]
fn a_step_the_solver_cannot_finish_is_a_discard_and_the_instance_can_be_reused() {
    let reference = trajectory(&touchdown("reference"), 100);

    let f = touchdown("discard");
    assert_eq!(f.set_debug_logging(true, &["logStatusDiscard"]), OK);
    let t = steps(&f, 0.0, H, 30);
    let states = [vr::ROTOR_X, vr::ROTOR_Y, vr::ROTOR_VX, vr::ROTOR_VY];
    // An AMB command no bearing could follow: the integrator's step size underflows at once.
    assert_eq!(f.set_real(&[vr::AMB_FX], &[IMPOSSIBLE_FORCE]), OK);
    assert_eq!(f.do_step(t, H), DISCARD);
    let (s, last) = f.real_status(LAST_SUCCESSFUL_TIME);
    assert_eq!(s, OK);
    // The integrator got a little way into the step (1.3e-10 s) before its step size
    // underflowed: the last successful time lies strictly inside the step.
    assert!(
        t < last && last < t + H,
        "last successful time {last} in [{t}, {})",
        t + H
    );
    f.expect_one(
        DISCARD,
        &[
            "fmi2DoStep",
            &format!("step from t = {t:?} to {:?}", t + H),
            &format!("last successful time {last:?}"),
            "could not be completed",
        ],
    );
    assert_eq!(f.status(DO_STEP_STATUS), (OK, DISCARD));
    assert_eq!(f.boolean_status(TERMINATED), (OK, 0));
    // The outputs are those at the last successful time (far off: that force is absurd).
    let (s, at_last) = f.get_real(&states);
    assert_eq!(s, OK);
    assert!(at_last.iter().all(|x| x.is_finite()), "{at_last:?}");
    // StepFailed: terminate is allowed, stepping on is not.
    assert_eq!(f.do_step(last, H), ERROR);
    f.expect_one(
        ERROR,
        &["fmi2DoStep", "illegal call sequence", "StepFailed"],
    );
    assert_eq!(f.reset(), OK);
    assert_eq!(f.set_real(&[vr::DRIVE_OMEGA], &[857.0]), OK);
    assert_eq!(f.set_real(&[vr::ROTOR_X], &[0.9 * CLEARANCE]), OK);
    f.initialize();
    assert!(trajectory(&f, 100) == reference, "run after the reset");

    // Also from the first step, and fmi2Terminate from StepFailed.
    let f = ROTOR.instantiate("first", false);
    assert_eq!(f.set_debug_logging(true, &["logStatusDiscard"]), OK);
    assert_eq!(f.set_real(&[vr::AMB_FY], &[-IMPOSSIBLE_FORCE]), OK);
    f.initialize();
    assert_eq!(f.do_step(0.0, H), DISCARD);
    f.expect_one(DISCARD, &["fmi2DoStep", "could not be completed"]);
    let (s, last) = f.real_status(LAST_SUCCESSFUL_TIME);
    assert!(s == OK && (0.0..H).contains(&last), "{s} {last}");
    assert_eq!(f.terminate(), OK);
    f.log.expect_silent();
}

#[test]
fn a_discard_is_not_logged_unless_its_category_is_enabled() {
    let f = touchdown("quiet");
    assert_eq!(f.set_real(&[vr::AMB_FX], &[IMPOSSIBLE_FORCE]), OK);
    assert_eq!(f.do_step(0.0, H), DISCARD);
    f.log.expect_silent();
}

// ----- instances side by side -------------------------------------------------------------------

const RUN_STEPS: usize = 500; // 0.05 s of 1e-4 s steps

#[test]
fn instances_alternating_and_on_two_threads_are_bit_identical_to_one_alone() {
    let alone = touchdown("alone");
    let reference = trajectory(&alone, RUN_STEPS);
    let contacts = alone.integer(vr::CONTACT_COUNT);
    assert!(
        contacts >= 5,
        "the run should have many contacts, has {contacts}"
    );
    drop(alone);

    // Alternately in one thread.
    let (a, b) = (touchdown("a"), touchdown("b"));
    let outputs = real_outputs();
    let mut t = 0.0;
    for (i, expected) in reference.iter().enumerate() {
        for f in [&a, &b] {
            assert_eq!(f.do_step(t, H), OK);
            let (_, values) = f.get_real(&outputs);
            let bits: Vec<u64> = values.iter().map(|x| x.to_bits()).collect();
            assert!(&bits == expected, "{} differs at step {i}", f.name);
        }
        t += H;
    }

    // Concurrently on two threads.
    let runs: Vec<Vec<Vec<u64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = ["t1", "t2"]
            .map(|name| scope.spawn(move || trajectory(&touchdown(name), RUN_STEPS)))
            .into_iter()
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for run in runs {
        assert!(run == reference, "a threaded run differs");
    }
}

/// docs/fmi-conformance.md: noSetFMUStatePriorToCurrentPoint is true from fmpy and false from fmusim; both must
/// work, and the flag (a promise about rollback) must not change the result.
#[test]
fn the_no_set_prior_flag_does_not_change_the_trajectory() {
    let runs: Vec<Vec<Vec<u64>>> = [true, false]
        .into_iter()
        .map(|flag| {
            let f = touchdown(if flag { "flag-true" } else { "flag-false" });
            let outputs = real_outputs();
            let mut t = 0.0;
            (0..200)
                .map(|_| {
                    assert_eq!(f.do_step_with(t, H, flag), OK);
                    t += H;
                    f.get_real(&outputs).1.iter().map(|x| x.to_bits()).collect()
                })
                .collect()
        })
        .collect();
    assert_eq!(runs[0], runs[1]);
}

/// docs/fmi-conformance.md: an importer may read outputs right after setting inputs, without a step: the
/// outputs with a direct dependency on an input (modelDescription.xml lists amb.forceX as
/// depending on amb.Fx and amb.active) show it at once.
#[test]
fn outputs_reflect_inputs_set_without_a_step() {
    let f = touchdown("feedthrough");
    steps(&f, 0.0, H, 10);
    let before = f.real(vr::AMB_FORCE_X);
    assert_eq!(f.set_real(&[vr::AMB_FX], &[250.0]), OK);
    assert_eq!(
        f.real(vr::AMB_FORCE_X),
        before + 250.0,
        "internal force plus the new input"
    );
    let x = f.real(vr::ROTOR_X);
    let vx = f.real(vr::ROTOR_VX);
    assert_eq!(f.set_boolean(&[vr::AMB_ACTIVE], &[false]), OK);
    assert_eq!(
        f.real(vr::AMB_FORCE_X),
        250.0,
        "the AMB switched off leaves the input alone"
    );
    assert_eq!(
        (f.real(vr::ROTOR_X), f.real(vr::ROTOR_VX)),
        (x, vx),
        "the state is untouched"
    );
}
