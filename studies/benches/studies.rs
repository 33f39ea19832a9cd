//! Benchmark of the studies (issue 5): the paper's full bifurcation grid, η = 0.55 … 1.5 in
//! steps of 0.0073 (131 points), 500 transient and 100 sampled forcing periods per point,
//! default parameters (Hertz contact, docs/model.md §3), from rest; both protocols together (every
//! point from the same state, and continuation up and down: 393 points).
//!
//! Timed on rayon pools of 1 and 2 threads (and on every core if there are more), with the
//! speed-up from 1 to 2 threads and the parallel efficiency (speed-up / 2), against the goal of
//! issue 13: the paper's grid in at most 1.5 s on 2 threads. `run_sweep` spreads its points
//! over the threads of the pool it is called in (`rayon::scope`), so each pool's `install`
//! runs the whole grid on that pool.
//!
//! Also printed, to show where the time goes: each protocol alone, the cost of one point
//! by kind of motion (single thread), and the same grid for the misaligned case of
//! docs/figures.md (bearing.xs = 0.8 c, linear kc = 1e8), whose chaotic points also run the
//! Lyapunov twin.
//!
//! And the drop study's cost per drop (issue 12, docs/touchdown.md section 5): the median
//! wall time of one drop (single thread) of the default drop (η = 1.5, 1 s after the failure,
//! 64 samples per forcing period) on the fixed and the rotating race and in backward whirl,
//! in speed mode and in torque mode (the drive off with the AMB), and of the μ sweep of that
//! page on every thread.
//!
//! Run: `cargo bench -p rotor_studies --bench studies` (everything),
//! `cargo bench -p rotor_studies --bench studies -- drop` (the drop cases only) or
//! `cargo bench -p rotor_studies --bench studies -- threads` (the grid on 1 and 2 threads only).

use std::sync::Mutex;
use std::time::Instant;

use std::collections::HashSet;

use rotor_aux_bearing::model::{ContactLaw, FrictionModel, RaceModel};
use rotor_studies::analysis::classify::{ClassifySettings, Motion};
use rotor_studies::analysis::drop::{self, DropSpec};
use rotor_studies::analysis::setup::Case;
use rotor_studies::analysis::sweep::{
    grid, linspace, run_point, run_sweep, Direction, PointResult, Protocol, Start, SweepSpec,
};

const SAME: (Protocol, Direction) = (Protocol::SameInitial, Direction::Up);
const UP: (Protocol, Direction) = (Protocol::Continuation, Direction::Up);
const DOWN: (Protocol, Direction) = (Protocol::Continuation, Direction::Down);

fn spec(case: Case, branches: Vec<(Protocol, Direction)>) -> SweepSpec {
    SweepSpec {
        case,
        parameter: "eta".into(),
        values: grid(0.55, 1.5, 0.0073),
        transient: 500,
        sampled: 100,
        classify: ClassifySettings::default(),
        branches,
    }
}

fn timed(label: &str, s: &SweepSpec) -> f64 {
    timed_with(label, s, |_| {})
}

/// [`timed`], calling `on_point` as each point completes.
fn timed_with(label: &str, s: &SweepSpec, on_point: impl Fn(&PointResult) + Sync) -> f64 {
    let t = Instant::now();
    let points = run_sweep(s, &Default::default(), on_point);
    let wall = t.elapsed().as_secs_f64();
    let count =
        |f: &dyn Fn(Motion) -> bool| points.iter().filter(|p| f(p.classification.motion)).count();
    println!(
        "{label:<44} {:>4} points  {:>7.3} s wall  ({} no-contact P1, {} P1 in contact, {} period-n>1, {} quasi-periodic, {} chaotic)",
        points.len(),
        wall,
        count(&|m| m == Motion::NoContactPeriod1),
        count(&|m| m == Motion::Periodic(1)),
        count(&|m| matches!(m, Motion::Periodic(n) if n > 1)),
        count(&|m| m == Motion::QuasiPeriodic),
        count(&|m| m == Motion::Chaotic),
    );
    wall
}

fn point_cost(label: &str, case: &Case, eta: f64) {
    let mut c = *case;
    c.set_eta(eta);
    let runs = 5;
    let t = Instant::now();
    let mut motion = None;
    for _ in 0..runs {
        let cls =
            run_point(&c, Start::Initial, 500, 100, &ClassifySettings::default()).classification;
        motion = Some(cls.motion);
    }
    let ms = 1e3 * t.elapsed().as_secs_f64() / runs as f64;
    println!(
        "  one point, {label:<30} η = {eta:<5}: {ms:>6.2} ms ({:.1} µs per forcing period), {}",
        1e3 * ms / 600.0,
        motion.map_or("?".into(), |m| m.label())
    );
}

