//! Real-time safety of the calls a controller-in-the-loop makes every frame: `fmi2SetReal` of
//! every Real input, `fmi2DoStep`, and `fmi2GetReal`/`fmi2GetInteger`/`fmi2GetBoolean` of
//! every output must not allocate, over a drop with contacts, with logging off and with
//! logging on but the category logEvents disabled.
//!
//! A `dlopen`ed shared library would allocate through its own copy of the Rust allocator, out
//! of reach of the test's `#[global_allocator]`; so an FMU's no-allocation test links the
//! FMU's crate as an rlib, installs [`Counting`] as its global allocator and hands this suite
//! the crate's exported `fmi2*` functions ([`linked_exports!`]: the same code as in the
//! cdylib). The counter is per thread, and is armed only around the frames, so the test
//! harness's own threads do not disturb it.
//!
//! [`linked_exports!`]: crate::linked_exports

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};

use ::fmi2::sys::*;
use model_description::Causality;

use super::{Kind, Scenario, Subject};

// ----- the counting allocator ----------------------------------------------------------------

/// The system allocator, counting this thread's allocations while armed
/// ([`allocations_in`]). Install it in the test: `#[global_allocator] static A: Counting =
/// Counting;`.
pub struct Counting;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: the allocator also runs while thread-locals are being destroyed.
    let _ = ARMED.try_with(|armed| {
        if armed.get() {
            let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        }
    });
}

// SAFETY: every call is forwarded to `System`; the counter only reads and writes `Cell`s of
// this thread and never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(p, layout, new_size) }
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) }
    }
}

/// The number of allocations (alloc, alloc_zeroed, realloc) of this thread inside `f`, as
/// [`Counting`] counts them (0 if it is not the global allocator).
pub fn allocations_in<R>(f: impl FnOnce() -> R) -> (u64, R) {
    ALLOCATIONS.with(|n| n.set(0));
    ARMED.with(|a| a.set(true));
    let result = f();
    ARMED.with(|a| a.set(false));
    (ALLOCATIONS.with(Cell::get), result)
}

// ----- the functions of a linked FMU crate ---------------------------------------------------

/// The `fmi2*` functions a frame calls, as exported by an FMU crate linked into the test.
pub struct Exports {
    pub instantiate: fmi2InstantiateTYPE,
    pub free_instance: fmi2FreeInstanceTYPE,
    pub set_debug_logging: fmi2SetDebugLoggingTYPE,
    pub setup_experiment: fmi2SetupExperimentTYPE,
    pub enter_initialization_mode: fmi2EnterInitializationModeTYPE,
    pub exit_initialization_mode: fmi2ExitInitializationModeTYPE,
    pub set_real: fmi2SetRealTYPE,
    pub set_integer: fmi2SetIntegerTYPE,
    pub set_boolean: fmi2SetBooleanTYPE,
    pub get_real: fmi2GetRealTYPE,
    pub get_integer: fmi2GetIntegerTYPE,
    pub get_boolean: fmi2GetBooleanTYPE,
    pub do_step: fmi2DoStepTYPE,
}

/// The [`Exports`] of the FMU crate `$krate` (a dependency of the test):
/// `linked_exports!(rotor_aux_bearing_fmu)`.
#[macro_export]
macro_rules! linked_exports {
    ($krate:ident) => {
        $crate::suite::no_alloc::Exports {
            instantiate: Some($krate::fmi2Instantiate),
            free_instance: Some($krate::fmi2FreeInstance),
            set_debug_logging: Some($krate::fmi2SetDebugLogging),
            setup_experiment: Some($krate::fmi2SetupExperiment),
            enter_initialization_mode: Some($krate::fmi2EnterInitializationMode),
            exit_initialization_mode: Some($krate::fmi2ExitInitializationMode),
            set_real: Some($krate::fmi2SetReal),
            set_integer: Some($krate::fmi2SetInteger),
            set_boolean: Some($krate::fmi2SetBoolean),
            get_real: Some($krate::fmi2GetReal),
            get_integer: Some($krate::fmi2GetInteger),
            get_boolean: Some($krate::fmi2GetBoolean),
            do_step: Some($krate::fmi2DoStep),
        }
    };
}

// ----- an importer that does not allocate -------------------------------------------------------

/// The logger's environment: how many messages arrived, and how many of them were logEvents.
#[derive(Default)]
pub struct Counter {
    pub messages: AtomicUsize,
    pub events: AtomicUsize,
}

/// A logger that only counts (a recording one would allocate itself).
extern "C" fn counting_logger(
    env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    _status: fmi2Status,
    category: fmi2String,
    _message: fmi2String,
) {
    // SAFETY: `env` is the boxed `Counter` of `Frame::new`, alive as long as the instance.
    let counter = unsafe { &*(env as *const Counter) };
    counter.messages.fetch_add(1, Ordering::Relaxed);
    // SAFETY: the FMU passes a NUL-terminated category.
    if !category.is_null() && unsafe { std::ffi::CStr::from_ptr(category) } == c"logEvents" {
        counter.events.fetch_add(1, Ordering::Relaxed);
    }
}

