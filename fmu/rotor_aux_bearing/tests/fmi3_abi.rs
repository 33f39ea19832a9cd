//! The real RotorAuxBearing library through its FMI 3.0 C ABI (the same cdylib as
//! tests/fmi2_abi.rs, loaded with `dlopen`, every `fmi3*` symbol resolved by its C name): the
//! exports, the FMI 3.0 state machine, bad input, Co-Simulation without early return against
//! FMI 2.0 Co-Simulation of the same library, early return at the located contact events,
//! Model Exchange with a fixed-step importer, and FMU states.
//!
//! Run with `cargo test --release -p rotor_aux_bearing_fmu --test fmi3_abi`.

mod subject;

use fmi_harness::fmi3::{fixed_step_importer, Api, Fmu3, DISCARD, ERROR, NAMES, OK};
use fmi_harness::suite::Kind;
use model_description::fmi3::{event_indicator_value_reference, TIME_VALUE_REFERENCE};
use model_description::{BaseType, Causality};
use rotor_aux_bearing::interface::{self, vr};
use subject::{CLEARANCE, ROTOR, SUBJECT};

const TOKEN: &str = rotor_aux_bearing::GUID;
/// Communication step of the comparisons (fmi2_abi.rs's H).
const H: f64 = 1e-4;

fn api() -> &'static Api {
    ROTOR.api3()
}

fn real_outputs() -> Vec<u32> {
    SUBJECT.value_references(Causality::Output, Kind::Real)
}

/// The last message, which must be the only one, with its status.
fn one_message(f: &Fmu3, status: fmi3::sys::fmi3Status, contains: &[&str]) {
    let records = f.log.take();
    assert_eq!(records.len(), 1, "{records:#?}");
    assert_eq!(records[0].status, status, "{records:#?}");
    for part in contains {
        assert!(
            records[0].message.contains(part),
            "{:?} lacks {part:?}",
            records[0].message
        );
    }
}

/// fmi2_abi.rs's scenario: Ω = 857 rad/s, rotor released at x = 0.9 c, initialized at t = 0.
fn touchdown_cs(event_mode: bool, early_return: bool) -> Fmu3 {
    let f = Fmu3::co_simulation(api(), TOKEN, false, event_mode, early_return);
    assert!(!f.c.is_null(), "{:#?}", f.log.take());
    assert_eq!(f.set_float64(&[vr::DRIVE_OMEGA], &[857.0]), OK);
    assert_eq!(f.set_float64(&[vr::ROTOR_X], &[0.9 * CLEARANCE]), OK);
    assert_eq!(f.enter_initialization_mode(None, 0.0, None), OK);
    assert_eq!(f.exit_initialization_mode(), OK, "{:#?}", f.log.take());
    if event_mode {
        let d = f.update_discrete_states();
        assert_eq!(d.status, OK);
        assert!(!d.discrete_states_need_update && !d.terminate_simulation);
        assert_eq!(f.enter_step_mode(), OK);
    }
    f.log.take();
    f
}

fn touchdown_fmi2(logging: bool) -> fmi_harness::fmi2::Fmu {
    let f = ROTOR.instantiate("fmi2", logging);
    assert_eq!(
        f.set_real(&[vr::DRIVE_OMEGA], &[857.0]),
        fmi_harness::fmi2::OK
    );
    assert_eq!(
        f.set_real(&[vr::ROTOR_X], &[0.9 * CLEARANCE]),
        fmi_harness::fmi2::OK
    );
    f.initialize();
    f
}

// ----- exports ----------------------------------------------------------------------------------

/// Every function of fmi3Functions.h resolves (Api::load fails on a missing one) and
/// fmi3GetVersion is "3.0" (FMI 3.0 §2.3.1, `fmi3Version`).
#[test]
fn every_fmi3_function_resolves_by_its_c_name() {
    assert_eq!(NAMES.len(), 75);
    let version = unsafe { std::ffi::CStr::from_ptr((api().fmi3GetVersion.unwrap())()) };
    assert_eq!(version.to_str(), Ok("3.0"));
}

// ----- instantiation ----------------------------------------------------------------------------

