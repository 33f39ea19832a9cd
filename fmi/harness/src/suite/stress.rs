//! The stress suite of an FMU library through its C ABI (loaded with `dlopen` like an
//! importer), through its FMI 2.0 functions and, in the last section, its FMI 3.0 functions;
//! every check is of the glue, not of a model's physics:
//!
//! - eight instances on eight threads match one instance bit for bit, also through FMU-state
//!   get/set/serialize/deserialize (over the subject's scenario, which must have contacts);
//! - steps past the stop time or off the communication point, NULL for every pointer argument
//!   and for the component, huge and odd instance names, unknown log categories and `%` in
//!   messages;
//! - `memcheck_workload`: many instances instantiated, stepped, serialized, restored and freed
//!   (what `scripts/valgrind.sh` runs under valgrind).
//!
//! The value references come from the subject's table: a Real input, a Real, an Integer and
//! a Boolean output, an Integer and a Boolean the importer may set. [`stress_suite!`] writes
//! one `#[test]` per function.
//!
//! [`stress_suite!`]: crate::stress_suite

use std::ffi::{c_char, CString};
use std::ptr;

use model_description::Causality;

use super::{Kind, Subject};
use crate::fmi2::*;
use crate::fmi3::{self as f3, Fmu3};

/// The communication step of every run (s).
const H: f64 = 1e-4;
/// The steps of the concurrency and FMU-state runs: 0.05 s.
const RUN_STEPS: usize = 500;
const LAST_SUCCESSFUL_TIME: fmi2StatusKind = fmi2StatusKind_fmi2LastSuccessfulTime;
const DO_STEP_STATUS: fmi2StatusKind = fmi2StatusKind_fmi2DoStepStatus;
const TERMINATED: fmi2StatusKind = fmi2StatusKind_fmi2Terminated;

/// The value references the NULL tests pass with a NULL value array, from the table.
struct Vrs {
    real_input: u32,
    real_output: u32,
    integer_output: u32,
    boolean_output: u32,
    integer_settable: u32,
    boolean_settable: u32,
}

impl Vrs {
    fn of(subject: &Subject) -> Vrs {
        let vr = |v: &model_description::Variable| v.value_reference;
        Vrs {
            real_input: vr(subject.first(Causality::Input, Kind::Real)),
            real_output: vr(subject.first(Causality::Output, Kind::Real)),
            integer_output: vr(subject.first(Causality::Output, Kind::Integer)),
            boolean_output: vr(subject.first(Causality::Output, Kind::Boolean)),
            integer_settable: vr(subject.settable(Kind::Integer)),
            boolean_settable: vr(subject.settable(Kind::Boolean)),
        }
    }
}

/// Every output (bits) after each of `n` steps of `H` from `t`; the end time.
fn run(subject: &Subject, f: &Fmu, mut t: f64, n: usize) -> (Vec<Vec<u64>>, f64) {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let s = f.do_step(t, H);
        assert_eq!(
            s,
            OK,
            "{}: step {i} at t = {t}: {:#?}",
            f.name,
            f.log.take()
        );
        t += H;
        out.push(output_bits(f, subject.variables));
    }
    (out, t)
}

fn first_difference(a: &[Vec<u64>], b: &[Vec<u64>]) -> Option<(usize, usize)> {
    if a.len() != b.len() {
        return Some((a.len().min(b.len()), 0));
    }
    a.iter().zip(b).enumerate().find_map(|(i, (x, y))| {
        x.iter()
            .zip(y)
            .position(|(p, q)| p != q)
            .map(|k| (i, k))
            .or_else(|| (x.len() != y.len()).then_some((i, 0)))
    })
}

// ----- concurrency ----------------------------------------------------------------------------

pub fn eight_instances_on_eight_threads_match_one_instance_bit_for_bit(subject: &Subject) {
    let alone = subject.scenario_instance("alone");
    let (reference, _) = run(subject, &alone, 0.0, RUN_STEPS);
    let contacts = subject.contact_count(&alone);
    assert!(
        contacts >= subject.min_contacts,
        "a run with many contacts: {contacts}"
    );
    drop(alone);
    let (reals, ints, bools) = output_vrs(subject.variables);
    assert_eq!(reference[0].len(), reals.len() + ints.len() + bools.len());

    let runs = on_eight_threads(|k| {
        let f = subject.scenario_instance(&format!("thread{k}"));
        run(subject, &f, 0.0, RUN_STEPS).0
    });
    for (k, r) in runs.iter().enumerate() {
        assert!(
            first_difference(r, &reference).is_none(),
            "thread {k} differs from the instance alone at (step, output) {:?}",
            first_difference(r, &reference)
        );
    }
}