/// The median of `runs` timed drops of `case` (ms), with the drop's figures.
fn drop_cost(label: &str, case: &Case, spec: &DropSpec, runs: usize) -> f64 {
    let mut times = Vec::with_capacity(runs);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let run = drop::run(case, spec).expect("the drop runs");
        times.push(1e3 * t.elapsed().as_secs_f64());
        last = Some(run);
    }
    times.sort_by(f64::total_cmp);
    let median = times[runs / 2];
    let run = last.unwrap();
    let f = run.figures;
    println!(
        "  {label:<52} median {median:>8.2} ms per drop (min {:.2}, max {:.2}; {runs} runs): {} samples, {} contact onsets, {} events, whirl {}, Ω after {:.3} rad/s",
        times[0],
        times[runs - 1],
        run.record.samples.len(),
        f.onsets,
        run.record.events.len(),
        f.whirl_time.map_or("none".into(), |t| format!("from {t:.4} s")),
        f.speed_after
    );
    median
}

/// The drop cases: the default drop (docs/touchdown.md section 5) on both races, a drop
/// into backward whirl, and the page's μ sweep on every thread. Returns the median of the
/// default drop on the rotating race (ms).
fn drops() -> f64 {
    let threads = rayon::current_num_threads();
    let mut case = Case::default();
    case.params.gravity = 9.81;
    case.params.friction_model = FrictionModel::StickSlip;
    case.set_eta(1.5);
    let mut rotating = case;
    rotating.params.race_model = RaceModel::Rotating;
    let mut whirl = case;
    whirl.params.friction_coefficient = 0.3;
    println!("drop study: η = 1.5, AMB off at 0.01 s, 1 s after it, T/64 samples, stick–slip friction (single thread, median of 11)");
    let speed = DropSpec::default();
    let torque = DropSpec {
        drive_mode: drop::DriveMode::Torque,
        ..speed
    };
    drop_cost("default drop, fixed race (μ = 0.015)", &case, &speed, 11);
    let rot = drop_cost(
        "default drop, rotating race (μ = 0.015)",
        &rotating,
        &speed,
        11,
    );
    drop_cost("fixed race, μ = 0.3 (backward whirl)", &whirl, &speed, 5);
    drop_cost("torque mode: default drop, fixed race", &case, &torque, 11);
    drop_cost(
        "torque mode: default drop, rotating race",
        &rotating,
        &torque,
        11,
    );
    drop_cost("torque mode: fixed race, μ = 0.3", &whirl, &torque, 5);
    for (label, c, s) in [
        ("fixed race", case, speed),
        ("rotating race", rotating, speed),
        ("fixed, torque", case, torque),
    ] {
        let values = linspace(0.05, 0.3, 11);
        let t = Instant::now();
        let points = drop::sweep(&c, &s, "contact.mu", &values, &HashSet::new(), |_| {})
            .expect("the sweep runs");
        let wall = t.elapsed().as_secs_f64();
        println!(
            "  μ sweep 0.05 … 0.3 (11 drops), {label:<14} {wall:>7.3} s wall on {threads} threads ({:.1} ms per drop)",
            1e3 * wall / points.len() as f64
        );
    }
    rot
}

/// The goal of issue 13 for the paper's grid, both protocols, on 2 threads (s).
const GRID_GOAL: f64 = 1.5;

