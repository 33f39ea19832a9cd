//! A deterministic fuzz/property test of the real FMU through its C ABI: random sequences of
//! calls of every `fmi2*` function (and, in `fmi3_random_call_sequences_keep_every_invariant`,
//! of the `fmi3*` Co-Simulation functions, with the invariants FMI 3.0 shares) with random (valid and invalid) value references, values
//! (NaN, ±inf, huge, denormals), step sizes (also <= 0), pointers (NULL where the standard
//! requires an array), FMU states (own, foreign, garbage) and serialized bytes (own, truncated,
//! corrupted), on one or two instances at a time.
//!
//! Invariants checked after every call:
//! - no crash and no hang (a watchdog aborts the process if one call takes longer than
//!   `FUZZ_CALL_LIMIT` seconds, default 120, and prints the call);
//! - the status is a valid `fmi2Status` and never `fmi2Pending` or `fmi2Fatal` (this FMU has
//!   no fatal condition: a Fatal is a panic inside it);
//! - a non-OK status comes with exactly one log message of that status from that instance
//!   (Discard and Warning only when their category is enabled), an OK status with none; no
//!   other instance logs anything;
//! - an instance in Error accepts only reset, free, the FMU-state functions, the getters and
//!   fmi2SetDebugLogging: every other function returns fmi2Error;
//! - after a Fatal only fmi2FreeInstance is accepted;
//! - an instance in StepComplete reports finite values for every Real variable;
//! - a non-positive or non-finite step size is an fmi2Error.
//!
//! Environment: `FUZZ_SEED` (default 0x5EED), `FUZZ_SECONDS` (default 5), `FUZZ_SEQUENCE=n`
//! (run only sequence n of the seed, to reproduce a failure), `FUZZ_KEEP_GOING=1` (collect
//! distinct violations instead of stopping at the first), `FUZZ_LENIENT=1` (non-finite outputs only counted
//! too), `FUZZ_LONG_STEPS=1` (also steps of 1 s and 1e300 s, seconds each). `scripts/fuzz.sh [seconds]` runs it
//! long in release.

use std::collections::BTreeMap;
use std::ffi::CString;
use std::fmt::Write as _;
use std::ptr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use crate::fmi2::*;
use crate::fmi3::{self as f3, Fmu3};
use model_description::{BaseType, Variable};

use super::Subject;

const WARNING: fmi2Status = fmi2Status_fmi2Warning;
const PENDING: fmi2Status = fmi2Status_fmi2Pending;

// ----- the PRNG -----------------------------------------------------------------------------

/// SplitMix64: small, fast, and good enough to pick calls.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    /// True with probability `p` percent.
    fn chance(&mut self, p: u64) -> bool {
        self.next() % 100 < p
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())]
    }
}

// ----- the interface ------------------------------------------------------------------------

fn vrs_where(variables: &[Variable], f: impl Fn(&Variable) -> bool) -> Vec<u32> {
    variables
        .iter()
        .filter(|v| f(v))
        .map(|v| v.value_reference)
        .collect()
}

/// The library under test and what its variable table says.
struct Interface {
    /// The FMU's library.
    library: FmuLibrary,
    /// Whether fmi2Instantiate must accept fmi2ModelExchange.
    model_exchange: bool,
    /// Value references of no variable: [`INVALID_VRS`] less the table's.
    invalid: Vec<u32>,
    reals: Vec<u32>,
    integers: Vec<u32>,
    booleans: Vec<u32>,
    /// Start values of the Reals (for plausible random values).
    real_start: BTreeMap<u32, f64>,
}

impl Interface {
    fn new(subject: &Subject) -> Self {
        let variables = subject.variables;
        let known = |r: &u32| variables.iter().any(|v| v.value_reference == *r);
        let invalid: Vec<u32> = INVALID_VRS.iter().copied().filter(|r| !known(r)).collect();
        assert!(
            invalid.len() >= 4,
            "too few unknown value references: {invalid:?}"
        );
        Interface {
            library: subject.library,
            model_exchange: subject.model_exchange,
            invalid,
            reals: vrs_where(variables, |v| matches!(v.base_type, BaseType::Real)),
            integers: vrs_where(variables, |v| {
                matches!(v.base_type, BaseType::Integer | BaseType::Enumeration(_))
            }),
            booleans: vrs_where(variables, |v| matches!(v.base_type, BaseType::Boolean)),
            real_start: variables
                .iter()
                .filter_map(|v| v.start.map(|s| (v.value_reference, s)))
                .collect(),
        }
    }
}

/// Candidates for unknown value references; those of a table's variables are left out.
const INVALID_VRS: [u32; 8] = [0, 5, 99, 119, 152, 999, 9999, u32::MAX];

fn random_vr(rng: &mut Rng, valid: &[u32], all: &Interface) -> u32 {
    match rng.below(30) {
        0 => rng.pick(&all.invalid),
        1 => rng.next() as u32,
        // A value reference of another type (a likely mix-up).
        // (A table without variables of that type: an unknown reference instead.)
        2 => {
            let other = [&all.reals, &all.integers, &all.booleans][rng.below(3)];
            rng.pick(if other.is_empty() {
                &all.invalid
            } else {
                other
            })
        }
        _ => rng.pick(if valid.is_empty() {
            &all.invalid
        } else {
            valid
        }),
    }
}

fn random_real(rng: &mut Rng, vr: u32, all: &Interface) -> f64 {
    const SPECIAL: [f64; 14] = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        f64::MAX,
        f64::MIN,
        f64::MIN_POSITIVE,
        5e-324,
        -5e-324,
        1e300,
        -1e300,
        1e-300,
        1.0,
    ];
    match rng.below(10) {
        0..=2 => rng.pick(&SPECIAL),
        3 => f64::from_bits(rng.next()),
        4 => (rng.unit() - 0.5) * 10f64.powi(rng.below(40) as i32 - 20),
        _ => {
            // Near the start value: what an importer would plausibly set.
            let start = all.real_start.get(&vr).copied().unwrap_or(1e-4);
            let start = if start == 0.0 { 1e-4 } else { start };
            start * (0.25 + 2.0 * rng.unit()) * if rng.chance(10) { -1.0 } else { 1.0 }
        }
    }
}

fn random_integer(rng: &mut Rng) -> i32 {
    match rng.below(6) {
        0 => rng.pick(&[i32::MIN, i32::MAX, -1, 0]),
        1 => rng.next() as i32,
        _ => rng.pick(&[1, 2, 1, 2, 3]),
    }
}

fn random_boolean(rng: &mut Rng) -> fmi2Boolean {
    match rng.below(8) {
        0 => rng.pick(&[-1, 2, i32::MAX, i32::MIN]),
        1..=4 => 1,
        _ => 0,
    }
}

static LONG_STEPS: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

fn random_step(rng: &mut Rng) -> f64 {
    match rng.below(40) {
        0 => 0.0,
        1 => -1e-4,
        2 => f64::NAN,
        3 => f64::INFINITY,
        4 => f64::NEG_INFINITY,
        5 => 5e-324,
        6 => 1e-15,
        7 => -0.0,
        8 => rng.pick(&[1e-2, 2e-2, 5e-2]),
        9 => {
            // Rare, and slow: a long step (the integrator is limited to 10^7 steps, some
            // seconds). Only in long runs (`FUZZ_LONG_STEPS=1`, set by scripts/fuzz.sh).
            if rng.chance(5) && LONG_STEPS.load(Ordering::Relaxed) {
                rng.pick(&[1.0, 1e300])
            } else {
                1e-1
            }
        }
        10..=12 => 1e-6 * (1.0 + 99.0 * rng.unit()),
        _ => 1e-4 * (0.5 + 10.0 * rng.unit()),
    }
}

