//! Real-time figures of the RotorTwoBearings library for controller-in-the-loop
//! (docs/two-planes.md, section 10 "Cost"): the distribution of the wall time of one `fmi2DoStep`
//! at h = 1e-4 s through the C ABI of the real cdylib (loaded with `dlopen`, as an importer
//! does), over two-plane drops with contacts in both bearings. The goal: 99.9 % of the steps
//! within 25 µs, a quarter of a 10 kHz frame (that a step allocates nothing is
//! tests/no_alloc.rs).
//!
//! Each step is timed alone (`fmi_harness::timing::time_steps`, the runs repeated by
//! `fmi_harness::timing::repeat`; the contact counters are read
//! after it, untimed, to see whether it held an onset). Each case runs `--runs` times (default
//! 7, a fresh instance each time); the table gives the median over the runs of each run's
//! median, 99 %, 99.9 % and largest step, and 'own max': for every step the smallest time over
//! the runs (the same step is the same computation in every run, so the minimum is its cost
//! without interruptions by a shared machine), the largest of those. When the planar
//! library (fmu/rotor_aux_bearing) is in the same target directory, its drop is timed the same
//! way for comparison.
//!
//! Run: `cargo bench -p rotor_two_bearings_fmu --bench realtime` (`-- --runs 11`,
//! `-- --seconds 2`).

use fmi_harness::fmi2::*;
use fmi_harness::timing::{repeat, time_steps, BenchArgs};
use rotor_two_bearings::interface::vr;

const H: f64 = 1e-4;
const CLEARANCE: f64 = 3e-4;

/// The RotorTwoBearings FMU: the cdylib of this package.
const ROTOR: FmuLibrary = FmuLibrary::new("rotor_two_bearings_fmu", rotor_two_bearings::GUID);

/// The planar FMU (fmu/rotor_aux_bearing), when it is in the same target directory.
const PLANAR: FmuLibrary = FmuLibrary::new("rotor_aux_bearing_fmu", rotor_aux_bearing::GUID);

/// One case: a fresh, initialized instance and the Integer outputs counting its contacts.
struct Case {
    name: &'static str,
    make: fn() -> Fmu,
    counters: &'static [u32],
}

/// Ω = 857 rad/s, gravity on, both AMBs off from the start, from the centre: the rotor falls
/// onto both bearings and bounces (the regularised friction, fixed races).
fn two_plane_drop() -> Fmu {
    let f = ROTOR.instantiate("realtime", false);
    assert_eq!(f.set_real(&[vr::GRAVITY], &[9.81]), OK);
    let ambs = [vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE];
    assert_eq!(f.set_boolean(&ambs, &[false, false]), OK);
    f.initialize();
    f
}

/// Ω = 857 rad/s, both AMBs on, the axis released at x = 0.9 c: the suites' touchdown.
fn two_plane_touchdown() -> Fmu {
    let f = ROTOR.instantiate("realtime", false);
    assert_eq!(f.set_real(&[vr::ROTOR_X], &[0.9 * CLEARANCE]), OK);
    f.initialize();
    f
}

/// The planar FMU's drop of the same kind: gravity on, the AMB off, the regularised friction.
fn planar_drop() -> Fmu {
    use rotor_aux_bearing::interface::{friction_model, vr as planar};
    let f = PLANAR.instantiate("realtime", false);
    assert_eq!(f.set_real(&[planar::GRAVITY], &[9.81]), OK);
    assert_eq!(f.set_boolean(&[planar::AMB_ACTIVE], &[false]), OK);
    let friction = [planar::CONTACT_FRICTION_MODEL];
    assert_eq!(f.set_integer(&friction, &[friction_model::REGULARISED]), OK);
    f.initialize();
    f
}

/// One run of `n` steps: each step's time (s), whether it held an onset, the onsets.
fn run(case: &Case, n: usize) -> (Vec<f64>, Vec<bool>, i32) {
    let f = (case.make)();
    let mut seen = 0;
    let (times, events) = time_steps(&f, H, n, |f| {
        let now: i32 = case.counters.iter().map(|&c| f.integer(c)).sum();
        let changed = now != seen;
        seen = now;
        changed
    });
    (times, events, seen)
}

fn main() {
    let BenchArgs { runs, seconds } = BenchArgs::from_env();
    let mut cases = vec![
        Case {
            name: "two-plane drop, AMBs off, g 9.81",
            make: two_plane_drop,
            counters: &[vr::BEARING_A_COUNT, vr::BEARING_B_COUNT],
        },
        Case {
            name: "two-plane touchdown, AMBs on",
            make: two_plane_touchdown,
            counters: &[vr::BEARING_A_COUNT, vr::BEARING_B_COUNT],
        },
    ];
    match PLANAR.path() {
        Ok(path) if path.is_file() => cases.push(Case {
            name: "planar drop, AMB off, g 9.81",
            make: planar_drop,
            counters: &[rotor_aux_bearing::interface::vr::CONTACT_COUNT],
        }),
        _ => println!("(the planar library is not in this target directory: no planar row)"),
    }
    println!(
        "fmi2DoStep wall time through the C ABI of {}",
        ROTOR.api().path.display()
    );
    println!(
        "drive.Omega = 857 rad/s, h = {H} s, {seconds} s simulated, logging off; {runs} runs: the \
         median over the runs of each statistic (µs); 'own max' = the largest over the steps of \
         each step's smallest time over the runs; 'onset' = it held a contact onset"
    );
    println!();
    println!(
        "{:<34} {:>6} {:>7} {:>7} {:>7} {:>8} {:>9} {:>8} {:>10} {:>5} {:>8}",
        "case",
        "steps",
        "onsets",
        "median",
        "99 %",
        "99.9 %",
        "largest",
        "own max",
        "at t [s]",
        "onset",
        "<=25 µs"
    );
    let n = (seconds / H).round() as usize;
    for case in &cases {
        let rep = repeat(runs, n, |n| run(case, n));
        let column = |k: usize| rep.column(k) * 1e6;
        let (worst, worst_time) = rep.worst();
        println!(
            "{:<34} {:>6} {:>7} {:>7.2} {:>7.2} {:>8.2} {:>9.2} {:>8.2} {:>10.4} {:>5} {:>7.3}%",
            case.name,
            n,
            rep.last,
            column(0),
            column(1),
            column(2),
            column(3),
            worst_time * 1e6,
            (worst + 1) as f64 * H,
            if rep.events[worst] { "yes" } else { "no" },
            100.0 * rep.share_within(25e-6),
        );
    }
    println!();
    println!(
        "'<=25 µs': the share of the steps within 25 µs (median over the runs). The machine may \
         be shared: the 99.9 % and largest columns include preemption, 'own max' does not."
    );
}
