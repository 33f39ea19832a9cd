//! Native cost of one `fmi2DoStep` through the C ABI of the real cdylib (loaded with `dlopen`
//! from `target/release/deps/`, as `tests/fmi2_abi.rs` does), for the default model at
//! drive.Omega = 857 rad/s released at rotor.x = 0.9 c, over 0.2 s simulated with
//! communication steps of 1e-4 s and 1e-5 s; and the cost of reading the 20 outputs of
//! docs/interface.md (17 Reals in one `fmi2GetReal`, `contact.count`, two Booleans) every step.
//!
//! Run: `cargo bench --bench dostep` (add `-- --runs 11` for more repetitions; at least 5).

use std::hint::black_box;
use std::time::{Duration, Instant};

use fmi_harness::fmi2::*;
use model_description::{BaseType, Causality};
use rotor_aux_bearing::interface::{self, vr};

const SIMULATED: f64 = 0.2;
const CLEARANCE: f64 = 3e-4;

/// The RotorAuxBearing FMU: the cdylib of this package.
const ROTOR: FmuLibrary = FmuLibrary::new("rotor_aux_bearing_fmu", rotor_aux_bearing::GUID);

fn touchdown() -> Fmu {
    let f = ROTOR.instantiate("bench", false);
    assert_eq!(f.set_real(&[vr::DRIVE_OMEGA], &[857.0]), OK);
    assert_eq!(f.set_real(&[vr::ROTOR_X], &[0.9 * CLEARANCE]), OK);
    f.initialize();
    f
}

/// The outputs of docs/interface.md: every output that is not a state (states are outputs with
/// `initial="exact"` and a start value).
struct Outputs {
    reals: Vec<u32>,
    integers: Vec<u32>,
    booleans: Vec<u32>,
}

impl Outputs {
    fn new() -> Self {
        let pick = |f: fn(&BaseType) -> bool| -> Vec<u32> {
            interface::VARIABLES
                .iter()
                .filter(|v| v.causality == Causality::Output && v.start.is_none())
                .filter(|v| f(&v.base_type))
                .map(|v| v.value_reference)
                .collect()
        };
        let o = Outputs {
            reals: pick(|t| matches!(t, BaseType::Real)),
            integers: pick(|t| matches!(t, BaseType::Integer | BaseType::Enumeration(_))),
            booleans: pick(|t| matches!(t, BaseType::Boolean)),
        };
        assert_eq!(o.reals.len() + o.integers.len() + o.booleans.len(), 20);
        o
    }

    /// One read of every output, straight through the C function pointers.
    fn read(&self, f: &Fmu, reals: &mut [f64], ints: &mut [i32], bools: &mut [i32]) {
        let api = f.api;
        unsafe {
            let s1 = (api.get_real.unwrap())(
                f.c,
                self.reals.as_ptr(),
                self.reals.len(),
                reals.as_mut_ptr(),
            );
            let s2 = (api.get_integer.unwrap())(
                f.c,
                self.integers.as_ptr(),
                self.integers.len(),
                ints.as_mut_ptr(),
            );
            let s3 = (api.get_boolean.unwrap())(
                f.c,
                self.booleans.as_ptr(),
                self.booleans.len(),
                bools.as_mut_ptr(),
            );
            assert_eq!((s1, s2, s3), (OK, OK, OK));
        }
    }
}

/// One run over `SIMULATED` seconds in steps of `h`; with `outputs`, all outputs are read
/// after every step. Returns the wall time of the stepping loop and the contact count.
fn run(h: f64, outputs: Option<&Outputs>) -> (Duration, i32) {
    let f = touchdown();
    let n = (SIMULATED / h).round() as usize;
    let do_step = f.api.do_step.unwrap();
    let (mut reals, mut ints, mut bools) = (vec![0.0; 17], vec![0; 1], vec![0; 2]);
    let mut t = 0.0;
    let start = Instant::now();
    for _ in 0..n {
        let status = unsafe { do_step(f.c, t, h, fmi2True as fmi2Boolean) };
        assert_eq!(status, OK);
        if let Some(o) = outputs {
            o.read(&f, &mut reals, &mut ints, &mut bools);
            black_box((&reals, &ints, &bools));
        }
        t += h;
    }
    let elapsed = start.elapsed();
    (elapsed, f.integer(vr::CONTACT_COUNT))
}

/// The cost of one read of all outputs at a fixed point (µs), median of `runs`.
fn read_cost(outputs: &Outputs, runs: usize) -> f64 {
    let f = touchdown();
    assert_eq!(f.do_step(0.0, 1e-3), OK);
    let (mut reals, mut ints, mut bools) = (vec![0.0; 17], vec![0; 1], vec![0; 2]);
    let reps = 20_000;
    median(
        (0..runs)
            .map(|_| {
                let start = Instant::now();
                for _ in 0..reps {
                    outputs.read(&f, &mut reals, &mut ints, &mut bools);
                    black_box((&reals, &ints, &bools));
                }
                start.elapsed().as_secs_f64() * 1e6 / reps as f64
            })
            .collect(),
    )
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let mut runs = 7;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        if arg == "--runs" {
            runs = args.next().and_then(|v| v.parse().ok()).expect("--runs N");
        }
    }
    let runs = runs.max(5);
    let outputs = Outputs::new();
    println!(
        "fmi2DoStep through the C ABI of {} ({} runs, median)",
        ROTOR.api().path.display(),
        runs
    );
    println!("default model, drive.Omega = 857 rad/s, rotor.x(0) = 0.9 c, {SIMULATED} s simulated");
    println!();
    println!(
        "{:>8} {:>7} {:>9} {:>13} {:>14} {:>16} {:>13}",
        "h [s]", "steps", "contacts", "µs/doStep", "wall [ms]", "µs/(step+get)", "wall+get [ms]"
    );
    for h in [1e-4, 1e-5] {
        let n = (SIMULATED / h).round() as usize;
        run(h, None); // warm-up
        let mut contacts = 0;
        let mut plain = Vec::new();
        let mut with_outputs = Vec::new();
        for _ in 0..runs {
            let (d, c) = run(h, None);
            contacts = c;
            plain.push(d.as_secs_f64());
            with_outputs.push(run(h, Some(&outputs)).0.as_secs_f64());
        }
        let (p, w) = (median(plain), median(with_outputs));
        println!(
            "{:>8.0e} {:>7} {:>9} {:>13.3} {:>14.3} {:>16.3} {:>13.3}",
            h,
            n,
            contacts,
            p * 1e6 / n as f64,
            p * 1e3,
            w * 1e6 / n as f64,
            w * 1e3
        );
    }
    println!();
    println!(
        "reading the 20 outputs (fmi2GetReal of 17 + fmi2GetInteger of 1 + fmi2GetBoolean of 2): {:.3} µs per step",
        read_cost(&outputs, runs)
    );
}