// ----- the expected state machine ---------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum St {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
    /// A state restored from bytes that should have been refused: no expectations until reset.
    Unknown,
}

/// Which categories are enabled, as fmi2SetDebugLogging defines it.
#[derive(Clone, Copy, Debug)]
struct Logging {
    discard: bool,
    warning: bool,
}

struct Slot {
    fmu: Fmu,
    st: St,
    t: f64,
    stop: Option<f64>,
    logging: Logging,
    /// FMU states this instance handed out, with the state machine's state inside.
    states: Vec<(fmi2FMUstate, St)>,
}

/// The category bits a list of names stands for; `None` if one is unknown or NULL.
fn category_mask(names: &[Option<&str>]) -> Option<(bool, bool)> {
    let (mut d, mut w) = (false, false);
    for name in names {
        match (*name)? {
            "logStatusDiscard" => d = true,
            "logStatusWarning" => w = true,
            "logAll" => (d, w) = (true, true),
            "logEvents" | "logStatusError" | "logStatusFatal" => {}
            _ => return None,
        }
    }
    Some((d, w))
}

// ----- one sequence -------------------------------------------------------------------------

struct Stats {
    sequences: u64,
    calls: u64,
    by_status: [u64; 6],
    by_function: BTreeMap<&'static str, u64>,
    slowest: (Duration, String),
    steps_ok: u64,
    steps_discarded: u64,
    slowest_call: (Duration, String),
    /// Simulated time of every OK step, summed.
    simulated: f64,
}

struct Fuzzer<'a> {
    rng: Rng,
    all: &'a Interface,
    slots: Vec<Option<Slot>>,
    /// Serialized states (bytes, the state inside).
    blobs: Vec<(Vec<u8>, St)>,
    trace: Vec<String>,
    stats: &'a mut Stats,
    watchdog: &'a Watchdog,
    /// The end of the run: a sequence stops early there.
    deadline: Instant,
}

type Violation = String;

/// fmi2SetDebugLogging's loggingOn, the (discard, warning) categories named (None: refused),
/// and whether the list was empty.
type LoggingChange = (bool, Option<(bool, bool)>, bool);

/// The tag of non-finite outputs in StepComplete (once a known bug, now fixed and tested in
/// tests/fmi2_stress.rs): they fail the run; `FUZZ_LENIENT=1` only counts and prints them.
const KNOWN_NON_FINITE: &str = "[known bug: non-finite output]";