#[test]
fn instantiation_refuses_a_wrong_token_and_scheduled_execution_with_one_message() {
    let f = Fmu3::co_simulation(api(), "{not-the-token}", false, false, false);
    assert!(f.c.is_null());
    let records = f.log.take();
    assert_eq!(records.len(), 1, "{records:#?}");
    assert_eq!(records[0].status, ERROR);
    assert!(records[0].message.contains("{not-the-token}") && records[0].message.contains(TOKEN));
    let f = Fmu3::model_exchange(api(), "{not-the-token}", false);
    assert!(f.c.is_null());
    assert_eq!(f.log.take().len(), 1);
    // Scheduled Execution: NULL, one message naming it.
    let log = Box::<fmi_harness::fmi3::Recorder>::default();
    let token = std::ffi::CString::new(TOKEN).unwrap();
    let c = unsafe {
        (api().fmi3InstantiateScheduledExecution.unwrap())(
            c"se".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            log.environment(),
            fmi_harness::fmi3::Recorder::callback(),
            None,
            None,
            None,
        )
    };
    assert!(c.is_null());
    let records = log.take();
    assert_eq!(records.len(), 1);
    assert!(records[0].message.contains("Scheduled Execution"));
    // Without a logger a refusal is silent, not a crash; with the right token the instance
    // works without a logger.
    let c = unsafe {
        (api().fmi3InstantiateCoSimulation.unwrap())(
            c"quiet".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            1,
            1,
            1,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            None,
            None,
        )
    };
    assert!(!c.is_null());
    unsafe { (api().fmi3FreeInstance.unwrap())(c) };
}

// ----- the state machine ------------------------------------------------------------------------