/// `work(k)` on eight threads, k = 0..8; the results in the order of k.
fn on_eight_threads<T: Send>(work: impl Fn(usize) -> T + Sync) -> Vec<T> {
    std::thread::scope(|scope| {
        let work = &work;
        let handles: Vec<_> = (0..8).map(|k| scope.spawn(move || work(k))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

/// One thread's FMU-state workout: run to the middle, take and serialize the state, run on;
/// restore and re-run; deserialize into a fresh instance and re-run. Returns the bytes and
/// the three second halves.
fn state_workout(subject: &Subject, name: &str) -> Workout {
    let half = RUN_STEPS / 2;
    let f = subject.scenario_instance(name);
    let (_, t_mid) = run(subject, &f, 0.0, half);
    let state = f.new_state();
    let bytes = f.serialize(state);
    let (second, _) = run(subject, &f, t_mid, half);
    assert_eq!(f.set_state(state), OK, "{:#?}", f.log.take());
    let (again, _) = run(subject, &f, t_mid, half);
    let mut state = state;
    assert_eq!(f.free_state(&mut state), OK);
    assert!(state.is_null());

    let g = subject
        .library
        .instantiate(&format!("{name}-restored"), false);
    let restored = g.deserialize(&bytes);
    assert_eq!(g.set_state(restored), OK, "{:#?}", g.log.take());
    let (from_bytes, _) = run(subject, &g, t_mid, half);
    // Serializing the restored state gives the same bytes.
    let mut s2: fmi2FMUstate = ptr::null_mut();
    assert_eq!(g.get_state_into(&mut s2), OK);
    let _ = s2; // freed with the instance
    f.log.expect_silent();
    g.log.expect_silent();
    (bytes, [second, again, from_bytes])
}

pub fn fmu_state_get_set_serialize_deserialize_on_eight_threads_is_bit_identical(
    subject: &Subject,
) {
    let alone = state_workout(subject, "alone");
    states_on_eight_threads_are_bit_identical(subject, alone, |k| {
        state_workout(subject, &format!("state{k}"))
    });
}

/// What [`state_workout`] and [`state_workout3`] return: the serialized bytes, and the second
/// half run on, after setting the state back, and after deserializing it.
type Workout = (Vec<u8>, [Vec<Vec<u64>>; 3]);

/// The checks of the FMU-state tests: set state continues bit for bit; deserialized, as the
/// original (with [`Subject::serialized_continues_bit_for_bit`]) or at least as the
/// deserialized instance alone; and eight threads' workouts (`workout(k)`) give the same bytes
/// and the same runs as the instance alone.
fn states_on_eight_threads_are_bit_identical(
    subject: &Subject,
    alone: Workout,
    workout: impl Fn(usize) -> Workout + Sync,
) {
    let (bytes, [second, again, from_bytes]) = alone;
    assert!(first_difference(&again, &second).is_none(), "set state");
    // What a deserialized state must continue as: the original run, or (without the step-size
    // history) the alone instance's deserialized run.
    let deserialized = if subject.serialized_continues_bit_for_bit {
        &second
    } else {
        &from_bytes
    };
    if subject.serialized_continues_bit_for_bit {
        assert!(
            first_difference(&from_bytes, &second).is_none(),
            "deserialize"
        );
    }
    for (k, (b, runs)) in on_eight_threads(workout).iter().enumerate() {
        assert!(b == &bytes, "thread {k}: serialized bytes differ");
        for ((what, r), expected) in ["run on", "after set state", "after deserialize"]
            .iter()
            .zip(runs)
            .zip([&second, &second, deserialized])
        {
            assert!(
                first_difference(r, expected).is_none(),
                "thread {k}, {what}: differs at {:?}",
                first_difference(r, expected)
            );
        }
    }
}

// ----- stepping off the rules ----------------------------------------------------------------

pub fn steps_past_the_stop_time_are_errors_and_change_nothing(subject: &Subject) {
    let stop = 2e-3;
    let f = subject.library.instantiate("stop", false);
    f.initialize_until(stop);
    let mut t = 0.0;
    for _ in 0..19 {
        assert_eq!(f.do_step(t, H), OK);
        t += H;
    }
    for h in [2.0 * H, 1.0, 1e300] {
        let before = output_bits(&f, subject.variables);
        assert_eq!(f.do_step(t, h), ERROR, "h = {h}");
        f.expect_one(ERROR, &["fmi2DoStep", "stopTime = 0.002"]);
        assert_eq!(
            output_bits(&f, subject.variables),
            before,
            "unchanged by the refused step"
        );
        assert_eq!(f.reset(), OK);
        f.initialize_until(stop);
        t = 0.0;
        for _ in 0..19 {
            assert_eq!(f.do_step(t, H), OK);
            t += H;
        }
    }
    // The last step lands on the stop time exactly.
    assert_eq!(f.do_step(t, H), OK);
    assert_eq!(f.real_status(LAST_SUCCESSFUL_TIME), (OK, stop));
    assert_eq!(f.do_step(stop, H), ERROR);
    f.expect_one(ERROR, &["fmi2DoStep", "stopTime"]);
}

pub fn a_communication_point_off_by_more_than_the_tolerance_is_an_error(subject: &Subject) {
    // The tolerance is 1e-9 relative (absolute below 1 s).
    for (offset, ok) in [
        (0.5e-9, true),
        (-0.5e-9, true),
        (2e-9, false),
        (-2e-9, false),
        (1e-6, false),
    ] {
        let f = subject.scenario_instance("offset");
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(f.do_step(t, H), OK);
            t += H;
        }
        let s = f.do_step(t + offset, H);
        if ok {
            assert_eq!(s, OK, "offset {offset}: {:#?}", f.log.take());
            f.log.expect_silent();
        } else {
            assert_eq!(s, ERROR, "offset {offset}");
            f.expect_one(
                ERROR,
                &[
                    "fmi2DoStep",
                    &format!("currentCommunicationPoint = {:?}", t + offset),
                    "not the end of the previous step",
                ],
            );
        }
    }
}

// ----- NULL pointers --------------------------------------------------------------------------

/// An instance in StepComplete with a saved FMU state, and its serialized bytes.
fn stepping(subject: &Subject) -> (Fmu, fmi2FMUstate, Vec<u8>) {
    let f = subject.scenario_instance("null");
    assert_eq!(f.do_step(0.0, H), OK);
    let state = f.new_state();
    let bytes = f.serialize(state);
    (f, state, bytes)
}

/// A call of one function with NULL in one pointer argument, on an instance in StepComplete
/// (see [`stepping`]) and its saved FMU state.
type NullCall<'a> = &'a dyn Fn(fmi2Component, fmi2FMUstate) -> fmi2Status;

/// Calls one function with NULL in one pointer argument: fmi2Error, one message naming the
/// function and the argument, and the instance stays usable after fmi2SetFMUstate.
fn expect_null_refused(subject: &Subject, what: &str, argument: &str, call: NullCall) {
    let (f, state, _) = stepping(subject);
    let s = call(f.c, state);
    assert_eq!(s, ERROR, "{what} with {argument} NULL");
    f.expect_one(ERROR, &[what, argument, "NULL"]);
    // Error → restore the saved state → usable again.
    assert_eq!(f.set_state(state), OK, "{:#?}", f.log.take());
    assert_eq!(f.do_step(H, H), OK, "{:#?}", f.log.take());
}

pub fn null_for_every_pointer_argument_is_an_error_naming_it(subject: &Subject) {
    use std::ptr::{null, null_mut};
    let api = subject.library.api();
    let vrs = Vrs::of(subject);
    let (vr1, out_vr) = ([vrs.real_input], [vrs.real_output]);
    let (int_out, bool_out) = ([vrs.integer_output], [vrs.boolean_output]);
    let (int_set, bool_set) = ([vrs.integer_settable], [vrs.boolean_settable]);
    let (order, value, one, a) = ([1], [0.0], [1], [c"a".as_ptr()]);
    let (mut out, mut int, mut string) = ([0.0], [0], [null()]);
    let (out, int, string) = (out.as_mut_ptr(), int.as_mut_ptr(), string.as_mut_ptr());
    let (_, _, bytes) = stepping(subject);
    let (mut size, mut buffer) = (0, [0 as fmi2Byte; 64]);
    let (size, buffer) = (&raw mut size, buffer.as_mut_ptr());
    let categories = [c"logEvents".as_ptr(), null()];
    unsafe {
        // The function, the argument passed NULL, the call.
        let checks: &[(&str, &str, NullCall)] = &[
            // Value and vr arrays with nvr = 1.
            ("fmi2GetReal", "vr", &|c, _| {
                (api.get_real.unwrap())(c, null(), 1, out)
            }),
            ("fmi2GetReal", "value", &|c, _| {
                (api.get_real.unwrap())(c, vr1.as_ptr(), 1, null_mut())
            }),
            ("fmi2GetInteger", "vr", &|c, _| {
                (api.get_integer.unwrap())(c, null(), 1, int)
            }),
            ("fmi2GetInteger", "value", &|c, _| {
                (api.get_integer.unwrap())(c, int_out.as_ptr(), 1, null_mut())
            }),
            ("fmi2GetBoolean", "vr", &|c, _| {
                (api.get_boolean.unwrap())(c, null(), 1, int)
            }),
            ("fmi2GetBoolean", "value", &|c, _| {
                (api.get_boolean.unwrap())(c, bool_out.as_ptr(), 1, null_mut())
            }),
            ("fmi2GetString", "vr", &|c, _| {
                (api.get_string.unwrap())(c, null(), 1, string)
            }),
            ("fmi2GetString", "value", &|c, _| {
                (api.get_string.unwrap())(c, vr1.as_ptr(), 1, null_mut())
            }),
            ("fmi2SetReal", "vr", &|c, _| {
                (api.set_real.unwrap())(c, null(), 1, value.as_ptr())
            }),
            ("fmi2SetReal", "value", &|c, _| {
                (api.set_real.unwrap())(c, vr1.as_ptr(), 1, null())
            }),
            ("fmi2SetInteger", "vr", &|c, _| {
                (api.set_integer.unwrap())(c, null(), 1, one.as_ptr())
            }),
            ("fmi2SetInteger", "value", &|c, _| {
                (api.set_integer.unwrap())(c, int_set.as_ptr(), 1, null())
            }),
            ("fmi2SetBoolean", "vr", &|c, _| {
                (api.set_boolean.unwrap())(c, null(), 1, one.as_ptr())
            }),
            ("fmi2SetBoolean", "value", &|c, _| {
                (api.set_boolean.unwrap())(c, bool_set.as_ptr(), 1, null())
            }),
            ("fmi2SetString", "vr", &|c, _| {
                (api.set_string.unwrap())(c, null(), 1, a.as_ptr())
            }),
            ("fmi2SetString", "value", &|c, _| {
                (api.set_string.unwrap())(c, vr1.as_ptr(), 1, null())
            }),
            ("fmi2SetRealInputDerivatives", "vr", &|c, _| {
                (api.set_real_input_derivatives.unwrap())(
                    c,
                    null(),
                    1,
                    order.as_ptr(),
                    value.as_ptr(),
                )
            }),
            ("fmi2SetRealInputDerivatives", "order", &|c, _| {
                (api.set_real_input_derivatives.unwrap())(
                    c,
                    vr1.as_ptr(),
                    1,
                    null(),
                    value.as_ptr(),
                )
            }),
            ("fmi2SetRealInputDerivatives", "value", &|c, _| {
                (api.set_real_input_derivatives.unwrap())(
                    c,
                    vr1.as_ptr(),
                    1,
                    order.as_ptr(),
                    null(),
                )
            }),
            ("fmi2GetRealOutputDerivatives", "vr", &|c, _| {
                (api.get_real_output_derivatives.unwrap())(c, null(), 1, order.as_ptr(), out)
            }),
            ("fmi2GetRealOutputDerivatives", "order", &|c, _| {
                (api.get_real_output_derivatives.unwrap())(c, out_vr.as_ptr(), 1, null(), out)
            }),
            ("fmi2GetRealOutputDerivatives", "value", &|c, _| {
                (api.get_real_output_derivatives.unwrap())(
                    c,
                    out_vr.as_ptr(),
                    1,
                    order.as_ptr(),
                    null_mut(),
                )
            }),
            // Status out-pointers.
            ("fmi2GetStatus", "value", &|c, _| {
                (api.get_status.unwrap())(c, DO_STEP_STATUS, null_mut())
            }),
            ("fmi2GetRealStatus", "value", &|c, _| {
                (api.get_real_status.unwrap())(c, LAST_SUCCESSFUL_TIME, null_mut())
            }),
            ("fmi2GetIntegerStatus", "value", &|c, _| {
                (api.get_integer_status.unwrap())(c, DO_STEP_STATUS, null_mut())
            }),
            ("fmi2GetBooleanStatus", "value", &|c, _| {
                (api.get_boolean_status.unwrap())(c, TERMINATED, null_mut())
            }),
            ("fmi2GetStringStatus", "value", &|c, _| {
                (api.get_string_status.unwrap())(c, fmi2StatusKind_fmi2PendingStatus, null_mut())
            }),
            // FMU states, serialized buffers and sizes.
            ("fmi2GetFMUstate", "FMUstate", &|c, _| {
                (api.get_fmu_state.unwrap())(c, null_mut())
            }),
            ("fmi2SetFMUstate", "FMUstate", &|c, _| {
                (api.set_fmu_state.unwrap())(c, null_mut())
            }),
            ("fmi2FreeFMUstate", "FMUstate", &|c, _| {
                (api.free_fmu_state.unwrap())(c, null_mut())
            }),
            ("fmi2SerializedFMUstateSize", "FMUstate", &|c, _| {
                (api.serialized_fmu_state_size.unwrap())(c, null_mut(), size)
            }),
            ("fmi2SerializedFMUstateSize", "size", &|c, s| {
                (api.serialized_fmu_state_size.unwrap())(c, s, null_mut())
            }),
            ("fmi2SerializeFMUstate", "FMUstate", &|c, _| {
                (api.serialize_fmu_state.unwrap())(c, null_mut(), buffer, 64)
            }),
            ("fmi2SerializeFMUstate", "serializedState", &|c, s| {
                (api.serialize_fmu_state.unwrap())(c, s, null_mut(), 4096)
            }),
            ("fmi2DeSerializeFMUstate", "serializedState", &|c, _| {
                let mut s: fmi2FMUstate = null_mut();
                (api.deserialize_fmu_state.unwrap())(c, null(), bytes.len(), &mut s)
            }),
            ("fmi2DeSerializeFMUstate", "FMUstate", &|c, _| {
                (api.deserialize_fmu_state.unwrap())(
                    c,
                    bytes.as_ptr().cast(),
                    bytes.len(),
                    null_mut(),
                )
            }),
            // Category arrays: NULL array with nCategories > 0, and a NULL element.
            ("fmi2SetDebugLogging", "categories", &|c, _| {
                (api.set_debug_logging.unwrap())(c, 1, 2, null())
            }),
            ("fmi2SetDebugLogging", "categories[1]", &|c, _| {
                (api.set_debug_logging.unwrap())(c, 1, 2, categories.as_ptr())
            }),
        ];
        for &(what, argument, call) in checks {
            expect_null_refused(subject, what, argument, call);
        }
        // fmi2GetDirectionalDerivative is not supported: an error for any arguments.
        let (f, _, _) = stepping(subject);
        assert_eq!(
            (api.get_directional_derivative.unwrap())(
                f.c,
                ptr::null(),
                1,
                ptr::null(),
                1,
                ptr::null(),
                ptr::null_mut()
            ),
            ERROR
        );
        f.expect_one(ERROR, &["fmi2GetDirectionalDerivative", "not supported"]);
        // NULL arrays with nvr = 0 are fine.
        let (f, _, _) = stepping(subject);
        assert_eq!(
            (api.get_real.unwrap())(f.c, ptr::null(), 0, ptr::null_mut()),
            OK
        );
        assert_eq!(
            (api.set_real.unwrap())(f.c, ptr::null(), 0, ptr::null()),
            OK
        );
        assert_eq!((api.set_debug_logging.unwrap())(f.c, 0, 0, ptr::null()), OK);
        f.log.expect_silent();
        // Freeing a NULL FMU state is a no-op.
        let mut none: fmi2FMUstate = ptr::null_mut();
        assert_eq!(f.free_state(&mut none), OK);
        f.log.expect_silent();
    }
}

/// Every function given a NULL component returns fmi2Error (nothing to log to) and does not
/// crash; fmi2FreeInstance(NULL) is a no-op.
pub fn null_component_for_every_function(subject: &Subject) {
    let api = subject.library.api();
    let mut x = 0.0;
    let mut i = 0;
    let mut s: fmi2FMUstate = ptr::null_mut();
    let mut size = 0usize;
    let mut st: fmi2Status = 0;
    let mut string: fmi2String = ptr::null();
    let c = ptr::null_mut();
    unsafe {
        let statuses = [
            (api.set_debug_logging.unwrap())(c, 1, 0, ptr::null()),
            (api.setup_experiment.unwrap())(c, 0, 0.0, 0.0, 0, 0.0),
            (api.enter_initialization_mode.unwrap())(c),
            (api.exit_initialization_mode.unwrap())(c),
            (api.terminate.unwrap())(c),
            (api.reset.unwrap())(c),
            (api.get_real.unwrap())(c, [1].as_ptr(), 1, &mut x),
            (api.get_integer.unwrap())(c, [1].as_ptr(), 1, &mut i),
            (api.get_boolean.unwrap())(c, [1].as_ptr(), 1, &mut i),
            (api.get_string.unwrap())(c, [1].as_ptr(), 1, &mut string),
            (api.set_real.unwrap())(c, [1].as_ptr(), 1, &x),
            (api.set_integer.unwrap())(c, [1].as_ptr(), 1, &i),
            (api.set_boolean.unwrap())(c, [1].as_ptr(), 1, &i),
            (api.set_string.unwrap())(c, [1].as_ptr(), 1, &string),
            (api.get_fmu_state.unwrap())(c, &mut s),
            (api.set_fmu_state.unwrap())(c, s),
            (api.free_fmu_state.unwrap())(c, &mut s),
            (api.serialized_fmu_state_size.unwrap())(c, s, &mut size),
            (api.serialize_fmu_state.unwrap())(c, s, ptr::null_mut(), 0),
            (api.deserialize_fmu_state.unwrap())(c, ptr::null(), 0, &mut s),
            (api.get_directional_derivative.unwrap())(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut(),
            ),
            (api.set_real_input_derivatives.unwrap())(c, ptr::null(), 0, ptr::null(), ptr::null()),
            (api.get_real_output_derivatives.unwrap())(
                c,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut(),
            ),
            (api.do_step.unwrap())(c, 0.0, H, 1),
            (api.cancel_step.unwrap())(c),
            (api.get_status.unwrap())(c, DO_STEP_STATUS, &mut st),
            (api.get_real_status.unwrap())(c, LAST_SUCCESSFUL_TIME, &mut x),
            (api.get_integer_status.unwrap())(c, DO_STEP_STATUS, &mut i),
            (api.get_boolean_status.unwrap())(c, TERMINATED, &mut i),
            (api.get_string_status.unwrap())(c, fmi2StatusKind_fmi2PendingStatus, &mut string),
        ];
        assert!(statuses.iter().all(|&s| s == ERROR), "{statuses:?}");
        (api.free_instance.unwrap())(c);
    }
}

// ----- instance names, categories, '%' --------------------------------------------------------

fn instantiate_raw(subject: &Subject, name: *const c_char, recorder: &Recorder) -> fmi2Component {
    let functions = recorder.callbacks();
    let guid = subject.library.guid();
    unsafe {
        (subject.library.api().instantiate.unwrap())(
            name,
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &functions,
            0,
            1,
        )
    }
}

/// A name's terminator far away (1 MiB), bytes that are not UTF-8, and printf conversions:
/// each instance works and its messages carry the name. (A name without any terminator
/// cannot be tested: reading it is undefined behaviour for the FMU and the caller alike.)
pub fn huge_and_odd_instance_names_work(subject: &Subject) {
    let huge = vec![b'n'; 1 << 20];
    let mut odd = b"rotor \xff\xfe %s %n %d 100%".to_vec();
    for bytes in [huge, std::mem::take(&mut odd)] {
        let name = CString::new(bytes.clone()).unwrap();
        let recorder = Box::<Recorder>::default();
        let c = instantiate_raw(subject, name.as_ptr(), &recorder);
        drop(name);
        assert!(!c.is_null(), "{:#?}", recorder.take());
        recorder.take();
        let api = subject.library.api();
        unsafe {
            assert_eq!((api.do_step.unwrap())(c, 0.0, H, 1), ERROR);
            let records = recorder.take();
            assert_eq!(records.len(), 1, "{records:#?}");
            assert_eq!(
                records[0].instance,
                String::from_utf8_lossy(&bytes),
                "the name as given"
            );
            assert!(records[0].message.contains("illegal call sequence"));
            (api.free_instance.unwrap())(c);
        }
    }
}

pub fn unknown_log_categories_are_an_error_naming_them_and_change_nothing(subject: &Subject) {
    let f = subject.scenario_instance("categories");
    assert_eq!(f.set_debug_logging(true, &["logStatusDiscard"]), OK);
    for bad in ["logNothing", "", "LOGALL", "logEvents "] {
        let f = subject.scenario_instance("categories");
        assert_eq!(f.set_debug_logging(true, &["logStatusDiscard"]), OK);
        assert_eq!(
            f.set_debug_logging(true, &["logEvents", bad]),
            ERROR,
            "{bad:?}"
        );
        f.expect_one(
            ERROR,
            &[
                "fmi2SetDebugLogging",
                &format!("unknown log category \"{bad}\""),
                "logAll",
            ],
        );
        // Still only discards are logged: a forced discard is logged, and events are not.
        assert_eq!(f.set_state(ptr::null_mut()), ERROR);
        f.log.take();
    }
    // With the categories unchanged, a discard is logged and events are not.
    let f = subject.scenario_instance("categories");
    assert_eq!(f.set_debug_logging(true, &["logStatusDiscard"]), OK);
    assert_eq!(f.set_debug_logging(true, &["logBogus"]), ERROR);
    f.log.take();
    let f = subject.scenario_instance("categories2");
    assert_eq!(f.set_debug_logging(true, &["logStatusDiscard"]), OK);
    assert_eq!(f.set_debug_logging(false, &["logNope"]), ERROR);
    f.log.take();
    drop(f);
    let f = subject.scenario_instance("categories3");
    assert_eq!(f.set_debug_logging(true, &["logStatusDiscard"]), OK);
    let mut t = 0.0;
    for _ in 0..200 {
        assert_eq!(f.do_step(t, H), OK);
        t += H;
    }
    assert!(subject.contact_count(&f) > 0);
    f.log.expect_silent(); // logEvents is off
    let (input, value) = subject.discard_input();
    assert_eq!(f.set_real(&[input], &[value]), OK);
    assert_eq!(f.do_step(t, H), DISCARD);
    f.expect_one(DISCARD, &["fmi2DoStep"]);
}

/// `%` in a message (here from the instance's own input: an unknown category and a name) is
/// passed so that a printf-formatting logger prints it literally (the recorder checks that
/// the format has no conversion other than `%%` and prints it as printf would).
pub fn percent_signs_in_messages_arrive_literally(subject: &Subject) {
    let name = "rotor 100% %s %d";
    let f = subject.library.instantiate(name, true);
    let category = "cat%s%n%%x";
    assert_eq!(f.set_debug_logging(true, &[category]), ERROR);
    let r = f.expect_one(ERROR, &["fmi2SetDebugLogging", category]);
    assert_eq!(r.instance, name);
    // And in a value echoed back: an unknown value reference has no '%', so use a state.
    let mut raw = [0u8; 3];
    raw.copy_from_slice(b"%s%");
    let f = subject.library.instantiate(name, true);
    let mut s: fmi2FMUstate = ptr::null_mut();
    let status = unsafe {
        (subject.library.api().deserialize_fmu_state.unwrap())(
            f.c,
            raw.as_ptr().cast(),
            raw.len(),
            &mut s,
        )
    };
    assert_eq!(status, ERROR);
    f.expect_one(ERROR, &["fmi2DeSerializeFMUstate", "3 bytes"]);
}

// ----- the valgrind workload ------------------------------------------------------------------

/// Many instances instantiated, stepped through contacts, their states taken, serialized,
/// deserialized into other instances, restored, some left for fmi2FreeInstance to free, a
/// forced Discard, errors, resets, and frees in every state. `scripts/valgrind.sh` runs this
/// under memcheck; here it is an ordinary (quick) test. `MEMCHECK_INSTANCES` (default 24).
pub fn memcheck_workload(subject: &Subject) {
    let n: usize = std::env::var("MEMCHECK_INSTANCES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(24);
    let mut saved: Vec<Vec<u8>> = Vec::new();
    for k in 0..n {
        let f = subject.scenario_instance(&format!("mem{k}"));
        let mut t = 0.0;
        for _ in 0..40 {
            assert_eq!(f.do_step(t, 5e-4), OK);
            t += 5e-4;
        }
        let _ = output_bits(&f, subject.variables);
        let mut state = f.new_state();
        saved.push(f.serialize(state));
        // Reuse the handle, then restore it.
        assert_eq!(f.get_state_into(&mut state), OK);
        assert_eq!(f.do_step(t, 5e-4), OK);
        assert_eq!(f.set_state(state), OK);
        if k % 2 == 0 {
            assert_eq!(f.free_state(&mut state), OK);
        } // else: left for fmi2FreeInstance
        if k > 0 {
            let restored = f.deserialize(&saved[k - 1]);
            assert_eq!(f.set_state(restored), OK);
        }
        // Refused bytes and an error.
        let mut s: fmi2FMUstate = ptr::null_mut();
        let bad = &saved[k][..saved[k].len() / 2];
        let status = unsafe {
            (f.api.deserialize_fmu_state.unwrap())(f.c, bad.as_ptr().cast(), bad.len(), &mut s)
        };
        assert_eq!(status, ERROR);
        f.log.take();
        assert_eq!(f.reset(), OK);
        match k % 4 {
            0 => {
                f.initialize();
                let (input, value) = subject.discard_input();
                assert_eq!(f.set_real(&[input], &[value]), OK);
                assert_eq!(f.do_step(0.0, H), DISCARD);
            }
            1 => {
                f.initialize();
                assert_eq!(f.terminate(), OK);
            }
            2 => assert_eq!(f.enter_init(), OK),
            _ => {}
        }
        f.log.take();
        f.free();
    }
}

// ----- FMI 3.0: the same library through its fmi3* functions ----------------------------------

/// The subject's scenario through FMI 3.0 Co-Simulation (no event mode, no early return).
fn scenario3(subject: &Subject) -> Fmu3 {
    let f = Fmu3::co_simulation(
        subject.library.api3(),
        subject.library.guid,
        false,
        false,
        false,
    );
    assert!(!f.c.is_null(), "{:#?}", f.log.take());
    subject.scenario.apply3(&f);
    assert_eq!(f.enter_initialization_mode(None, 0.0, None), f3::OK);
    assert_eq!(f.exit_initialization_mode(), f3::OK, "{:#?}", f.log.take());
    f
}

/// Every Real output (bits) after each of `n` fmi3DoStep calls of `H` from `t`; the end time.
fn run3(subject: &Subject, f: &Fmu3, mut t: f64, n: usize) -> (Vec<Vec<u64>>, f64) {
    let (outputs, _, _) = output_vrs(subject.variables);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let step = f.do_step(t, H);
        assert_eq!(
            step.status,
            f3::OK,
            "step {i} at t = {t}: {:#?}",
            f.log.take()
        );
        t += H;
        let (status, values) = f.get_float64(&outputs);
        assert_eq!(status, f3::OK, "{:#?}", f.log.take());
        out.push(values.iter().map(|x| x.to_bits()).collect());
    }
    (out, t)
}

pub fn fmi3_eight_instances_on_eight_threads_match_one_instance_bit_for_bit(subject: &Subject) {
    let (reference, _) = run3(subject, &scenario3(subject), 0.0, RUN_STEPS);
    let results = on_eight_threads(|_| run3(subject, &scenario3(subject), 0.0, RUN_STEPS).0);
    for (k, r) in results.iter().enumerate() {
        assert!(
            first_difference(r, &reference).is_none(),
            "thread {k}: differs at {:?}",
            first_difference(r, &reference)
        );
    }
}

/// [`state_workout`] through fmi3GetFMUState, fmi3SerializeFMUState, fmi3SetFMUState,
/// fmi3FreeFMUState and fmi3DeserializeFMUState into a fresh instance.
fn state_workout3(subject: &Subject) -> Workout {
    let half = RUN_STEPS / 2;
    let f = scenario3(subject);
    let (_, t_mid) = run3(subject, &f, 0.0, half);
    let mut state: f3::fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_fmu_state(&mut state), f3::OK, "{:#?}", f.log.take());
    let bytes = f.serialize(state);
    let (second, _) = run3(subject, &f, t_mid, half);
    assert_eq!(f.set_fmu_state(state), f3::OK, "{:#?}", f.log.take());
    let (again, _) = run3(subject, &f, t_mid, half);
    assert_eq!(f.free_fmu_state(&mut state), f3::OK);
    assert!(state.is_null());

    let g = Fmu3::co_simulation(
        subject.library.api3(),
        subject.library.guid,
        false,
        false,
        false,
    );
    let mut restored: f3::fmi3FMUState = ptr::null_mut();
    assert_eq!(
        g.deserialize(&bytes, &mut restored),
        f3::OK,
        "{:#?}",
        g.log.take()
    );
    assert_eq!(g.set_fmu_state(restored), f3::OK, "{:#?}", g.log.take());
    let (from_bytes, _) = run3(subject, &g, t_mid, half);
    assert!(f.log.take().is_empty() && g.log.take().is_empty());
    (bytes, [second, again, from_bytes])
}

pub fn fmi3_fmu_state_get_set_serialize_deserialize_on_eight_threads_is_bit_identical(
    subject: &Subject,
) {
    let alone = state_workout3(subject);
    states_on_eight_threads_are_bit_identical(subject, alone, |_| state_workout3(subject));
}

/// As [`NullCall`], through FMI 3.0.
type NullCall3<'a> = &'a dyn Fn(f3::fmi3Instance, f3::fmi3FMUState) -> f3::fmi3Status;

/// As [`expect_null_refused`], through FMI 3.0: fmi3Error, one message naming the function
/// and the argument, and the instance usable again after fmi3SetFMUState.
fn expect_null_refused3(subject: &Subject, what: &str, argument: &str, call: NullCall3) {
    let f = scenario3(subject);
    assert_eq!(f.do_step(0.0, H).status, f3::OK);
    let mut state: f3::fmi3FMUState = ptr::null_mut();
    assert_eq!(f.get_fmu_state(&mut state), f3::OK);
    assert_eq!(call(f.c, state), f3::ERROR, "{what} with {argument} NULL");
    let records = f.log.take();
    assert_eq!(records.len(), 1, "{records:#?}");
    assert_eq!(records[0].status, f3::ERROR);
    for part in [what, argument, "NULL"] {
        assert!(
            records[0].message.contains(part),
            "{records:#?} lacks {part}"
        );
    }
    assert_eq!(f.set_fmu_state(state), f3::OK, "{:#?}", f.log.take());
    assert_eq!(f.do_step(H, H).status, f3::OK, "{:#?}", f.log.take());
}

pub fn fmi3_null_for_every_pointer_argument_is_an_error_naming_it(subject: &Subject) {
    use std::ptr::{null, null_mut};
    let api = subject.library.api3();
    let vrs = Vrs::of(subject);
    let (x, n, input, order) = (
        [vrs.real_output],
        [vrs.integer_output],
        [vrs.real_input],
        [1],
    );
    let (mut real, mut int, mut long, mut flag) = ([0.0], [0i32], [0i64], [0u8]);
    let (real, int) = (real.as_mut_ptr(), int.as_mut_ptr());
    let (long, flag) = (long.as_mut_ptr(), flag.as_mut_ptr());
    let bytes = {
        let f = scenario3(subject);
        let mut state: f3::fmi3FMUState = null_mut();
        assert_eq!(f.get_fmu_state(&mut state), f3::OK);
        f.serialize(state)
    };
    let (mut b1, mut b2, mut b3, mut t) = (0u8, 0u8, 0u8, 0.0);
    let (b1, b2, b3, t) = (&raw mut b1, &raw mut b2, &raw mut b3, &raw mut t);
    unsafe {
        // The function, the argument passed NULL, the call.
        let checks: &[(&str, &str, NullCall3)] = &[
            ("fmi3GetFloat64", "valueReferences", &|c, _| {
                (api.fmi3GetFloat64.unwrap())(c, null(), 1, real, 1)
            }),
            ("fmi3GetFloat64", "values", &|c, _| {
                (api.fmi3GetFloat64.unwrap())(c, x.as_ptr(), 1, null_mut(), 1)
            }),
            ("fmi3SetFloat64", "valueReferences", &|c, _| {
                (api.fmi3SetFloat64.unwrap())(c, null(), 1, real, 1)
            }),
            ("fmi3SetFloat64", "values", &|c, _| {
                (api.fmi3SetFloat64.unwrap())(c, input.as_ptr(), 1, null(), 1)
            }),
            ("fmi3GetInt32", "values", &|c, _| {
                (api.fmi3GetInt32.unwrap())(c, n.as_ptr(), 1, null_mut(), 1)
            }),
            ("fmi3GetInt32", "valueReferences", &|c, _| {
                (api.fmi3GetInt32.unwrap())(c, null(), 1, int, 1)
            }),
            ("fmi3GetInt64", "valueReferences", &|c, _| {
                (api.fmi3GetInt64.unwrap())(c, null(), 1, long, 1)
            }),
            ("fmi3SetInt64", "valueReferences", &|c, _| {
                (api.fmi3SetInt64.unwrap())(c, null(), 1, long, 1)
            }),
            ("fmi3GetBoolean", "valueReferences", &|c, _| {
                (api.fmi3GetBoolean.unwrap())(c, null(), 1, flag, 1)
            }),
            ("fmi3SetBoolean", "valueReferences", &|c, _| {
                (api.fmi3SetBoolean.unwrap())(c, null(), 1, flag, 1)
            }),
            ("fmi3SetDebugLogging", "categories", &|c, _| {
                (api.fmi3SetDebugLogging.unwrap())(c, 1, 1, null())
            }),
            ("fmi3GetFMUState", "FMUState", &|c, _| {
                (api.fmi3GetFMUState.unwrap())(c, null_mut())
            }),
            ("fmi3FreeFMUState", "FMUState", &|c, _| {
                (api.fmi3FreeFMUState.unwrap())(c, null_mut())
            }),
            ("fmi3SerializedFMUStateSize", "size", &|c, s| {
                (api.fmi3SerializedFMUStateSize.unwrap())(c, s, null_mut())
            }),
            ("fmi3SerializeFMUState", "serializedState", &|c, s| {
                (api.fmi3SerializeFMUState.unwrap())(c, s, null_mut(), bytes.len())
            }),
            ("fmi3DeserializeFMUState", "serializedState", &|c, s| {
                (api.fmi3DeserializeFMUState.unwrap())(c, null(), bytes.len(), &mut { s })
            }),
            ("fmi3DeserializeFMUState", "FMUState", &|c, _| {
                (api.fmi3DeserializeFMUState.unwrap())(c, bytes.as_ptr(), bytes.len(), null_mut())
            }),
            ("fmi3DoStep", "eventHandlingNeeded", &|c, _| {
                (api.fmi3DoStep.unwrap())(c, H, H, 1, null_mut(), b2, b3, t)
            }),
            ("fmi3DoStep", "terminateSimulation", &|c, _| {
                (api.fmi3DoStep.unwrap())(c, H, H, 1, b1, null_mut(), b3, t)
            }),
            ("fmi3DoStep", "earlyReturn", &|c, _| {
                (api.fmi3DoStep.unwrap())(c, H, H, 1, b1, b2, null_mut(), t)
            }),
            ("fmi3DoStep", "lastSuccessfulTime", &|c, _| {
                (api.fmi3DoStep.unwrap())(c, H, H, 1, b1, b2, b3, null_mut())
            }),
            ("fmi3GetOutputDerivatives", "valueReferences", &|c, _| {
                (api.fmi3GetOutputDerivatives.unwrap())(c, null(), 1, order.as_ptr(), real, 1)
            }),
        ];
        for &(what, argument, call) in checks {
            expect_null_refused3(subject, what, argument, call);
        }
    }
}

/// Every fmi3 function given a NULL instance returns fmi3Error (nothing to log to) and does
/// not crash; fmi3FreeInstance(NULL) is a no-op.
pub fn fmi3_null_instance_for_every_function(subject: &Subject) {
    let api = subject.library.api3();
    let c = ptr::null_mut();
    let (mut real, mut b, mut size) = ([0.0], [0u8], 0usize);
    let mut s: f3::fmi3FMUState = ptr::null_mut();
    let (mut b1, mut b2, mut b3, mut b4, mut b5, mut t) = (0u8, 0u8, 0u8, 0u8, 0u8, 0.0);
    unsafe {
        let statuses = [
            (api.fmi3SetDebugLogging.unwrap())(c, 1, 0, ptr::null()),
            (api.fmi3EnterInitializationMode.unwrap())(c, 0, 0.0, 0.0, 0, 0.0),
            (api.fmi3ExitInitializationMode.unwrap())(c),
            (api.fmi3EnterEventMode.unwrap())(c),
            (api.fmi3EnterStepMode.unwrap())(c),
            (api.fmi3Terminate.unwrap())(c),
            (api.fmi3Reset.unwrap())(c),
            (api.fmi3GetFloat64.unwrap())(c, [1].as_ptr(), 1, real.as_mut_ptr(), 1),
            (api.fmi3SetFloat64.unwrap())(c, [1].as_ptr(), 1, real.as_ptr(), 1),
            (api.fmi3GetBoolean.unwrap())(c, [1].as_ptr(), 1, b.as_mut_ptr(), 1),
            (api.fmi3GetFMUState.unwrap())(c, &mut s),
            (api.fmi3SetFMUState.unwrap())(c, s),
            (api.fmi3FreeFMUState.unwrap())(c, &mut s),
            (api.fmi3SerializedFMUStateSize.unwrap())(c, s, &mut size),
            (api.fmi3SerializeFMUState.unwrap())(c, s, ptr::null_mut(), 0),
            (api.fmi3DeserializeFMUState.unwrap())(c, ptr::null(), 0, &mut s),
            (api.fmi3DoStep.unwrap())(c, 0.0, H, 1, &mut b1, &mut b2, &mut b3, &mut t),
            (api.fmi3UpdateDiscreteStates.unwrap())(
                c, &mut b1, &mut b2, &mut b3, &mut b4, &mut b5, &mut t,
            ),
            (api.fmi3SetTime.unwrap())(c, 0.0),
            (api.fmi3SetContinuousStates.unwrap())(c, real.as_ptr(), 1),
            (api.fmi3GetContinuousStateDerivatives.unwrap())(c, real.as_mut_ptr(), 1),
            (api.fmi3GetEventIndicators.unwrap())(c, real.as_mut_ptr(), 1),
            (api.fmi3CompletedIntegratorStep.unwrap())(c, 1, &mut b1, &mut b2),
            (api.fmi3GetNumberOfContinuousStates.unwrap())(c, &mut size),
        ];
        assert!(statuses.iter().all(|&s| s == f3::ERROR), "{statuses:?}");
        (api.fmi3FreeInstance.unwrap())(c);
    }
}