/// The paper's grid, both protocols, on rayon pools of 1 and 2 threads (and of every core if
/// there are more than 2): wall times, the speed-up from 1 to 2 threads and the parallel
/// efficiency. On 1 thread the points run one after the other, so the time between two
/// completions is the later point's cost: summed per branch they give the work of each
/// continuation chain and of the same-initial-state points, and with them the least time 2
/// threads can take, the longest chain or half the work, whichever is longer (a chain's points
/// run in order on one thread). Returns the wall times on 1 and on 2 threads (s).
fn thread_scaling(case: Case) -> (f64, f64) {
    let cores = rayon::current_num_threads();
    let load = std::fs::read_to_string("/proc/loadavg")
        .map(|l| {
            let l: Vec<&str> = l.split_whitespace().take(3).collect();
            format!(" (load average before: {})", l.join(" "))
        })
        .unwrap_or_default();
    println!(
        "the paper's grid, Hertz (default), both protocols, on pools of 1 and 2 threads{load}:"
    );
    let s = spec(case, vec![SAME, UP, DOWN]);
    let mut sizes = vec![1, 2];
    if cores > 2 {
        sizes.push(cores);
    }
    let completions = Mutex::new(Vec::new());
    let mut started = Instant::now();
    let walls: Vec<f64> = sizes
        .iter()
        .map(|&n| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .expect("a rayon thread pool");
            let label = format!("  on {n} thread{}", if n == 1 { "" } else { "s" });
            if n == 1 {
                started = Instant::now();
                pool.install(|| {
                    timed_with(&label, &s, |p| {
                        completions
                            .lock()
                            .unwrap()
                            .push(((p.protocol, p.direction), Instant::now()))
                    })
                })
            } else {
                pool.install(|| timed(&label, &s))
            }
        })
        .collect();
    let (one, two) = (walls[0], walls[1]);
    println!(
        "  speed-up from 1 to 2 threads {:.2} x, parallel efficiency {:.0} %",
        one / two,
        100.0 * one / two / 2.0
    );
    let mut work = [0.0; 3];
    let mut previous = started;
    for (branch, at) in completions.into_inner().unwrap() {
        let k = [UP, DOWN, SAME].iter().position(|&b| b == branch).unwrap();
        work[k] += at.duration_since(previous).as_secs_f64();
        previous = at;
    }
    let bound = work[0].max(work[1]).max(work.iter().sum::<f64>() / 2.0);
    println!(
        "  work on 1 thread: continuation up {:.3} s, down {:.3} s, same initial state {:.3} s; 2 threads take at least {bound:.3} s (speed-up at most {:.2} x)",
        work[0],
        work[1],
        work[2],
        one / bound
    );
    (one, two)
}

/// The RESULT line's part on the grid: the 2-thread time against the goal, the speed-up.
fn grid_result(one: f64, two: f64) -> String {
    format!(
        "both protocols on the paper's grid (Hertz, default parameters): {two:.3} s wall on 2 threads (goal ≤ {GRID_GOAL} s, issue 13: {}), {one:.3} s on 1 thread, speed-up {:.2} x (efficiency {:.0} %)",
        if two <= GRID_GOAL { "met" } else { "not met" },
        one / two,
        50.0 * one / two
    )
}

fn main() {
    if std::env::args().skip(1).any(|a| a == "threads") {
        let (one, two) = thread_scaling(Case::default());
        println!("RESULT: {}", grid_result(one, two));
        return;
    }
    if std::env::args().skip(1).any(|a| a == "drop") {
        let ms = drops();
        println!(
            "RESULT: the default drop (rotating race) costs {ms:.2} ms (median, single thread)"
        );
        return;
    }
    let threads = rayon::current_num_threads();
    println!("studies benchmark: η 0.55 … 1.5 step 0.0073 (131 points), 500 transient + 100 sampled periods per point, {threads} threads in the global pool");
    let hertz = Case::default();
    let (one, two) = thread_scaling(hertz);
    println!("each protocol alone, and the misaligned case, on {threads} threads:");
    timed(
        "Hertz (default), same initial state only",
        &spec(hertz, vec![SAME]),
    );
    timed(
        "Hertz (default), continuation up + down",
        &spec(hertz, vec![UP, DOWN]),
    );
    let mut misaligned = Case::default();
    misaligned.params.contact_law = ContactLaw::PiecewiseLinear;
    misaligned.params.linear_stiffness = 1e8;
    misaligned.params.misalignment = [0.8 * misaligned.params.clearance, 0.0];
    timed(
        "misaligned 0.8c, linear 1e8, both protocols",
        &spec(misaligned, vec![SAME, UP, DOWN]),
    );
    println!("where the time goes (single thread, 600 periods per point, 1 stop per period):");
    point_cost("Hertz, no contact", &hertz, 0.7);
    point_cost("Hertz, full annular rub", &hertz, 1.0);
    point_cost("misaligned, period-2 impacts", &misaligned, 1.15);
    point_cost("misaligned, chaotic (+ twin)", &misaligned, 1.30);
    let ms = drops();
    println!(
        "RESULT: {}; the default drop (rotating race) {ms:.2} ms",
        grid_result(one, two)
    );
}