impl Fuzzer<'_> {
    fn new_slot(&mut self) -> Option<Slot> {
        let logging_on = self.rng.chance(70);
        let name = match self.rng.below(6) {
            0 => "100% %s %n %%".to_owned(),
            1 => "x".repeat(1 + self.rng.below(5000)),
            _ => format!("fuzz{}", self.rng.below(100)),
        };
        let fmu = self.all.library.instantiate(&name, logging_on);
        Some(Slot {
            fmu,
            st: St::Instantiated,
            t: 0.0,
            stop: None,
            logging: Logging {
                discard: logging_on,
                warning: logging_on,
            },
            states: Vec::new(),
        })
    }

    fn note(&mut self, text: String) {
        self.watchdog.set(&text);
        self.trace.push(text);
    }

    fn fail(&self, what: String) -> Violation {
        let mut out = format!("{what}\n  calls of this sequence:\n");
        for (i, line) in self.trace.iter().enumerate().rev().take(40).rev() {
            let _ = writeln!(out, "  {i:4} {line}");
        }
        out
    }

    /// Fuzzes fmi2Instantiate itself: random arguments; only the valid combination may succeed.
    fn instantiate_call(&mut self) -> Result<(), Violation> {
        let api = self.all.library.api();
        let recorder = Box::<Recorder>::default();
        let good = recorder.callbacks();
        let no_logger = fmi2CallbackFunctions {
            logger: None,
            ..good
        };
        let huge = CString::new("n".repeat(100_000)).unwrap();
        let names = [
            Some(c"ok"),
            Some(c""),
            None,
            Some(huge.as_c_str()),
            Some(c"%s%n%d"),
        ];
        let guid = self.all.library.guid();
        let guids = [Some(guid.as_c_str()), Some(c"{bad}"), None, Some(c"")];
        let types = [fmi2Type_fmi2CoSimulation, fmi2Type_fmi2ModelExchange, 7];
        let locations = [None, Some(c"file:///tmp"), Some(c"%%%"), Some(c"")];
        let functions = [Some(&good), None, Some(&no_logger)];
        let (ni, gi, ti, li, fi) = (
            self.rng.below(names.len()),
            self.rng.below(guids.len()),
            self.rng.below(types.len()),
            self.rng.below(locations.len()),
            self.rng.below(functions.len()),
        );
        let (name, g, ty, loc, func) = (
            names[ni],
            guids[gi],
            types[ti],
            locations[li],
            functions[fi],
        );
        self.note(format!(
            "fmi2Instantiate(name #{ni}, guid #{gi}, type {ty}, location #{li}, functions #{fi})"
        ));
        let c = unsafe {
            (api.instantiate.unwrap())(
                name.map_or(ptr::null(), |s| s.as_ptr()),
                ty,
                g.map_or(ptr::null(), |s| s.as_ptr()),
                loc.map_or(ptr::null(), |s| s.as_ptr()),
                func.map_or(ptr::null(), |f| f as *const _),
                0,
                self.rng.chance(50) as fmi2Boolean,
            )
        };
        self.stats.calls += 1;
        *self.stats.by_function.entry("fmi2Instantiate").or_default() += 1;
        // Co-Simulation, and Model Exchange where the library offers it.
        let types_offered = usize::from(self.all.model_exchange);
        let valid = matches!(ni, 0 | 3 | 4) && gi == 0 && ti <= types_offered && fi == 0;
        let records = recorder.take();
        if !c.is_null() {
            unsafe { (api.free_instance.unwrap())(c) };
        }
        if valid == c.is_null() {
            return Err(self.fail(format!(
                "fmi2Instantiate returned {c:p} for arguments that are {}",
                if valid { "valid" } else { "invalid" }
            )));
        }
        let expected = usize::from(!valid && fi == 0);
        if records.len() != expected {
            return Err(self.fail(format!(
                "fmi2Instantiate: {} log messages, expected {expected}: {records:#?}",
                records.len()
            )));
        }
        Ok(())
    }

    fn run(&mut self, calls: usize) -> Result<(), Violation> {
        let n_slots = 1 + self.rng.below(2);
        self.slots = (0..n_slots).map(|_| None).collect();
        for i in 0..n_slots {
            self.slots[i] = self.new_slot();
        }
        for _ in 0..calls {
            if Instant::now() > self.deadline {
                break;
            }
            if self.rng.chance(1) {
                self.instantiate_call()?;
                continue;
            }
            let i = self.rng.below(self.slots.len());
            if self.slots[i].is_none() {
                self.slots[i] = self.new_slot();
            }
            self.call(i)?;
        }
        // Free everything (states left to fmi2FreeInstance half of the time).
        for i in 0..self.slots.len() {
            if let Some(mut slot) = self.slots[i].take() {
                if self.rng.chance(50) {
                    for (mut s, _) in std::mem::take(&mut slot.states) {
                        slot.fmu.free_state(&mut s);
                    }
                }
                slot.fmu.log.take();
            }
        }
        Ok(())
    }

    /// One random call on instance `i`, and the invariants.
    fn call(&mut self, i: usize) -> Result<(), Violation> {
        let api = self.all.library.api();
        let all = self.all;
        // A state handle of another instance, or garbage that must not be dereferenced.
        let foreign: fmi2FMUstate = self
            .slots
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .filter_map(|(_, s)| s.as_ref())
            .flat_map(|s| s.states.iter().map(|(p, _)| *p))
            .next()
            .unwrap_or(0x40 as fmi2FMUstate);
        let rng = &mut self.rng;
        let slot = self.slots[i].as_mut().unwrap();
        let c = slot.fmu.c;
        let st_before = slot.st;
        // Half of the calls move the instance on (so that deep states are reached), the
        // others are any function at all.
        let choice = if rng.chance(50) {
            match st_before {
                St::Instantiated => rng.pick(&[0, 1, 1, 19, 23, 24]),
                St::Init => rng.pick(&[2, 19, 24, 26]),
                St::StepComplete => rng.pick(&[6, 6, 6, 6, 7, 8, 19, 26, 30, 35, 32]),
                St::StepFailed => rng.pick(&[5, 32, 4, 29]),
                St::Terminated | St::Error | St::Fatal | St::Unknown => rng.pick(&[5, 5, 32]),
            }
        } else {
            rng.below(38)
        };
        let guided = rng.chance(70);
        let mut after_ok: Option<St> = None; // the state an OK call leads to (None: unchanged)
        let mut discard_to: Option<St> = None;
        let mut h_invalid = false;
        let mut free_handle: Option<usize> = None;
        let mut new_handle: Option<(fmi2FMUstate, Option<usize>)> = None;
        let mut deserialized: Option<St> = None;
        let mut must_fail = false;
        let mut logging_change: Option<LoggingChange> = None;
        let mut text;

        // NULL instead of an array of `n > 0` elements now and then.
        let null_chance = 4;
        let n = if rng.chance(20) { 0 } else { 1 + rng.below(4) };

        macro_rules! arr {
            ($v:expr) => {
                if rng.chance(null_chance) {
                    must_fail |= n > 0;
                    ptr::null()
                } else {
                    $v.as_ptr()
                }
            };
        }
        macro_rules! arr_mut {
            ($v:expr) => {
                if rng.chance(null_chance) {
                    must_fail |= n > 0;
                    ptr::null_mut()
                } else {
                    $v.as_mut_ptr()
                }
            };
        }

        let call_started = Instant::now();
        let (name, status): (&'static str, fmi2Status) = unsafe {
            match choice {
                0 => {
                    let tol_def = rng.chance(50);
                    let tol = rng.pick(&[1e-6, 1e-10, 0.0, -1.0, f64::NAN, 1e300]);
                    let start = rng.pick(&[0.0, 0.0, 0.0, 1.0, -5.0, f64::NAN, 1e300]);
                    let stop_def = rng.chance(30);
                    let stop = start + rng.pick(&[1e-3, 1e-2, 0.1, -1.0, 0.0, f64::INFINITY]);
                    text = format!(
                        "fmi2SetupExperiment({tol_def}, {tol:?}, {start:?}, {stop_def}, {stop:?})"
                    );
                    let s = (api.setup_experiment.unwrap())(
                        c,
                        tol_def as fmi2Boolean,
                        tol,
                        start,
                        stop_def as fmi2Boolean,
                        stop,
                    );
                    if s == OK {
                        slot.t = start;
                        slot.stop = stop_def.then_some(stop);
                    }
                    ("fmi2SetupExperiment", s)
                }
                1 => {
                    text = "fmi2EnterInitializationMode".into();
                    after_ok = Some(St::Init);
                    (
                        "fmi2EnterInitializationMode",
                        (api.enter_initialization_mode.unwrap())(c),
                    )
                }
                2 | 3 => {
                    text = "fmi2ExitInitializationMode".into();
                    after_ok = Some(St::StepComplete);
                    (
                        "fmi2ExitInitializationMode",
                        (api.exit_initialization_mode.unwrap())(c),
                    )
                }
                4 => {
                    text = "fmi2Terminate".into();
                    after_ok = Some(St::Terminated);
                    ("fmi2Terminate", (api.terminate.unwrap())(c))
                }
                5 => {
                    text = "fmi2Reset".into();
                    after_ok = Some(St::Instantiated);
                    let s = (api.reset.unwrap())(c);
                    if s == OK {
                        slot.t = 0.0;
                        slot.stop = None;
                    }
                    ("fmi2Reset", s)
                }
                6..=12 => {
                    let h = if guided {
                        1e-4 * (0.2 + 20.0 * rng.unit())
                    } else {
                        random_step(rng)
                    };
                    let t = match if guided { 11 } else { rng.below(12) } {
                        0 => slot.t + 1e-3,
                        1 => slot.t - 1e-3,
                        2 => slot.t * (1.0 + 1e-12),
                        3 => rng.pick(&[f64::NAN, f64::INFINITY, -1.0, 0.0]),
                        _ => slot.t,
                    };
                    h_invalid = !(h.is_finite() && h > 0.0);
                    let no_prior = rng.chance(50) as fmi2Boolean;
                    text = format!("fmi2DoStep({t:?}, {h:?}, {no_prior})");
                    let s = (api.do_step.unwrap())(c, t, h, no_prior);
                    match s {
                        OK => self.stats.steps_ok += 1,
                        DISCARD => self.stats.steps_discarded += 1,
                        _ => {}
                    }
                    if s == OK {
                        self.stats.simulated += h;
                        slot.t = t + h;
                        if let Some(stop) = slot.stop {
                            slot.t = slot.t.min(stop);
                        }
                    }
                    after_ok = Some(St::StepComplete);
                    discard_to = Some(St::StepFailed);
                    ("fmi2DoStep", s)
                }
                13 => {
                    text = "fmi2CancelStep".into();
                    ("fmi2CancelStep", (api.cancel_step.unwrap())(c))
                }
                14 | 15 => {
                    let vrs: Vec<u32> = (0..n).map(|_| random_vr(rng, &all.reals, all)).collect();
                    must_fail |= vrs.iter().any(|v| !all.reals.contains(v));
                    let mut out = vec![0.0; n];
                    text = format!("fmi2GetReal({vrs:?})");
                    let s = (api.get_real.unwrap())(c, arr!(vrs), n, arr_mut!(out));
                    ("fmi2GetReal", s)
                }
                16 => {
                    let vrs: Vec<u32> =
                        (0..n).map(|_| random_vr(rng, &all.integers, all)).collect();
                    must_fail |= vrs.iter().any(|v| !all.integers.contains(v));
                    let mut out = vec![0; n];
                    text = format!("fmi2GetInteger({vrs:?})");
                    (
                        "fmi2GetInteger",
                        (api.get_integer.unwrap())(c, arr!(vrs), n, arr_mut!(out)),
                    )
                }
                17 => {
                    let vrs: Vec<u32> =
                        (0..n).map(|_| random_vr(rng, &all.booleans, all)).collect();
                    must_fail |= vrs.iter().any(|v| !all.booleans.contains(v));
                    let mut out = vec![0; n];
                    text = format!("fmi2GetBoolean({vrs:?})");
                    (
                        "fmi2GetBoolean",
                        (api.get_boolean.unwrap())(c, arr!(vrs), n, arr_mut!(out)),
                    )
                }
                18 => {
                    let vrs: Vec<u32> = (0..n).map(|_| random_vr(rng, &all.reals, all)).collect();
                    must_fail |= vrs.iter().any(|v| !all.reals.contains(v));
                    let mut out: Vec<fmi2String> = vec![ptr::null(); n];
                    must_fail |= n > 0;
                    text = format!("fmi2GetString({vrs:?})");
                    (
                        "fmi2GetString",
                        (api.get_string.unwrap())(c, arr!(vrs), n, arr_mut!(out)),
                    )
                }
                19..=22 => {
                    let vrs: Vec<u32> = (0..n).map(|_| random_vr(rng, &all.reals, all)).collect();
                    must_fail |= vrs.iter().any(|v| !all.reals.contains(v));
                    let values: Vec<f64> =
                        vrs.iter().map(|&vr| random_real(rng, vr, all)).collect();
                    text = format!("fmi2SetReal({vrs:?}, {values:?})");
                    (
                        "fmi2SetReal",
                        (api.set_real.unwrap())(c, arr!(vrs), n, arr!(values)),
                    )
                }
                23 => {
                    let vrs: Vec<u32> =
                        (0..n).map(|_| random_vr(rng, &all.integers, all)).collect();
                    must_fail |= vrs.iter().any(|v| !all.integers.contains(v));
                    let values: Vec<i32> = (0..n).map(|_| random_integer(rng)).collect();
                    text = format!("fmi2SetInteger({vrs:?}, {values:?})");
                    (
                        "fmi2SetInteger",
                        (api.set_integer.unwrap())(c, arr!(vrs), n, arr!(values)),
                    )
                }
                24 => {
                    let vrs: Vec<u32> =
                        (0..n).map(|_| random_vr(rng, &all.booleans, all)).collect();
                    must_fail |= vrs.iter().any(|v| !all.booleans.contains(v));
                    let values: Vec<i32> = (0..n).map(|_| random_boolean(rng)).collect();
                    text = format!("fmi2SetBoolean({vrs:?}, {values:?})");
                    (
                        "fmi2SetBoolean",
                        (api.set_boolean.unwrap())(c, arr!(vrs), n, arr!(values)),
                    )
                }
                25 => {
                    let vrs: Vec<u32> = (0..n).map(|_| random_vr(rng, &all.reals, all)).collect();
                    must_fail |= vrs.iter().any(|v| !all.reals.contains(v));
                    let values: Vec<fmi2String> = (0..n)
                        .map(|_| {
                            if rng.chance(30) {
                                ptr::null()
                            } else {
                                c"%s%n".as_ptr()
                            }
                        })
                        .collect();
                    must_fail |= n > 0;
                    text = format!("fmi2SetString({vrs:?})");
                    (
                        "fmi2SetString",
                        (api.set_string.unwrap())(c, arr!(vrs), n, arr!(values)),
                    )
                }
                26 => {
                    let vrs: Vec<u32> = (0..n).map(|_| random_vr(rng, &all.reals, all)).collect();
                    must_fail |= vrs.iter().any(|v| !all.reals.contains(v));
                    let orders: Vec<i32> = (0..n).map(|_| rng.pick(&[1, 1, 1, 0, 2, -1])).collect();
                    let values: Vec<f64> =
                        vrs.iter().map(|&vr| random_real(rng, vr, all)).collect();
                    text = format!("fmi2SetRealInputDerivatives({vrs:?}, {orders:?}, {values:?})");
                    (
                        "fmi2SetRealInputDerivatives",
                        (api.set_real_input_derivatives.unwrap())(
                            c,
                            arr!(vrs),
                            n,
                            arr!(orders),
                            arr!(values),
                        ),
                    )
                }
                27 => {
                    let vrs: Vec<u32> = (0..n).map(|_| random_vr(rng, &all.reals, all)).collect();
                    must_fail |= vrs.iter().any(|v| !all.reals.contains(v));
                    let orders: Vec<i32> = (0..n).map(|_| rng.pick(&[1, 1, 0, 2])).collect();
                    let mut out = vec![0.0; n];
                    text = format!("fmi2GetRealOutputDerivatives({vrs:?}, {orders:?})");
                    (
                        "fmi2GetRealOutputDerivatives",
                        (api.get_real_output_derivatives.unwrap())(
                            c,
                            arr!(vrs),
                            n,
                            arr!(orders),
                            arr_mut!(out),
                        ),
                    )
                }
                28 => {
                    let unknown: Vec<u32> =
                        (0..n).map(|_| random_vr(rng, &all.reals, all)).collect();
                    let known: Vec<u32> = (0..n).map(|_| random_vr(rng, &all.reals, all)).collect();
                    let seed = vec![1.0; n];
                    let mut out = vec![0.0; n];
                    must_fail = true;
                    text = format!("fmi2GetDirectionalDerivative({unknown:?}, {known:?})");
                    (
                        "fmi2GetDirectionalDerivative",
                        (api.get_directional_derivative.unwrap())(
                            c,
                            arr!(unknown),
                            n,
                            arr!(known),
                            n,
                            arr!(seed),
                            arr_mut!(out),
                        ),
                    )
                }
                29 => {
                    let kind = rng.pick(&[0, 1, 2, 3, 4, -1, 7]) as fmi2StatusKind;
                    let which = rng.below(5);
                    let null = rng.chance(10);
                    text = format!(
                        "fmi2Get{}Status({kind}, null {null})",
                        ["", "Real", "Integer", "Boolean", "String"][which]
                    );
                    let mut vs: fmi2Status = 0;
                    let mut vr: f64 = 0.0;
                    let mut vi: i32 = 0;
                    let mut vb: fmi2Boolean = 0;
                    let mut vstr: fmi2String = ptr::null();
                    match which {
                        0 => (
                            "fmi2GetStatus",
                            (api.get_status.unwrap())(
                                c,
                                kind,
                                if null { ptr::null_mut() } else { &mut vs },
                            ),
                        ),
                        1 => (
                            "fmi2GetRealStatus",
                            (api.get_real_status.unwrap())(
                                c,
                                kind,
                                if null { ptr::null_mut() } else { &mut vr },
                            ),
                        ),
                        2 => (
                            "fmi2GetIntegerStatus",
                            (api.get_integer_status.unwrap())(
                                c,
                                kind,
                                if null { ptr::null_mut() } else { &mut vi },
                            ),
                        ),
                        3 => (
                            "fmi2GetBooleanStatus",
                            (api.get_boolean_status.unwrap())(
                                c,
                                kind,
                                if null { ptr::null_mut() } else { &mut vb },
                            ),
                        ),
                        _ => (
                            "fmi2GetStringStatus",
                            (api.get_string_status.unwrap())(
                                c,
                                kind,
                                if null { ptr::null_mut() } else { &mut vstr },
                            ),
                        ),
                    }
                }
                30 | 31 => {
                    // fmi2GetFMUstate: new, reusing one of ours, a foreign one, or NULL out.
                    let mode = rng.below(6);
                    let reuse = (!slot.states.is_empty()).then(|| rng.below(slot.states.len()));
                    let mut handle: fmi2FMUstate = match (mode, reuse) {
                        (0 | 1, Some(k)) => slot.states[k].0,
                        (2, _) => foreign,
                        _ => ptr::null_mut(),
                    };
                    let null_out = mode == 3 && rng.chance(30);
                    text = format!("fmi2GetFMUstate(mode {mode}, {handle:p}, null {null_out})");
                    let s = (api.get_fmu_state.unwrap())(
                        c,
                        if null_out {
                            ptr::null_mut()
                        } else {
                            &mut handle
                        },
                    );
                    if s == OK {
                        let reused = match (mode, reuse) {
                            (0 | 1, Some(k)) => Some(k),
                            _ => None,
                        };
                        new_handle = Some((handle, reused));
                    }
                    ("fmi2GetFMUstate", s)
                }
                32 => {
                    let mode = rng.below(5);
                    let handle = match mode {
                        0 => ptr::null_mut(),
                        1 => foreign,
                        _ if !slot.states.is_empty() => slot.states[rng.below(slot.states.len())].0,
                        _ => 0x1000 as fmi2FMUstate,
                    };
                    let target = slot
                        .states
                        .iter()
                        .find(|(p, _)| *p == handle)
                        .map(|(_, s)| *s);
                    text = format!("fmi2SetFMUstate({handle:p} -> {target:?})");
                    must_fail = target.is_none();
                    after_ok = target.or(Some(St::Unknown));
                    ("fmi2SetFMUstate", (api.set_fmu_state.unwrap())(c, handle))
                }
                33 => {
                    let k = (!slot.states.is_empty()).then(|| rng.below(slot.states.len()));
                    let mode = rng.below(4);
                    let mut handle = match (mode, k) {
                        (0, _) => ptr::null_mut(),
                        (1, _) => foreign,
                        (_, Some(k)) => slot.states[k].0,
                        _ => ptr::null_mut(),
                    };
                    let null_slot = rng.chance(10);
                    text = format!("fmi2FreeFMUstate({handle:p}, null slot {null_slot})");
                    let s = (api.free_fmu_state.unwrap())(
                        c,
                        if null_slot {
                            ptr::null_mut()
                        } else {
                            &mut handle
                        },
                    );
                    if s == OK && mode >= 2 && !null_slot {
                        free_handle = k;
                    }
                    ("fmi2FreeFMUstate", s)
                }
                34 | 35 => {
                    // Size + serialize of one of ours (or foreign/NULL/garbage), with odd sizes.
                    // A failing size call is the call checked; an OK one logs nothing, so the
                    // serialize call that follows is checked with the records of both.
                    let handle = match rng.below(8) {
                        0 => ptr::null_mut(),
                        1 => foreign,
                        _ if !slot.states.is_empty() => slot.states[rng.below(slot.states.len())].0,
                        _ => 0x2000 as fmi2FMUstate,
                    };
                    let target = slot
                        .states
                        .iter()
                        .find(|(p, _)| *p == handle)
                        .map(|(_, s)| *s);
                    must_fail = target.is_none();
                    let mut size = 0usize;
                    let null_size = rng.chance(5);
                    must_fail |= null_size;
                    let s = (api.serialized_fmu_state_size.unwrap())(
                        c,
                        handle,
                        if null_size {
                            ptr::null_mut()
                        } else {
                            &mut size
                        },
                    );
                    text = format!(
                        "fmi2SerializedFMUstateSize({handle:p}, null {null_size}) = {size}"
                    );
                    if s != OK || rng.chance(20) {
                        ("fmi2SerializedFMUstateSize", s)
                    } else {
                        self.stats.calls += 1;
                        self.trace.push(text.clone());
                        let given = match rng.below(6) {
                            0 => size.saturating_sub(1),
                            1 => size + 7,
                            2 => 0,
                            _ => size,
                        };
                        let mut buffer = vec![0 as fmi2Byte; given.max(1)];
                        let null_buf = rng.chance(5);
                        must_fail |= given < size || (null_buf && given > 0);
                        text = format!("fmi2SerializeFMUstate({handle:p}, size {given} of {size}, null {null_buf})");
                        let s = (api.serialize_fmu_state.unwrap())(
                            c,
                            handle,
                            if null_buf {
                                ptr::null_mut()
                            } else {
                                buffer.as_mut_ptr()
                            },
                            given,
                        );
                        if s == OK {
                            if let Some(st) = target {
                                let bytes: Vec<u8> =
                                    buffer[..size].iter().map(|&b| b as u8).collect();
                                if self.blobs.len() > 16 {
                                    self.blobs.remove(0);
                                }
                                self.blobs.push((bytes, st));
                            }
                        }
                        ("fmi2SerializeFMUstate", s)
                    }
                }
                36 => {
                    // Deserialize: intact, truncated, a flipped byte, trailing bytes, garbage.
                    let mode = rng.below(7);
                    let (mut bytes, st) = if self.blobs.is_empty() {
                        (vec![0u8; 64], St::Unknown)
                    } else {
                        self.blobs[rng.below(self.blobs.len())].clone()
                    };
                    let intact = mode <= 2 && !self.blobs.is_empty();
                    match mode {
                        3 => bytes.truncate(rng.below(bytes.len().max(1))),
                        4 if !bytes.is_empty() => {
                            let k = rng.below(bytes.len());
                            bytes[k] ^= 1 << rng.below(8);
                        }
                        5 => bytes.extend_from_slice(&[0, 1, 2]),
                        6 => bytes.iter_mut().for_each(|b| *b = rng.next() as u8),
                        _ => {}
                    }
                    let mut handle: fmi2FMUstate = ptr::null_mut();
                    let null_bytes = rng.chance(5);
                    let null_out = rng.chance(5);
                    text = format!(
                        "fmi2DeSerializeFMUstate(mode {mode}, {} bytes, null {null_bytes}/{null_out})",
                        bytes.len()
                    );
                    let s = (api.deserialize_fmu_state.unwrap())(
                        c,
                        if null_bytes {
                            ptr::null()
                        } else {
                            bytes.as_ptr().cast()
                        },
                        bytes.len(),
                        if null_out {
                            ptr::null_mut()
                        } else {
                            &mut handle
                        },
                    );
                    if s == OK {
                        new_handle = Some((handle, None));
                        deserialized = Some(if intact { st } else { St::Unknown });
                        if !intact {
                            eprintln!("NOTE: fmi2DeSerializeFMUstate accepted modified bytes (mode {mode})");
                        }
                    }
                    ("fmi2DeSerializeFMUstate", s)
                }
                _ => {
                    // fmi2SetDebugLogging with known, unknown and NULL categories.
                    let on = rng.chance(50);
                    let k = rng.below(4);
                    let owned: Vec<Option<CString>> = (0..k)
                        .map(|_| match rng.below(10) {
                            0 => None,
                            1 => Some(CString::new("logNothing%s").unwrap()),
                            _ => Some(CString::new(rng.pick(LOG_CATEGORIES)).unwrap()),
                        })
                        .collect();
                    let names: Vec<Option<&str>> = owned
                        .iter()
                        .map(|o| o.as_ref().map(|c| c.to_str().unwrap()))
                        .collect();
                    let pointers: Vec<fmi2String> = owned
                        .iter()
                        .map(|o| o.as_ref().map_or(ptr::null(), |c| c.as_ptr()))
                        .collect();
                    let null_array = k > 0 && rng.chance(10);
                    text = format!("fmi2SetDebugLogging({on}, {names:?}, null {null_array})");
                    let s = (api.set_debug_logging.unwrap())(
                        c,
                        on as fmi2Boolean,
                        k,
                        if null_array {
                            ptr::null()
                        } else {
                            pointers.as_ptr()
                        },
                    );
                    logging_change = Some((
                        on,
                        if null_array {
                            None
                        } else {
                            category_mask(&names)
                        },
                        k == 0,
                    ));
                    ("fmi2SetDebugLogging", s)
                }
            }
        };
        let took = call_started.elapsed();
        if took > self.stats.slowest_call.0 {
            self.stats.slowest_call = (took, format!("{text} -> {status}"));
        }
        self.trace.push(format!("#{i} {text} -> {status}"));
        self.watchdog.set(&text);
        self.stats.calls += 1;
        if status == OK {
            if let Some((on, Some((d, w)), empty)) = logging_change {
                let slot = self.slots[i].as_mut().unwrap();
                let l = &mut slot.logging;
                match (on, empty) {
                    (true, true) => (l.discard, l.warning) = (true, true),
                    (false, true) => (l.discard, l.warning) = (false, false),
                    (true, false) => (l.discard, l.warning) = (d, w),
                    (false, false) => {
                        l.discard &= !d;
                        l.warning &= !w;
                    }
                }
            }
        }
        self.check(
            name,
            i,
            status,
            st_before,
            after_ok,
            discard_to,
            h_invalid,
            must_fail,
            free_handle,
            &text,
        )?;
        let slot = self.slots[i].as_mut().unwrap();
        if status == OK {
            if let Some((handle, reused)) = new_handle {
                let st = deserialized.unwrap_or(st_before);
                match reused {
                    Some(k) => slot.states[k].1 = st,
                    None => slot.states.push((handle, st)),
                }
            }
        }
        // Now and then a free and a new instance.
        if self.rng.chance(1) {
            let slot = self.slots[i].take().unwrap();
            self.note(format!("fmi2FreeInstance({})", slot.fmu.name));
            slot.fmu.free();
            self.stats.calls += 1;
            *self
                .stats
                .by_function
                .entry("fmi2FreeInstance")
                .or_default() += 1;
        }
        Ok(())
    }

    /// The invariants after one call on slot `i`, and the expected state afterwards.
    #[allow(clippy::too_many_arguments)]
    fn check(
        &mut self,
        name: &'static str,
        i: usize,
        status: fmi2Status,
        st_before: St,
        after_ok: Option<St>,
        discard_to: Option<St>,
        h_invalid: bool,
        must_fail: bool,
        free_handle: Option<usize>,
        text: &str,
    ) -> Result<(), Violation> {
        *self.stats.by_function.entry(name).or_default() += 1;
        if (0..=5).contains(&status) {
            self.stats.by_status[status as usize] += 1;
        } else {
            return Err(self.fail(format!("{text}: status {status} is not an fmi2Status")));
        }
        if status == PENDING || status == FATAL {
            return Err(self.fail(format!("BUG: {text} returned status {status}")));
        }
        let slot = self.slots[i].as_ref().unwrap();
        let records = slot.fmu.log.take();
        let non_ok: Vec<&Record> = records.iter().filter(|r| r.status != OK).collect();
        let expected = match status {
            OK => 0,
            DISCARD => usize::from(slot.logging.discard),
            WARNING => usize::from(slot.logging.warning),
            _ => 1,
        };
        if non_ok.len() != expected {
            return Err(self.fail(format!(
                "{text} returned {status} with {} status messages, expected {expected}: {records:#?}",
                non_ok.len()
            )));
        }
        for r in &non_ok {
            if r.status != status || !r.message.starts_with(name) || r.instance != slot.fmu.name {
                return Err(self.fail(format!(
                    "{text} returned {status}; its message does not match (status, function, \
                     instance {:?}): {r:#?}",
                    slot.fmu.name
                )));
            }
        }
        for (j, other) in self.slots.iter().enumerate() {
            if let Some(other) = other.as_ref().filter(|_| j != i) {
                let r = other.fmu.log.take();
                if !r.is_empty() {
                    return Err(self.fail(format!(
                        "{text} on instance {i} made instance {j} log: {r:#?}"
                    )));
                }
            }
        }
        if must_fail && status == OK && st_before != St::Unknown {
            return Err(self.fail(format!(
                "{text} returned OK: a NULL array, an unknown value reference or an FMU state \
                 that is not this instance's must be refused"
            )));
        }
        if h_invalid && status != ERROR && st_before != St::Unknown {
            return Err(self.fail(format!("{text}: an invalid step size returned {status}")));
        }
        match st_before {
            St::Error if REFUSED_WHEN_TERMINATED_OR_IN_ERROR.contains(&name) && status != ERROR => {
                return Err(self.fail(format!("{text} in state Error returned {status}")));
            }
            St::Fatal if status != ERROR && status != FATAL => {
                return Err(self.fail(format!("{text} in state Fatal returned {status}")));
            }
            _ => {}
        }
        // The state afterwards.
        let slot = self.slots[i].as_mut().unwrap();
        slot.st = match status {
            OK => after_ok.unwrap_or(st_before),
            DISCARD => discard_to.unwrap_or(st_before),
            FATAL => St::Fatal,
            _ if st_before == St::Fatal => St::Fatal,
            _ => St::Error,
        };
        if let Some(k) = free_handle {
            slot.states.remove(k);
        }
        if slot.st == St::StepComplete {
            let reals = &self.all.reals;
            let (s, values) = slot.fmu.get_real(reals);
            self.stats.calls += 1;
            let records = slot.fmu.log.take();
            if s != OK {
                return Err(self.fail(format!(
                    "after {text}: fmi2GetReal of every Real in StepComplete returned {s}: {records:#?}"
                )));
            }
            if let Some((vr, v)) = reals.iter().zip(&values).find(|(_, v)| !v.is_finite()) {
                return Err(self.fail(format!(
                    "{KNOWN_NON_FINITE} after {text}: in StepComplete, Real vr {vr} = {v:?} is \
                     not finite"
                )));
            }
        }
        Ok(())
    }
}

