//! Real-time safety of the calls a controller-in-the-loop makes every frame: `fmi2SetReal` of
//! the inputs, `fmi2DoStep`, and `fmi2GetReal`/`fmi2GetInteger`/`fmi2GetBoolean` of the
//! outputs must not allocate, over a drop with contacts, with logging off and with logging on
//! but the category logEvents disabled.
//!
//! A `dlopen`ed shared library would allocate through its own copy of the Rust allocator, out
//! of reach of this binary's `#[global_allocator]`; so this test links the FMU's crate as an
//! rlib and calls its exported `fmi2*` functions directly (the same code as in the cdylib).
//! The counter is per thread, and is armed only around the frames, so the test harness's own
//! threads do not disturb it.
//!
//! Run: `cargo test --release -p rotor_aux_bearing_fmu --test no_alloc -- --nocapture`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi2::sys::*;
use model_description::{BaseType, Causality};
use rotor_aux_bearing::interface::{self, friction_model, race_model, vr};
use rotor_aux_bearing_fmu as fmu;

// ----- the counting allocator ----------------------------------------------------------------

struct Counting;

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

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The number of allocations (alloc, alloc_zeroed, realloc) of this thread inside `f`.
fn allocations_in<R>(f: impl FnOnce() -> R) -> (u64, R) {
    ALLOCATIONS.with(|n| n.set(0));
    ARMED.with(|a| a.set(true));
    let result = f();
    ARMED.with(|a| a.set(false));
    (ALLOCATIONS.with(Cell::get), result)
}

// ----- an importer that does not allocate -------------------------------------------------------

/// The logger's environment: how many messages arrived, and how many of them were logEvents.
#[derive(Default)]
struct Counter {
    messages: AtomicUsize,
    events: AtomicUsize,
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

const CLEARANCE: f64 = 3e-4;
const H: f64 = 1e-4;

#[derive(Clone, Copy, Debug)]
enum Logging {
    /// `loggingOn = fmi2False` at fmi2Instantiate.
    Off,
    /// `loggingOn = fmi2True`, then `fmi2SetDebugLogging(fmi2False, ["logEvents"])`: every
    /// category but logEvents.
    OnWithoutEvents,
    /// `loggingOn = fmi2True`: every category (messages may allocate).
    All,
}

/// The two drops: default parameters, drive.Omega = 857 rad/s, rotor released at
/// rotor.x(0) = 0.9 c.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Drop {
    /// The AMB on (the test suites' touchdown): 13 contacts in the first 0.05 s.
    Levitated,
    /// The AMB off, the rotating race and stick–slip friction: bouncing contacts throughout,
    /// and stick and slip events once the race has spun up.
    StickSlip,
}

impl Drop {
    /// The frames counted: 0.2 s, and 1 s for stick–slip to set in.
    fn frames(self) -> usize {
        match self {
            Drop::Levitated => 2000,
            Drop::StickSlip => 10_000,
        }
    }
}

/// One instance at a drop and the buffers of one frame, all allocated before the counting
/// starts.
struct Frame {
    c: fmi2Component,
    log: Box<Counter>,
    inputs: Vec<u32>,
    input_values: Vec<f64>,
    reals: Vec<u32>,
    integers: Vec<u32>,
    booleans: Vec<u32>,
    real_out: Vec<f64>,
    int_out: Vec<i32>,
    bool_out: Vec<fmi2Boolean>,
    t: f64,
}

fn outputs_of(keep: fn(&BaseType) -> bool) -> Vec<u32> {
    interface::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && keep(&v.base_type))
        .map(|v| v.value_reference)
        .collect()
}

fn ok(status: fmi2Status, what: &str) {
    assert_eq!(status, fmi2Status_fmi2OK, "{what}");
}