/// The communication step of the frames (s): a 10 kHz controller.
pub const H: f64 = 1e-4;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Logging {
    /// `loggingOn = fmi2False` at fmi2Instantiate.
    Off,
    /// `loggingOn = fmi2True`, then `fmi2SetDebugLogging(fmi2False, ["logEvents"])`: every
    /// category but logEvents.
    OnWithoutEvents,
    /// `loggingOn = fmi2True`: every category (messages may allocate).
    All,
}

fn ok(status: fmi2Status, what: &str) {
    assert_eq!(status, fmi2Status_fmi2OK, "{what}");
}

/// One instance at a scenario and the buffers of one frame, all allocated before the counting
/// starts.
pub struct Frame<'a> {
    api: &'a Exports,
    c: fmi2Component,
    pub log: Box<Counter>,
    inputs: Vec<u32>,
    input_values: Vec<f64>,
    reals: Vec<u32>,
    integers: Vec<u32>,
    pub booleans: Vec<u32>,
    real_out: Vec<f64>,
    int_out: Vec<i32>,
    pub bool_out: Vec<fmi2Boolean>,
    contacts: &'static [u32],
    t: f64,
}

/// What the frames of one run did.
#[derive(Clone, Copy, Debug)]
pub struct Window {
    pub allocations: u64,
    /// Contact onsets during the frames (the subject's contact counters).
    pub contacts: i32,
    /// How often the watched Boolean output changed.
    pub changes: usize,
    /// Messages delivered to the logger during the frames, and how many were logEvents.
    pub messages: usize,
    pub events: usize,
    pub all_ok: bool,
}

impl<'a> Frame<'a> {
    /// An instance of `subject`'s library (through `api`) at `scenario`, initialized.
    pub fn new(api: &'a Exports, subject: &Subject, scenario: &Scenario, logging: Logging) -> Self {
        let log = Box::<Counter>::default();
        let callbacks = ::fmi2::test_support::callbacks(counting_logger, &*log);
        let name = CString::new("no_alloc").unwrap();
        let guid = subject.library.guid();
        let logging_on = logging != Logging::Off;
        // SAFETY: valid strings and callbacks (copied by the FMU), alive during the call.
        let c = unsafe {
            (api.instantiate.unwrap())(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &callbacks,
                0,
                logging_on as fmi2Boolean,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate returned NULL");
        let of = |causality: Causality, kind: Kind| -> Vec<u32> {
            subject
                .variables
                .iter()
                .filter(|v| v.causality == causality && kind.holds(&v.base_type))
                .map(|v| v.value_reference)
                .collect()
        };
        let inputs = of(Causality::Input, Kind::Real);
        assert!(!inputs.is_empty(), "a Real input to set every frame");
        let (reals, integers, booleans) = (
            of(Causality::Output, Kind::Real),
            of(Causality::Output, Kind::Integer),
            of(Causality::Output, Kind::Boolean),
        );
        let mut frame = Frame {
            api,
            c,
            log,
            input_values: vec![0.0; inputs.len()],
            inputs,
            real_out: vec![0.0; reals.len()],
            int_out: vec![0; integers.len()],
            bool_out: vec![0; booleans.len()],
            reals,
            integers,
            booleans,
            contacts: subject.contacts,
            t: 0.0,
        };
        unsafe {
            if logging == Logging::OnWithoutEvents {
                let category = c"logEvents".as_ptr();
                ok(
                    (api.set_debug_logging.unwrap())(c, 0, 1, &category),
                    "fmi2SetDebugLogging",
                );
            }
            for &(r, value) in scenario.reals {
                ok((api.set_real.unwrap())(c, &r, 1, &value), "fmi2SetReal");
            }
            for &(r, value) in scenario.integers {
                ok(
                    (api.set_integer.unwrap())(c, &r, 1, &value),
                    "fmi2SetInteger",
                );
            }
            for &(r, value) in scenario.booleans {
                let value = value as fmi2Boolean;
                ok(
                    (api.set_boolean.unwrap())(c, &r, 1, &value),
                    "fmi2SetBoolean",
                );
            }
            ok(
                (api.setup_experiment.unwrap())(c, 0, 0.0, 0.0, 0, 0.0),
                "fmi2SetupExperiment",
            );
            ok(
                (api.enter_initialization_mode.unwrap())(c),
                "fmi2EnterInitializationMode",
            );
            ok(
                (api.exit_initialization_mode.unwrap())(c),
                "fmi2ExitInitializationMode",
            );
            // The inputs as they are now, so that setting them every frame changes nothing.
            ok(
                (api.get_real.unwrap())(
                    c,
                    frame.inputs.as_ptr(),
                    frame.inputs.len(),
                    frame.input_values.as_mut_ptr(),
                ),
                "fmi2GetReal of the inputs",
            );
        }
        frame
    }

    /// One frame of a controller loop: set every Real input, one doStep, read every output.
    pub fn step(&mut self) -> [fmi2Status; 5] {
        let api = self.api;
        // SAFETY: a live instance; every array has the length passed.
        unsafe {
            let set = (api.set_real.unwrap())(
                self.c,
                self.inputs.as_ptr(),
                self.inputs.len(),
                self.input_values.as_ptr(),
            );
            let step = (api.do_step.unwrap())(self.c, self.t, H, fmi2True as fmi2Boolean);
            self.t += H;
            let reals = (api.get_real.unwrap())(
                self.c,
                self.reals.as_ptr(),
                self.reals.len(),
                self.real_out.as_mut_ptr(),
            );
            let integers = (api.get_integer.unwrap())(
                self.c,
                self.integers.as_ptr(),
                self.integers.len(),
                self.int_out.as_mut_ptr(),
            );
            let booleans = (api.get_boolean.unwrap())(
                self.c,
                self.booleans.as_ptr(),
                self.booleans.len(),
                self.bool_out.as_mut_ptr(),
            );
            [set, step, reals, integers, booleans]
        }
    }

    /// The contact onsets so far (the sum of the subject's contact counters).
    pub fn contact_count(&self) -> i32 {
        let mut total = 0;
        for r in self.contacts {
            let mut n = 0;
            // SAFETY: a live instance.
            ok(
                unsafe { (self.api.get_integer.unwrap())(self.c, r, 1, &mut n) },
                "fmi2GetInteger of a contact counter",
            );
            total += n;
        }
        total
    }

    /// `frames` frames: the allocations inside them, the contacts they saw, how often the
    /// Boolean output `watch` changed (0 without one), the messages, and whether every call
    /// returned fmi2OK.
    pub fn run(&mut self, frames: usize, watch: Option<u32>) -> Window {
        let before = self.contact_count();
        let watched = watch.map(|r| {
            self.booleans
                .iter()
                .position(|&b| b == r)
                .expect("the watched variable is a Boolean output")
        });
        let (messages, events) = (
            self.log.messages.load(Ordering::Relaxed),
            self.log.events.load(Ordering::Relaxed),
        );
        let (allocations, (all_ok, changes)) = allocations_in(|| {
            let (mut all_ok, mut changes, mut was) = (true, 0, 0);
            for _ in 0..frames {
                all_ok &= self.step() == [fmi2Status_fmi2OK; 5];
                if let Some(k) = watched {
                    changes += usize::from(self.bool_out[k] != was);
                    was = self.bool_out[k];
                }
            }
            (all_ok, changes)
        });
        Window {
            allocations,
            contacts: self.contact_count() - before,
            changes,
            messages: self.log.messages.load(Ordering::Relaxed) - messages,
            events: self.log.events.load(Ordering::Relaxed) - events,
            all_ok,
        }
    }
}

impl Drop for Frame<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { (self.api.free_instance.unwrap())(self.c) };
    }
}