// ----- the watchdog -------------------------------------------------------------------------

/// Aborts the process when one call takes longer than the limit (a hang).
struct Watchdog {
    started: AtomicU64,
    current: Mutex<String>,
    epoch: Instant,
}

impl Watchdog {
    fn start(limit: Duration) -> Arc<Watchdog> {
        let w = Arc::new(Watchdog {
            started: AtomicU64::new(0),
            current: Mutex::new(String::new()),
            epoch: Instant::now(),
        });
        let weak = Arc::downgrade(&w);
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_millis(500));
            let Some(w) = weak.upgrade() else { return };
            let started = Duration::from_millis(w.started.load(Ordering::Relaxed));
            if w.epoch.elapsed().saturating_sub(started) > limit {
                eprintln!(
                    "FUZZ HANG: no call finished for {limit:?}; the current call: {}",
                    w.current.lock().unwrap()
                );
                std::process::abort();
            }
        });
        w
    }

    fn set(&self, text: &str) {
        self.started
            .store(self.epoch.elapsed().as_millis() as u64, Ordering::Relaxed);
        let mut current = self.current.lock().unwrap();
        current.clear();
        current.push_str(text);
    }
}

fn env_u64(name: &str) -> Option<u64> {
    let value = std::env::var(name).ok()?;
    let value = value.trim();
    if let Some(hex) = value.strip_prefix("0x") {
        u64::from_str_radix(hex, 16).ok()
    } else {
        value.parse().ok()
    }
}