impl Frame {
    fn new(logging: Logging, drop: Drop) -> Frame {
        let log = Box::<Counter>::default();
        let callbacks = fmi2::test_support::callbacks(counting_logger, &*log);
        let name = CString::new("no_alloc").unwrap();
        let guid = CString::new(rotor_aux_bearing::GUID).unwrap();
        let logging_on = !matches!(logging, Logging::Off);
        // SAFETY: valid strings and callbacks (copied by the FMU), alive during the call.
        let c = unsafe {
            fmu::fmi2Instantiate(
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
        let inputs: Vec<u32> = interface::VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Input && v.base_type == BaseType::Real)
            .map(|v| v.value_reference)
            .collect();
        assert!(inputs.contains(&vr::DRIVE_OMEGA), "inputs {inputs:?}");
        let mut frame = Frame {
            c,
            log,
            input_values: vec![0.0; inputs.len()],
            inputs,
            reals: outputs_of(|t| matches!(t, BaseType::Real)),
            integers: outputs_of(|t| matches!(t, BaseType::Integer | BaseType::Enumeration(_))),
            booleans: outputs_of(|t| matches!(t, BaseType::Boolean)),
            real_out: Vec::new(),
            int_out: Vec::new(),
            bool_out: Vec::new(),
            t: 0.0,
        };
        frame.real_out = vec![0.0; frame.reals.len()];
        frame.int_out = vec![0; frame.integers.len()];
        frame.bool_out = vec![0; frame.booleans.len()];
        unsafe {
            if let Logging::OnWithoutEvents = logging {
                let category = c"logEvents".as_ptr();
                ok(
                    fmu::fmi2SetDebugLogging(c, 0, 1, &category),
                    "fmi2SetDebugLogging",
                );
            }
            for (r, value) in [(vr::DRIVE_OMEGA, 857.0), (vr::ROTOR_X, 0.9 * CLEARANCE)] {
                ok(fmu::fmi2SetReal(c, &r, 1, &value), "fmi2SetReal");
            }
            if drop == Drop::StickSlip {
                let off = fmi2False as fmi2Boolean;
                ok(
                    fmu::fmi2SetBoolean(c, &vr::AMB_ACTIVE, 1, &off),
                    "fmi2SetBoolean",
                );
                for (r, value) in [
                    (vr::RACE_MODEL, race_model::ROTATING),
                    (vr::CONTACT_FRICTION_MODEL, friction_model::STICK_SLIP),
                ] {
                    ok(fmu::fmi2SetInteger(c, &r, 1, &value), "fmi2SetInteger");
                }
            }
            ok(
                fmu::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                "fmi2SetupExperiment",
            );
            ok(
                fmu::fmi2EnterInitializationMode(c),
                "fmi2EnterInitializationMode",
            );
            ok(
                fmu::fmi2ExitInitializationMode(c),
                "fmi2ExitInitializationMode",
            );
            // The inputs as they are now, so that setting them every frame changes nothing.
            ok(
                fmu::fmi2GetReal(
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
    fn step(&mut self) -> [fmi2Status; 5] {
        // SAFETY: a live instance; every array has the length passed.
        unsafe {
            let set = fmu::fmi2SetReal(
                self.c,
                self.inputs.as_ptr(),
                self.inputs.len(),
                self.input_values.as_ptr(),
            );
            let step = fmu::fmi2DoStep(self.c, self.t, H, fmi2True as fmi2Boolean);
            self.t += H;
            let reals = fmu::fmi2GetReal(
                self.c,
                self.reals.as_ptr(),
                self.reals.len(),
                self.real_out.as_mut_ptr(),
            );
            let integers = fmu::fmi2GetInteger(
                self.c,
                self.integers.as_ptr(),
                self.integers.len(),
                self.int_out.as_mut_ptr(),
            );
            let booleans = fmu::fmi2GetBoolean(
                self.c,
                self.booleans.as_ptr(),
                self.booleans.len(),
                self.bool_out.as_mut_ptr(),
            );
            [set, step, reals, integers, booleans]
        }
    }

    fn contact_count(&self) -> i32 {
        let mut n = 0;
        // SAFETY: a live instance.
        ok(
            unsafe { fmu::fmi2GetInteger(self.c, &vr::CONTACT_COUNT, 1, &mut n) },
            "fmi2GetInteger(contact.count)",
        );
        n
    }

    /// The drop's frames: the allocations inside them, the contacts they saw, how often
    /// contact.sticking changed, and whether every call returned fmi2OK.
    fn run(&mut self, frames: usize) -> Window {
        let before = self.contact_count();
        let sticking = self
            .booleans
            .iter()
            .position(|&r| r == vr::CONTACT_STICKING)
            .expect("contact.sticking is a Boolean output");
        let (allocations, (all_ok, stick_changes)) = allocations_in(|| {
            let (mut all_ok, mut changes, mut was) = (true, 0, 0);
            for _ in 0..frames {
                all_ok &= self.step() == [fmi2Status_fmi2OK; 5];
                changes += usize::from(self.bool_out[sticking] != was);
                was = self.bool_out[sticking];
            }
            (all_ok, changes)
        });
        Window {
            allocations,
            contacts: self.contact_count() - before,
            stick_changes,
            all_ok,
        }
    }
}

struct Window {
    allocations: u64,
    contacts: i32,
    stick_changes: usize,
    all_ok: bool,
}

impl std::ops::Drop for Frame {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { fmu::fmi2FreeInstance(self.c) };
    }
}

/// Zero allocations over the drop's frames with contacts, and nothing delivered to the logger.
/// Over the stick–slip drop, also stick and slip events.
fn assert_no_allocation(logging: Logging, drop: Drop) {
    let mut frame = Frame::new(logging, drop);
    let messages_before = frame.log.messages.load(Ordering::Relaxed);
    let w = frame.run(drop.frames());
    let messages = frame.log.messages.load(Ordering::Relaxed) - messages_before;
    let case = format!(
        "logging {logging:?}, drop {drop:?}: {} frames of {H} s: {} allocations, {} \
         contacts, {} changes of contact.sticking, {messages} messages",
        drop.frames(),
        w.allocations,
        w.contacts,
        w.stick_changes
    );
    println!("{case}");
    assert!(w.all_ok, "a call did not return fmi2OK ({case})");
    assert!(
        w.contacts >= 5,
        "too few contacts to test anything ({case})"
    );
    if drop == Drop::StickSlip {
        assert!(w.stick_changes >= 2, "no stick-slip events ({case})");
    }
    assert_eq!(messages, 0, "the logger was called ({case})");
    assert_eq!(w.allocations, 0, "{case}");
}

/// One test per logging mode and drop: `name: logging, drop;`.
macro_rules! no_allocation_tests {
    ($($name:ident: $logging:ident, $drop:ident;)*) => {$(
        #[test]
        fn $name() {
            assert_no_allocation(Logging::$logging, Drop::$drop);
        }
    )*};
}

no_allocation_tests! {
    no_allocation_with_logging_off: Off, Levitated;
    no_allocation_with_log_events_disabled: OnWithoutEvents, Levitated;
    no_allocation_with_stick_slip_logging_off: Off, StickSlip;
    no_allocation_with_stick_slip_log_events_disabled: OnWithoutEvents, StickSlip;
}

/// With logEvents on the same frames deliver one message per event, which may allocate
/// (formatting, the C strings): documented, not a real-time mode. Checks that the counter
/// sees allocations at all, so that the zeros above are not vacuous.
#[test]
fn messages_of_log_events_are_delivered_and_counted() {
    let mut frame = Frame::new(Logging::All, Drop::StickSlip);
    let before = frame.log.events.load(Ordering::Relaxed);
    let w = frame.run(Drop::StickSlip.frames());
    let events = frame.log.events.load(Ordering::Relaxed) - before;
    println!(
        "logging All, drop StickSlip: {} frames: {} allocations, {} contacts, {} \
         changes of contact.sticking, {events} logEvents messages",
        Drop::StickSlip.frames(),
        w.allocations,
        w.contacts,
        w.stick_changes
    );
    assert!(w.all_ok);
    assert!(
        events > w.contacts as usize,
        "{events} logEvents messages for {} contacts (onset and loss each)",
        w.contacts
    );
    assert!(
        w.allocations > 0,
        "{events} messages delivered without an allocation: is the counter armed?"
    );
}