/// The states the tests put an instance in: the enum `St` and `St::ALL`, every state in the
/// order written.
macro_rules! states {
    ($($(#[$doc:meta])* $state:ident,)*) => {
        #[derive(Clone, Copy, Debug, PartialEq)]
        enum St {
            $($(#[$doc])* $state,)*
        }

        impl St {
            const ALL: &'static [St] = &[$(St::$state),*];
        }
    };
}

states! {
    Instantiated,
    Initialization,
    /// Co-Simulation with event mode, after initialization.
    CsEvent,
    Step,
    /// Model Exchange.
    MeEvent,
    Continuous,
    Terminated,
}

fn in_state(state: St) -> Fmu3 {
    let me = matches!(state, St::MeEvent | St::Continuous);
    let f = if me {
        Fmu3::model_exchange(api(), TOKEN, false)
    } else {
        Fmu3::co_simulation(api(), TOKEN, false, state == St::CsEvent, false)
    };
    assert!(!f.c.is_null());
    if state != St::Instantiated {
        assert_eq!(f.enter_initialization_mode(None, 0.0, None), OK);
    }
    if !matches!(state, St::Instantiated | St::Initialization) {
        assert_eq!(f.exit_initialization_mode(), OK);
    }
    match state {
        St::Continuous => assert_eq!(f.enter_continuous_time_mode(), OK),
        St::Terminated => assert_eq!(f.terminate(), OK),
        _ => {}
    }
    f.log.take();
    f
}

type Call = (&'static str, fn(&Fmu3) -> fmi3::sys::fmi3Status);

/// The calls whose legality the test checks, each by the standard's state tables
/// (FMI 3.0 §3.2.1 Model Exchange, §4.2.1 Co-Simulation).
const CALLS: &[Call] = &[
    ("fmi3EnterInitializationMode", |f| {
        f.enter_initialization_mode(None, 0.0, None)
    }),
    ("fmi3ExitInitializationMode", |f| {
        f.exit_initialization_mode()
    }),
    ("fmi3EnterEventMode", |f| f.enter_event_mode()),
    ("fmi3EnterStepMode", |f| f.enter_step_mode()),
    ("fmi3EnterContinuousTimeMode", |f| {
        f.enter_continuous_time_mode()
    }),
    ("fmi3UpdateDiscreteStates", |f| {
        f.update_discrete_states().status
    }),
    ("fmi3DoStep", |f| f.do_step(0.0, H).status),
    ("fmi3SetTime", |f| f.set_time(0.0)),
    ("fmi3CompletedIntegratorStep", |f| {
        f.completed_integrator_step().0
    }),
    ("fmi3Terminate", |f| f.terminate()),
    ("fmi3GetFloat64", |f| f.get_float64(&[vr::ROTOR_X]).0),
    ("fmi3SetFloat64", |f| f.set_float64(&[vr::AMB_FX], &[0.0])),
];

/// Whether `call` is legal in `state` according to the standard (independently of the
/// glue's table): the expected column of each row.
fn legal(call: &str, state: St) -> bool {
    use St::*;
    match call {
        "fmi3EnterInitializationMode" => state == Instantiated,
        "fmi3ExitInitializationMode" => state == Initialization,
        // Co-Simulation: from Step Mode only with eventModeUsed (not in this fixture).
        "fmi3EnterEventMode" => state == Continuous,
        "fmi3EnterStepMode" => state == CsEvent,
        "fmi3EnterContinuousTimeMode" => state == MeEvent,
        "fmi3UpdateDiscreteStates" => matches!(state, CsEvent | MeEvent),
        "fmi3DoStep" => state == Step,
        "fmi3SetTime" => matches!(state, MeEvent | Continuous),
        "fmi3CompletedIntegratorStep" => state == Continuous,
        "fmi3Terminate" => matches!(state, CsEvent | Step | MeEvent | Continuous),
        "fmi3GetFloat64" => state != Instantiated,
        "fmi3SetFloat64" => state != Terminated,
        other => unreachable!("{other}"),
    }
}

/// Every checked call in every state: legal ones do not answer "illegal call sequence";
/// illegal ones return fmi3Error with one message naming the function, and the instance is
/// still usable: fmi3Reset returns it to Instantiated and it initializes again.
#[test]
fn every_function_in_a_wrong_state_is_an_illegal_call_sequence() {
    for &state in St::ALL {
        for &(name, call) in CALLS {
            let f = in_state(state);
            let status = call(&f);
            let records = f.log.take();
            if legal(name, state) {
                assert!(
                    records.iter().all(|r| !r.message.contains("illegal call")),
                    "{name} in {state:?}: {records:#?}"
                );
            } else {
                assert_eq!(status, ERROR, "{name} in {state:?}: {records:#?}");
                assert_eq!(records.len(), 1, "{name} in {state:?}: {records:#?}");
                assert!(
                    records[0].message.starts_with(name)
                        && records[0].message.contains("illegal call sequence"),
                    "{name} in {state:?}: {:?}",
                    records[0].message
                );
                assert_eq!(f.reset(), OK, "{name} in {state:?}");
                assert_eq!(f.enter_initialization_mode(None, 0.0, None), OK);
                assert_eq!(f.exit_initialization_mode(), OK, "{:#?}", f.log.take());
            }
        }
    }
}

/// Co-Simulation without eventModeUsed has no Event Mode: fmi3EnterEventMode in Step Mode
/// is an error saying so; with it, Step Mode → Event Mode → Step Mode works.
#[test]
fn event_mode_exists_only_with_event_mode_used() {
    let f = in_state(St::Step);
    assert_eq!(f.enter_event_mode(), ERROR);
    one_message(&f, ERROR, &["fmi3EnterEventMode", "eventModeUsed = false"]);
    let f = touchdown_cs(true, true);
    assert_eq!(f.enter_event_mode(), OK);
    assert_eq!(f.update_discrete_states().status, OK);
    assert_eq!(f.enter_step_mode(), OK);
    assert_eq!(f.do_step(0.0, H).status, OK, "{:#?}", f.log.take());
}

// ----- bad input --------------------------------------------------------------------------------

#[test]
fn bad_arguments_are_errors_with_one_message_naming_them() {
    // A NULL instance: fmi3Error, nothing to log to, no crash.
    let status = unsafe { (api().fmi3Terminate.unwrap())(std::ptr::null_mut()) };
    assert_eq!(status, ERROR);
    let f = in_state(St::Step);
    // NULL arrays with a non-zero length.
    let s = unsafe {
        (api().fmi3GetFloat64.unwrap())(f.c, std::ptr::null(), 1, std::ptr::null_mut(), 1)
    };
    assert_eq!(s, ERROR);
    one_message(&f, ERROR, &["fmi3GetFloat64", "valueReferences", "NULL"]);
    let f = in_state(St::Step);
    // An unknown value reference.
    assert_eq!(f.get_float64(&[9999]).0, ERROR);
    one_message(&f, ERROR, &["fmi3GetFloat64", "9999"]);
    let f = in_state(St::Step);
    // nValues != nValueReferences: every variable is a scalar.
    let mut out = [0.0; 2];
    let s = unsafe {
        (api().fmi3GetFloat64.unwrap())(f.c, [vr::ROTOR_X].as_ptr(), 1, out.as_mut_ptr(), 2)
    };
    assert_eq!(s, ERROR);
    one_message(&f, ERROR, &["nValues = 2", "nValueReferences = 1"]);
    // NaN and infinite inputs, named with variable and value.
    for (bad, text) in [(f64::NAN, "NaN"), (f64::INFINITY, "inf")] {
        let f = in_state(St::Step);
        assert_eq!(f.set_float64(&[vr::AMB_FX], &[bad]), ERROR);
        one_message(&f, ERROR, &["fmi3SetFloat64", "amb.Fx", text]);
    }
    // time and the event indicators are calculated.
    let f = in_state(St::Step);
    assert_eq!(f.set_float64(&[TIME_VALUE_REFERENCE], &[1.0]), ERROR);
    one_message(&f, ERROR, &["'time'", "cannot be set"]);
    // Types without variables: nothing to do for no value references, else unknown.
    let f = in_state(St::Step);
    let s = unsafe {
        (api().fmi3GetUInt64.unwrap())(f.c, std::ptr::null(), 0, std::ptr::null_mut(), 0)
    };
    assert_eq!(s, OK);
    let mut u = [0u64];
    let s = unsafe {
        (api().fmi3GetUInt64.unwrap())(f.c, [vr::ROTOR_X].as_ptr(), 1, u.as_mut_ptr(), 1)
    };
    assert_eq!(s, ERROR);
    one_message(
        &f,
        ERROR,
        &["fmi3GetUInt64", "no UInt64 variables", "rotor.x"],
    );
    let f = in_state(St::Step);
    let mut clock = [0u8];
    let s = unsafe { (api().fmi3GetClock.unwrap())(f.c, [1].as_ptr(), 1, clock.as_mut_ptr()) };
    assert_eq!(s, ERROR);
    one_message(&f, ERROR, &["fmi3GetClock", "no Clock variables"]);
    // An impossible parameter is refused at fmi3ExitInitializationMode by name.
    let f = Fmu3::co_simulation(api(), TOKEN, false, false, false);
    assert_eq!(f.set_float64(&[vr::ROTOR_M], &[-3.0]), OK);
    assert_eq!(f.enter_initialization_mode(None, 0.0, None), OK);
    assert_eq!(f.exit_initialization_mode(), ERROR);
    one_message(&f, ERROR, &["fmi3ExitInitializationMode", "rotor.m", "-3"]);
    // Null out-pointers of fmi3DoStep.
    let f = in_state(St::Step);
    let s = unsafe {
        (api().fmi3DoStep.unwrap())(
            f.c,
            0.0,
            H,
            1,
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
        )
    };
    assert_eq!(s, ERROR);
    one_message(&f, ERROR, &["fmi3DoStep", "eventHandlingNeeded", "NULL"]);
}

/// fmi3GetFloat64 on vr 0 is the time; on the event indicators' value references it is
/// what fmi3GetEventIndicators gives (the contract of model_description::fmi3).
#[test]
fn time_and_event_indicators_read_as_float64() {
    let f = touchdown_cs(false, false);
    assert_eq!(f.float64(TIME_VALUE_REFERENCE), 0.0);
    assert_eq!(f.do_step(0.0, 2.5e-3).status, OK);
    assert_eq!(f.float64(TIME_VALUE_REFERENCE), 2.5e-3);
    let f = in_state(St::MeEvent);
    let n = interface::NUMBER_OF_EVENT_INDICATORS as usize;
    assert_eq!(f.number_of_event_indicators(), (OK, n));
    assert_eq!(f.set_time(1.25e-3), OK);
    let mut z = vec![0.0; n];
    assert_eq!(f.get_event_indicators(&mut z), OK);
    let vrs: Vec<u32> = (0..n as u32).map(event_indicator_value_reference).collect();
    let (s, via_float64) = f.get_float64(&vrs);
    assert_eq!(s, OK);
    assert_eq!(via_float64, z);
    assert_eq!(f.float64(TIME_VALUE_REFERENCE), 1.25e-3);
}

/// FMI 3.0 §2.2.6.2: an Enumeration is read and set with fmi3GetInt64/fmi3SetInt64 (fmpy's
/// `setInt64` for `<Enumeration>`), an Integer with the Int32 functions; either pair on the
/// other's variable is an unknown value reference whose one message names the right pair.
#[test]
fn enumerations_are_int64_and_integers_int32() {
    use rotor_aux_bearing::interface::{contact_law, vr::CONTACT_LAW};
    let f = Fmu3::co_simulation(api(), TOKEN, false, false, false);
    assert_eq!(
        f.set_int64(&[CONTACT_LAW], &[i64::from(contact_law::LINEAR)]),
        OK
    );
    assert_eq!(f.enter_initialization_mode(None, 0.0, None), OK);
    assert_eq!(
        f.get_int64(&[CONTACT_LAW]),
        (OK, vec![i64::from(contact_law::LINEAR)])
    );
    f.log.take();
    assert_eq!(f.set_int32(&[CONTACT_LAW], &[contact_law::HERTZ]), ERROR);
    one_message(
        &f,
        ERROR,
        &[
            "fmi3SetInt32",
            "vr 113",
            "contact.law",
            "fmi3GetInt64/fmi3SetInt64",
        ],
    );
    assert_eq!(f.reset(), OK);
    assert_eq!(
        f.set_int64(&[CONTACT_LAW], &[i64::from(i32::MAX) + 1]),
        ERROR
    );
    one_message(&f, ERROR, &["fmi3SetInt64", "contact.law", "2147483648"]);
    assert_eq!(f.reset(), OK);
    assert_eq!(f.enter_initialization_mode(None, 0.0, None), OK);
    // An Integer through Int64 is refused the same way.
    let integer = interface::VARIABLES
        .iter()
        .find(|v| v.base_type == BaseType::Integer)
        .expect("the table has an Integer")
        .value_reference;
    assert_eq!(f.get_int64(&[integer]).0, ERROR);
    one_message(&f, ERROR, &["fmi3GetInt64", "fmi3GetInt32/fmi3SetInt32"]);
}

// ----- Co-Simulation against FMI 2.0 ------------------------------------------------------------

/// Every Real output after each of `n` steps of H, as bits (FMI 2.0).
fn fmi2_trajectory(n: usize) -> Vec<Vec<u64>> {
    let f = touchdown_fmi2(false);
    let outputs = real_outputs();
    let mut t = 0.0;
    (0..n)
        .map(|_| {
            assert_eq!(
                f.do_step(t, H),
                fmi_harness::fmi2::OK,
                "{:#?}",
                f.log.take()
            );
            t += H;
            f.get_real(&outputs).1.iter().map(|x| x.to_bits()).collect()
        })
        .collect()
}

/// Without early return (with or without event mode) fmi3DoStep is fmi2DoStep: over the
/// touchdown's first 0.1 s (1000 steps, several contacts) every Real output after every step
/// is bit for bit the FMI 2.0 one (the same model call; docs/architecture.md).
#[test]
fn co_simulation_without_early_return_is_bit_identical_to_fmi2() {
    let n = 1000;
    let reference = fmi2_trajectory(n);
    let outputs = real_outputs();
    for event_mode in [false, true] {
        let f = touchdown_cs(event_mode, false);
        let mut t = 0.0;
        for (k, expected) in reference.iter().enumerate() {
            let step = f.do_step(t, H);
            assert_eq!(step.status, OK, "{:#?}", f.log.take());
            assert!(!step.early_return && !step.event_handling_needed);
            t += H;
            let (_, values) = f.get_float64(&outputs);
            let bits: Vec<u64> = values.iter().map(|x| x.to_bits()).collect();
            assert_eq!(&bits, expected, "step {k}, event mode {event_mode}");
        }
    }
}

/// The event times FMI 2.0 Co-Simulation logs under logEvents ("… at t = <s> s …", printed
/// with 12 decimals) over `n` steps of H.
fn fmi2_logged_event_times(n: usize) -> (Vec<f64>, Vec<u64>) {
    let f = touchdown_fmi2(true);
    let mut t = 0.0;
    let mut times = Vec::new();
    for _ in 0..n {
        assert_eq!(f.do_step(t, H), fmi_harness::fmi2::OK);
        t += H;
        for r in f.log.take() {
            if r.category == "logEvents" {
                let at = r.message.split("at t = ").nth(1).expect("an event time");
                let value = at.split(' ').next().unwrap().parse::<f64>().unwrap();
                times.push(value);
            }
        }
    }
    let bits = f
        .get_real(&real_outputs())
        .1
        .iter()
        .map(|x| x.to_bits())
        .collect();
    (times, bits)
}

/// With event mode and early return, a master in the manner of fmpy (step to the next grid
/// point; after an early return continue from lastSuccessfulTime to the same grid point,
/// after Event Mode): the times at which fmi3DoStep returns with eventHandlingNeeded are
/// the event times FMI 2.0 logs, to the 12 decimals it prints (5e-13 s plus the rounding of
/// t: 1e-12 s); and since the integrator continues from each event exactly as it does inside
/// one FMI 2.0 step (Integrator::advance_to_first_event), the outputs at the end agree with
/// FMI 2.0 to 1e-12 relative (measured: bit for bit, see the report in docs/architecture.md).
#[test]
fn early_return_stops_at_every_event_fmi2_logs() {
    let n = 1000;
    let (logged, fmi2_end) = fmi2_logged_event_times(n);
    assert!(logged.len() >= 4, "the scenario has contacts: {logged:?}");
    let f = touchdown_cs(true, true);
    let mut t = 0.0;
    let mut returned = Vec::new();
    // The grid accumulated as the FMI 2.0 loop accumulates it.
    let mut grid = 0.0;
    for _ in 0..n {
        grid += H;
        loop {
            let step = f.do_step(t, grid - t);
            assert_eq!(step.status, OK, "{:#?}", f.log.take());
            if step.event_handling_needed {
                returned.push(step.last_successful_time);
                let d = f.handle_event();
                assert!(!d.discrete_states_need_update && !d.terminate_simulation);
                assert!(!d.values_changed && !d.nominals_changed);
            }
            if step.early_return {
                assert!(step.last_successful_time < grid);
                t = step.last_successful_time;
            } else {
                t = grid;
                break;
            }
        }
    }
    assert_eq!(returned.len(), logged.len(), "{returned:?} vs {logged:?}");
    let worst = returned
        .iter()
        .zip(&logged)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let (_, end) = f.get_float64(&real_outputs());
    let identical = end
        .iter()
        .zip(&fmi2_end)
        .filter(|(v, w)| v.to_bits() == **w)
        .count();
    eprintln!(
        "early return: {} events (FMI 2.0 logged {}), worst time difference {worst:e} s, \
         {identical} of {} outputs bit-identical at t = 0.1 s",
        returned.len(),
        logged.len(),
        end.len()
    );
    for (a, b) in returned.iter().zip(&logged) {
        assert!((a - b).abs() <= 1e-12, "event at {a} vs logged {b}");
    }
    let (_, values) = f.get_float64(&real_outputs());
    for (i, (v, w)) in values.iter().zip(&fmi2_end).enumerate() {
        let w = f64::from_bits(*w);
        assert!(
            (v - w).abs() <= 1e-12 * w.abs().max(1e-300) || v.to_bits() == w.to_bits(),
            "output {i}: {v} vs FMI 2.0 {w}"
        );
    }
}

// ----- Model Exchange ---------------------------------------------------------------------------

/// A fixed-step RK4 importer with event location by bisection (the classic ME loop, FMI 3.0
/// §3.1): over the first 0.02 s of the touchdown the times at which an event indicator
/// changes sign agree with the contact events fmi3DoStep's early return reports, to 2e-9 s
/// (RK4 with h = 1 µs has a local error of O(h⁵) in the gap, about 1e-16 m against a
/// penetration rate of order 1e-2 m/s at an onset: 1e-14 s; the bisection stops at 1e-10 s;
/// the margin is for the grazing shape of some losses).
#[test]
fn model_exchange_with_a_fixed_step_importer_finds_the_early_return_event_times() {
    let t_end = 0.02;
    // Co-Simulation reference: the early-return times.
    let cs_events = touchdown_cs(true, true).early_return_events(0.0, t_end);
    assert!(cs_events.len() >= 2, "{cs_events:?}");
    // Model Exchange importer.
    let me = Fmu3::model_exchange(api(), TOKEN, false);
    assert_eq!(me.set_float64(&[vr::DRIVE_OMEGA], &[857.0]), OK);
    assert_eq!(me.set_float64(&[vr::ROTOR_X], &[0.9 * CLEARANCE]), OK);
    assert_eq!(me.enter_initialization_mode(None, 0.0, None), OK);
    assert_eq!(me.exit_initialization_mode(), OK);
    assert_eq!(me.update_discrete_states().status, OK);
    assert_eq!(me.enter_continuous_time_mode(), OK);
    // The contact indicators: z0 (gap) and z1 (Hunt–Crossley factor) change the contact mode;
    // z2 (backward whirl) changes only an output, which early return does not stop at (it is
    // no event of the integrator).
    let me_events = fixed_step_importer(&me, 0.0, t_end, 1e-6, 0..2).events;
    let cs_contact: Vec<f64> = cs_events
        .iter()
        .copied()
        .filter(|&e| e < t_end - 1e-9)
        .collect();
    assert_eq!(
        me_events.len(),
        cs_contact.len(),
        "{me_events:?} vs {cs_contact:?}"
    );
    let worst = me_events
        .iter()
        .zip(&cs_contact)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "model exchange: {} events, worst |t_ME - t_CS| = {worst:e} s",
        me_events.len()
    );
    for (a, b) in me_events.iter().zip(&cs_contact) {
        assert!((a - b).abs() <= 2e-9, "ME {a} vs CS {b}");
    }
}

// ----- FMU state --------------------------------------------------------------------------------

/// Get, step on, set back, step again: bit for bit the same outputs; the serialized state
/// restores in a fresh instance (as in another process: the bytes hold no pointer) and
/// continues bit for bit; an FMI 2.0 state of the same library is refused by name.
#[test]
fn fmu_state_round_trips_in_memory_and_through_bytes() {
    let outputs = real_outputs();
    let f = touchdown_cs(true, true);
    let mut t = 0.0;
    for _ in 0..50 {
        let s = f.do_step(t, H);
        assert_eq!(s.status, OK);
        t = s.last_successful_time;
        if s.event_handling_needed {
            f.handle_event();
        }
    }
    let mut state: fmi3::sys::fmi3FMUState = std::ptr::null_mut();
    assert_eq!(f.get_fmu_state(&mut state), OK);
    let bytes = f.serialize(state);
    let run = |f: &Fmu3, mut t: f64| {
        for _ in 0..200 {
            let s = f.do_step(t, H.min(0.02 - t).max(H));
            assert_eq!(s.status, OK, "{:#?}", f.log.take());
            t = s.last_successful_time;
            if s.event_handling_needed {
                f.handle_event();
            }
        }
        let (_, v) = f.get_float64(&outputs);
        (t, v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>())
    };
    let first = run(&f, t);
    assert_eq!(f.set_fmu_state(state), OK);
    assert_eq!(run(&f, t), first);
    assert_eq!(f.free_fmu_state(&mut state), OK);
    assert!(state.is_null());
    let g = Fmu3::co_simulation(api(), TOKEN, false, true, true);
    let mut restored: fmi3::sys::fmi3FMUState = std::ptr::null_mut();
    assert_eq!(
        g.deserialize(&bytes, &mut restored),
        OK,
        "{:#?}",
        g.log.take()
    );
    assert_eq!(g.set_fmu_state(restored), OK);
    assert_eq!(run(&g, t), first);
    // An FMI 2.0 state of the same library.
    let f2 = touchdown_fmi2(false);
    let fmi2_bytes = f2.serialize(f2.new_state());
    let mut other: fmi3::sys::fmi3FMUState = std::ptr::null_mut();
    assert_eq!(g.deserialize(&fmi2_bytes, &mut other), ERROR);
    let records = g.log.take();
    assert_eq!(records.len(), 1);
    assert!(
        records[0].message.contains("not an FMI 3.0 state"),
        "{records:#?}"
    );
}

/// A step the solver cannot finish is fmi3Discard with lastSuccessfulTime; the instance is
/// in StepDiscarded (fmi3DoStep refused), and an FMU state saved before repairs it.
#[test]
fn a_discarded_step_reports_the_last_successful_time() {
    let f = touchdown_cs(false, false);
    assert_eq!(f.do_step(0.0, H).status, OK);
    let mut state: fmi3::sys::fmi3FMUState = std::ptr::null_mut();
    assert_eq!(f.get_fmu_state(&mut state), OK);
    // A force no integrator can follow (fmi2_abi.rs's IMPOSSIBLE_FORCE).
    assert_eq!(f.set_float64(&[vr::AMB_FX], &[1e20]), OK);
    let s = f.do_step(H, H);
    assert_eq!(s.status, DISCARD, "{:#?}", f.log.take());
    assert!(s.last_successful_time >= H && s.last_successful_time < 2.0 * H);
    assert_eq!(f.do_step(s.last_successful_time, H).status, ERROR);
    assert_eq!(f.set_fmu_state(state), OK);
    assert_eq!(f.set_float64(&[vr::AMB_FX], &[0.0]), OK);
    assert_eq!(f.do_step(H, H).status, OK, "{:#?}", f.log.take());
}