/// Random sequences of every `fmi2*` function on `subject`'s library, checking every
/// invariant of the module's documentation after every call (panics at a violation).
pub fn fmi2_random_call_sequences(subject: &Subject) {
    let seed = env_u64("FUZZ_SEED").unwrap_or(0x5EED);
    let seconds = env_u64("FUZZ_SECONDS").unwrap_or(5);
    let only = env_u64("FUZZ_SEQUENCE");
    let keep_going = std::env::var_os("FUZZ_KEEP_GOING").is_some();
    // The non-finite-output bugs are fixed: they fail the run unless FUZZ_LENIENT is set.
    let strict = std::env::var_os("FUZZ_LENIENT").is_none();
    LONG_STEPS.store(
        std::env::var_os("FUZZ_LONG_STEPS").is_some(),
        Ordering::Relaxed,
    );
    let mut known: BTreeMap<String, (u64, String)> = BTreeMap::new();
    let limit = Duration::from_secs(env_u64("FUZZ_CALL_LIMIT").unwrap_or(120));
    let watchdog = Watchdog::start(limit);
    let all = Interface::new(subject);
    let mut stats = Stats {
        sequences: 0,
        calls: 0,
        by_status: [0; 6],
        by_function: BTreeMap::new(),
        slowest: (Duration::ZERO, String::new()),
        steps_ok: 0,
        steps_discarded: 0,
        slowest_call: (Duration::ZERO, String::new()),
        simulated: 0.0,
    };
    let mut violations: BTreeMap<String, (u64, String)> = BTreeMap::new();
    let started = Instant::now();
    let mut sequence = only.unwrap_or(0);
    loop {
        let t0 = Instant::now();
        let mut rng = Rng(seed ^ sequence.wrapping_mul(0xa076_1d64_78bd_642f));
        let calls = 20 + rng.below(300);
        let mut fuzzer = Fuzzer {
            rng,
            all: &all,
            slots: Vec::new(),
            blobs: Vec::new(),
            trace: Vec::new(),
            stats: &mut stats,
            watchdog: &watchdog,
            deadline: if only.is_some() {
                started + Duration::from_secs(86_400)
            } else {
                started + Duration::from_secs(seconds)
            },
        };
        let result = fuzzer.run(calls);
        if only.is_some() {
            // Reproducing one sequence: show what it did.
            for (k, line) in fuzzer.trace.iter().enumerate() {
                eprintln!("  {k:4} {line}");
            }
        }
        drop(fuzzer);
        stats.sequences += 1;
        let took = t0.elapsed();
        if took > stats.slowest.0 {
            stats.slowest = (took, format!("sequence {sequence}"));
        }
        if let Err(v) = result {
            let v = format!("seed {seed:#x}, sequence {sequence}: {v}");
            if !strict && v.contains(KNOWN_NON_FINITE) {
                let key: String = v
                    .split("Real vr ")
                    .nth(1)
                    .and_then(|rest| rest.split(' ').next())
                    .unwrap_or("?")
                    .to_owned();
                known.entry(format!("vr {key}")).or_insert((0, v)).0 += 1;
                sequence += 1;
                if only.is_some() || started.elapsed() >= Duration::from_secs(seconds) {
                    break;
                }
                continue;
            }
            if !keep_going {
                panic!("FUZZ VIOLATION (reproduce with FUZZ_SEED={seed:#x} FUZZ_SEQUENCE={sequence}):\n{v}");
            }
            let key: String = v
                .lines()
                .next()
                .unwrap_or("")
                .split(':')
                .nth(2)
                .unwrap_or("")
                .chars()
                .take(60)
                .collect();
            let entry = violations.entry(key).or_insert((0, v));
            entry.0 += 1;
        }
        sequence += 1;
        if only.is_some() || started.elapsed() >= Duration::from_secs(seconds) {
            break;
        }
    }
    let elapsed = started.elapsed();
    eprintln!(
        "fuzz: seed {seed:#x}: {} sequences, {} calls in {:.1} s ({:.0} calls/s); statuses \
         OK/Warning/Discard/Error/Fatal/Pending = {:?}; slowest {:?} ({})",
        stats.sequences,
        stats.calls,
        elapsed.as_secs_f64(),
        stats.calls as f64 / elapsed.as_secs_f64(),
        stats.by_status,
        stats.slowest.0,
        stats.slowest.1,
    );
    eprintln!(
        "fuzz: fmi2DoStep OK {} (simulated {:.3e} s in all), Discard {}; slowest call {:?}: {}",
        stats.steps_ok,
        stats.simulated,
        stats.steps_discarded,
        stats.slowest_call.0,
        stats.slowest_call.1
    );
    eprintln!("fuzz: calls by function: {:?}", stats.by_function);
    for (key, (count, example)) in &known {
        eprintln!("KNOWN BUG x{count} [non-finite {key}] (first example):\n{example}\n");
    }
    if !violations.is_empty() {
        for (key, (count, example)) in &violations {
            eprintln!("VIOLATION x{count} [{key}]:\n{example}\n");
        }
        panic!("{} distinct fuzz violations", violations.len());
    }
}