/// Zero allocations over `frames` frames of `scenario` with at least 5 contacts, every call
/// OK, and nothing delivered to the logger; the window, for the model's own checks.
pub fn assert_no_allocation(
    api: &Exports,
    subject: &Subject,
    scenario: &Scenario,
    logging: Logging,
    frames: usize,
    watch: Option<u32>,
) -> Window {
    let w = Frame::new(api, subject, scenario, logging).run(frames, watch);
    let case = format!(
        "{}, logging {logging:?}: {frames} frames of {H} s: {} allocations, {} contacts, {} \
         changes of the watched output, {} messages",
        subject.library.crate_name, w.allocations, w.contacts, w.changes, w.messages
    );
    println!("{case}");
    assert!(w.all_ok, "a call did not return fmi2OK ({case})");
    assert!(
        w.contacts >= 5,
        "too few contacts to test anything ({case})"
    );
    assert_eq!(w.messages, 0, "the logger was called ({case})");
    assert_eq!(w.allocations, 0, "{case}");
    w
}

/// With logEvents on the same frames deliver messages of their events, which may allocate
/// (formatting, the C strings): documented, not a real-time mode. Asserts that messages
/// arrive and that the counter sees allocations at all, so that the zeros of
/// [`assert_no_allocation`] are not vacuous; the window, for the model's own checks.
pub fn assert_log_events_are_delivered_and_counted(
    api: &Exports,
    subject: &Subject,
    scenario: &Scenario,
    frames: usize,
) -> Window {
    let w = Frame::new(api, subject, scenario, Logging::All).run(frames, None);
    println!(
        "{}, logging All: {frames} frames: {} allocations, {} contacts, {} logEvents messages",
        subject.library.crate_name, w.allocations, w.contacts, w.events
    );
    assert!(w.all_ok);
    assert!(
        w.contacts > 0 && w.events > 0,
        "{} logEvents messages for {} contacts",
        w.events,
        w.contacts
    );
    assert!(
        w.allocations > 0,
        "{} messages delivered without an allocation: is the counter armed?",
        w.events
    );
    w
}