// ----- FMI 3.0: the same library through its fmi3* functions ----------------------------------

/// The expected state of an FMI 3.0 Co-Simulation instance (no event mode).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum St3 {
    Instantiated,
    Init,
    Step,
    Discarded,
    Terminated,
    Error,
}

struct Call3 {
    name: String,
    refused: bool,
    status: f3::fmi3Status,
    restored: Option<St3>,
}

/// One FMI 3.0 instance under fuzzing, its expected state and time, and its FMU states.
struct Slot3 {
    fmu: Fmu3,
    st: St3,
    t: f64,
    states: Vec<(f3::fmi3FMUState, St3, f64)>,
}

/// One random fmi3* call on `slot`: its name, whether the state machine refuses it in the
/// expected state (it must then be an fmi3Error), its status and, for fmi3SetFMUState, the
/// expected state it restores.
fn fmi3_call(rng: &mut Rng, all: &Interface, slot: &mut Slot3) -> Call3 {
    use St3::*;
    let f = &slot.fmu;
    let st = slot.st;
    let settable = matches!(st, Instantiated | Init | Step);
    let gettable = !matches!(st, Instantiated);
    // Mostly the call that moves on from the expected state, so that the instance spends its
    // time stepping rather than in Error.
    let pick = match (st, rng.chance(50)) {
        (Instantiated, true) => 5,
        (Init, true) => 6,
        (Step, true) => 7,
        (Error | Discarded | Terminated, true) if rng.chance(50) => 11,
        _ => rng.below(14),
    };
    let (name, refused, status) = match pick {
        0 | 1 => {
            let vr = random_vr(rng, &all.reals, all);
            let value = random_real(rng, vr, all);
            let s = f.set_float64(&[vr], &[value]);
            (format!("fmi3SetFloat64(vr {vr}, {value:e})"), !settable, s)
        }
        2 => {
            let vr = random_vr(rng, &all.integers, all);
            let value = i64::from(random_integer(rng));
            let s = if rng.chance(50) {
                f.set_int64(&[vr], &[value])
            } else {
                f.set_int32(&[vr], &[value as i32])
            };
            (
                format!("fmi3SetInt64/Int32(vr {vr}, {value})"),
                !settable,
                s,
            )
        }
        3 => {
            let vrs: Vec<u32> = (0..1 + rng.below(4))
                .map(|_| random_vr(rng, &all.reals, all))
                .collect();
            let (s, _) = f.get_float64(&vrs);
            (format!("fmi3GetFloat64({vrs:?})"), !gettable, s)
        }
        4 => {
            let vr = random_vr(rng, &all.booleans, all);
            let (s, _) = f.get_boolean(&[vr]);
            (format!("fmi3GetBoolean(vr {vr})"), !gettable, s)
        }
        5 => {
            let start = if rng.chance(90) {
                0.0
            } else {
                random_step(rng)
            };
            let stop = rng
                .chance(20)
                .then(|| start + 10.0 * random_step(rng).abs());
            let tolerance = rng.chance(50).then(|| random_step(rng));
            let s = f.enter_initialization_mode(tolerance, start, stop);
            if s == f3::OK {
                slot.t = start;
            }
            let name = format!("fmi3EnterInitializationMode({tolerance:?}, {start:e}, {stop:?})");
            (name, st != Instantiated, s)
        }
        6 => (
            "fmi3ExitInitializationMode".into(),
            st != Init,
            f.exit_initialization_mode(),
        ),
        7..=9 => {
            // Steps of at most 2 ms: the long ones are the FMI 2.0 fuzz's (the glue's step
            // code is the core's, shared).
            let h = match random_step(rng) {
                h if h.is_finite() && h > 2e-3 => 2e-3,
                h => h,
            };
            let t = if rng.chance(95) { slot.t } else { slot.t + h };
            let step = f.do_step(t, h);
            if matches!(step.status, f3::OK | f3::DISCARD) {
                slot.t = step.last_successful_time;
            }
            (format!("fmi3DoStep({t:e}, {h:e})"), st != Step, step.status)
        }
        10 => (
            "fmi3Terminate".into(),
            !matches!(st, Step | Discarded),
            f.terminate(),
        ),
        11 => {
            let s = f.reset();
            if s == f3::OK {
                slot.t = 0.0;
            }
            ("fmi3Reset".into(), false, s)
        }
        12 => {
            let mut state: f3::fmi3FMUState = std::ptr::null_mut();
            let s = f.get_fmu_state(&mut state);
            if s == f3::OK {
                slot.states.push((state, st, slot.t));
            }
            ("fmi3GetFMUState".into(), false, s)
        }
        _ => match slot.states.len() {
            0 => (
                "fmi3EnterEventMode (no event mode)".into(),
                true,
                f.enter_event_mode(),
            ),
            n => {
                let (state, saved, t) = slot.states[rng.below(n)];
                let s = if rng.chance(50) {
                    f.set_fmu_state(state)
                } else {
                    // Through bytes: serialize, deserialize into a new FMU state, restore it.
                    let bytes = f.serialize(state);
                    let mut copy: f3::fmi3FMUState = std::ptr::null_mut();
                    let s = f.deserialize(&bytes, &mut copy);
                    assert_eq!(s, f3::OK, "{:#?}", f.log.take());
                    slot.states.push((copy, saved, t));
                    f.set_fmu_state(copy)
                };
                if s == f3::OK {
                    slot.t = t;
                }
                let name = format!("fmi3SetFMUState(saved in {saved:?})");
                return Call3 {
                    name,
                    refused: false,
                    status: s,
                    restored: Some(saved),
                };
            }
        },
    };
    Call3 {
        name,
        refused,
        status,
        restored: None,
    }
}

/// The state after a call that returned `status` in `st` (`name` is the call).
fn fmi3_next(st: St3, name: &str, status: f3::fmi3Status, restored: Option<St3>) -> St3 {
    use St3::*;
    match status {
        f3::ERROR => Error,
        f3::DISCARD if name.starts_with("fmi3DoStep") => Discarded,
        f3::OK if name == "fmi3Reset" => Instantiated,
        f3::OK if name.starts_with("fmi3EnterInitializationMode") => Init,
        f3::OK if name == "fmi3ExitInitializationMode" => Step,
        f3::OK if name == "fmi3Terminate" => Terminated,
        f3::OK => restored.unwrap_or(st),
        _ => st,
    }
}

/// Random call sequences of the fmi3* functions on one Co-Simulation instance, with the
/// invariants of [`random_call_sequences_keep_every_invariant`] that FMI 3.0 shares: a valid
/// status and never Fatal; a call the state machine refuses in the expected state is an
/// fmi3Error; an Error or a Discard comes with exactly one message of that status (logging
/// on for discards only), an OK with none; every state the importer saved restores.
/// Random sequences of the `fmi3*` Co-Simulation functions on `subject`'s library, with the
/// invariants FMI 3.0 shares (panics at a violation).
pub fn fmi3_random_call_sequences(subject: &Subject) {
    let seed = env_u64("FUZZ_SEED").unwrap_or(0x5EED) ^ 0x0F3;
    let seconds = env_u64("FUZZ_SECONDS").unwrap_or(5);
    let all = Interface::new(subject);
    let api = subject.library.api3();
    let watchdog = Watchdog::start(Duration::from_secs(
        env_u64("FUZZ_CALL_LIMIT").unwrap_or(120),
    ));
    let started = Instant::now();
    let (mut sequences, mut calls) = (0u64, 0u64);
    let mut by_status = [0u64; 5];
    while started.elapsed() < Duration::from_secs(seconds) {
        let mut rng = Rng(seed ^ sequences.wrapping_mul(0xa076_1d64_78bd_642f));
        let fmu = Fmu3::co_simulation(api, subject.library.guid, false, false, false);
        assert_eq!(fmu.set_debug_logging(true, &["logStatusDiscard"]), f3::OK);
        let mut slot = Slot3 {
            fmu,
            st: St3::Instantiated,
            t: 0.0,
            states: Vec::new(),
        };
        let mut trace = Vec::new();
        for _ in 0..20 + rng.below(200) {
            if started.elapsed() >= Duration::from_secs(seconds) {
                break;
            }
            let before = slot.st;
            watchdog.set(&format!(
                "fmi3, sequence {sequences}, after {:?}",
                trace.last()
            ));
            let Call3 {
                name,
                refused,
                status,
                restored,
            } = fmi3_call(&mut rng, &all, &mut slot);
            trace.push(format!("{before:?}: {name} -> {status}"));
            let context = || {
                format!(
                    "seed {seed:#x}, sequence {sequences}:\n  {}",
                    trace.join("\n  ")
                )
            };
            calls += 1;
            assert!(
                status <= f3::ERROR,
                "status {status} (Fatal?): {}",
                context()
            );
            by_status[status as usize] += 1;
            if refused {
                assert_eq!(
                    status,
                    f3::ERROR,
                    "an illegal call was not refused: {}",
                    context()
                );
            }
            let records = slot.fmu.log.take();
            match status {
                f3::OK => assert!(records.is_empty(), "{records:#?}: {}", context()),
                f3::ERROR | f3::DISCARD => {
                    assert_eq!(records.len(), 1, "{records:#?}: {}", context());
                    assert_eq!(records[0].status, status, "{records:#?}: {}", context());
                }
                _ => assert!(records.len() <= 1, "{records:#?}: {}", context()),
            }
            slot.st = fmi3_next(before, &name, status, restored);
        }
        sequences += 1;
    }
    eprintln!(
        "fuzz fmi3: seed {seed:#x}: {sequences} sequences, {calls} calls; statuses \
         OK/Warning/Discard/Error/Fatal = {by_status:?}"
    );
}
