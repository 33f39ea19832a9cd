//! Benchmark of the Lyapunov exponents (issue 14, docs/lyapunov.md): what the variational
//! equations cost per forcing period against a plain run and the two-trajectory estimate, and
//! what each estimate gives on the validation cases.
//!
//! - `cost`: per forcing period, single thread, after a 500-period transient, over 200
//!   periods, the least of 3 runs: a plain run (the section's sampling), the two-trajectory
//!   estimate (a reference and a twin, restarted every period) and the variational spectrum;
//!   with the right-hand-side evaluations of the rotor per period (the variational one makes
//!   2d + 1 of them per evaluation of its augmented system: the central differences of J);
//!   also a compliant mount (d = 8) and docs/figures.md's reading of Fig. 7 (Hertz,
//!   α = 0.08 s/m, 0.75 c, rtol 1e-10, after 1000 periods).
//! - `estimates`: the largest exponent by both estimates (200 and 1000 periods, the
//!   classifier's rtol 1e-8 and separation 1e-6) on the cases with a known answer: the linear
//!   response (−ζω_n T), periodic orbits (their period map by finite differences of the flow,
//!   `period_map_exponents`, runs at rtol 1e-12), a torus (0), and the chaotic cases. The
//!   torus and the Hertz α = 0.2 orbit coexist with other attractors and start from stored
//!   states on them (as in the tests); the rest from rest after 500 periods.
//! - `grazing`: the band where the misaligned linear orbit first touches the race
//!   (η = 0.8140 … 0.8185): the smallest impact speed |δ'| of the 100 sampled periods and the
//!   largest exponent by both estimates.
//!   At its weakest-chaos point (η = 0.8185) also 1000 periods, and the two-trajectory estimate
//!   at separations 1e-5 … 1e-8, at rtol 1e-8 and continued at rtol 1e-11.
//! - `torus`: the torus at η = 1.0318: the two-trajectory estimate at separations 1e-5 … 1e-8,
//!   at rtol 1e-8 and continued at rtol 1e-11, against the variational one; and the attractor
//!   reached from rest at rtol 1e-10.
//! - `windows`: twenty windows of 200 periods of the chaotic orbit at η = 1.28, both estimates
//!   from each window's start, and the 0–1 test of the window.
//! - `grid`: the misaligned linear bifurcation grid of docs/figures.md (paper's protocol,
//!   131 points, 100 sampled periods) classified with each estimate: the points whose labels
//!   differ, and the wall time of each on one thread.
//!
//! Run: `cargo bench -p rotor_studies --bench lyapunov` (everything), or with `-- cost`,
//! `-- estimates`, `-- grazing`, `-- torus`, `-- windows`, `-- grid` for one part.

use std::time::Instant;

use rotor_aux_bearing::model::{ContactEventKind, Mount, RaceModel, State};
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::SolverSettings;
use rotor_studies::analysis::classify::{largest_lyapunov, ClassifySettings, LyapunovMethod};
use rotor_studies::analysis::lyapunov::{
    lyapunov_spectrum, period_map_exponents, tangent_states, SpectrumSettings,
};
use rotor_studies::analysis::section::{sample, settle};
use rotor_studies::analysis::setup::Case;
use rotor_studies::analysis::sweep::{grid, run_sweep, Direction, Protocol, SweepSpec};

#[path = "../tests/support/cases.rs"]
mod cases;
use cases::misaligned;

fn hertz(eta: f64, alpha: f64) -> Case {
    let mut case = Case::default();
    case.params.misalignment = [0.8 * case.params.clearance, 0.0];
    case.params.hunt_crossley_alpha = alpha;
    case.set_eta(eta);
    case
}

#[path = "../tests/support/attractors.rs"]
mod attractors;
use attractors::{HERTZ_P2, TORUS};

/// `case` from the stored state `y`, after 40 periods.
fn from_state(case: &Case, y: State) -> Simulation {
    let mut sim = Simulation::new(case.params, case.inputs, case.settings, 0.0, y).unwrap();
    settle(&mut sim, 40).unwrap();
    sim
}

fn settled(case: &Case) -> Simulation {
    let mut sim = case.start().unwrap();
    settle(&mut sim, 500).unwrap();
    sim
}

/// The least wall time of `runs` calls of `f` (s).
fn least(runs: usize, mut f: impl FnMut()) -> f64 {
    (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn cost() {
    let periods = 200;
    println!("cost per forcing period (single thread, {periods} periods after 500, least of 3)");
    println!(
        "{:<46} {:>2} {:>10} {:>10} {:>10} {:>8} {:>8} {:>10} {:>10}",
        "case", "d", "plain µs", "two µs", "var µs", "var/pl", "var/two", "plain rhs", "var rhs"
    );
    let mut race = misaligned(1.28);
    race.params.race_model = RaceModel::Rotating;
    let mut compliant = misaligned(1.28);
    compliant.params.mount = Mount::Compliant;
    // docs/figures.md's reading of Fig. 7: α = 0.08 s/m, 0.75 c, rtol 1e-10, 1000 periods of
    // transient (`rotor-studies poincare --bearing-xs 0.75c --alpha 0.08 --eta 1.28 --rtol
    // 1e-10 --transient 1000`).
    let mut fig7 = hertz(1.28, 0.08);
    fig7.params.misalignment = [0.75 * fig7.params.clearance, 0.0];
    fig7.settings.rtol = 1e-10;
    let cases = [
        (
            "linear response η = 0.55 (no contact)",
            {
                let mut c = Case::default();
                c.set_eta(0.55);
                c
            },
            500,
        ),
        (
            "misaligned linear η = 1.28 (chaotic)",
            misaligned(1.28),
            500,
        ),
        ("misaligned linear η = 1.15 (P2)", misaligned(1.15), 500),
        ("misaligned Hertz η = 1.28 (P1)", hertz(1.28, 5.0), 500),
        ("misaligned linear η = 1.28, rotating race", race, 500),
        (
            "misaligned linear η = 1.28, compliant mount",
            compliant,
            500,
        ),
        ("Fig. 7 reading: Hertz α 0.08, 0.75 c (chaos)", fig7, 1000),
    ];
    let mut results = Vec::new();
    for (label, case, transient) in cases {
        let mut sim = case.start().unwrap();
        settle(&mut sim, transient).unwrap();
        let d = tangent_states(&sim).len();
        let mut plain_rhs = 0;
        let plain = least(3, || {
            let mut s = sim;
            let before = s.stats().rhs_evaluations;
            sample(&mut s, periods).unwrap();
            plain_rhs = s.stats().rhs_evaluations - before;
        });
        let two = least(3, || {
            largest_lyapunov(&sim, case.settings, periods, 1e-6).unwrap();
        });
        let mut var_rhs = 0;
        let var = least(3, || {
            let s =
                lyapunov_spectrum(&sim, case.settings, &SpectrumSettings::new(periods)).unwrap();
            var_rhs = s.rotor_rhs_evaluations;
        });
        let per = |t: f64| t / periods as f64 * 1e6;
        println!(
            "{label:<46} {d:>2} {:>10.1} {:>10.1} {:>10.1} {:>8.2} {:>8.2} {:>10.0} {:>10.0}",
            per(plain),
            per(two),
            per(var),
            var / plain,
            var / two,
            plain_rhs as f64 / periods as f64,
            var_rhs as f64 / periods as f64
        );
        if label.contains("chao") {
            results.push((label, per(var), var / plain, var / two));
        }
    }
    for (label, var, plain, two) in results {
        println!(
            "RESULT variational spectrum, {label}: {var:.1} µs per forcing period, {plain:.2}× a plain period, {two:.2}× the two-trajectory estimate"
        );
    }
}

fn estimates() {
    println!("largest exponent per forcing period: reference, variational, two-trajectory (rtol 1e-8, separation 1e-6)");
    let tight = SolverSettings {
        rtol: 1e-12,
        ..SolverSettings::default()
    };
    let mut linear = Case::default();
    linear.set_eta(0.55);
    let p = linear.params;
    let known = -p.damping_ratio() * p.natural_frequency() * linear.forcing_period();
    // (label, case, reference: Some(period n of the orbit) or a value)
    enum Reference {
        Value(f64),
        Orbit(usize),
        None,
    }
    let cases = [
        (
            "linear response η = 0.55",
            linear,
            Reference::Value(known),
            None,
        ),
        (
            "misaligned linear η = 1.15 (P2)",
            misaligned(1.15),
            Reference::Orbit(2),
            None,
        ),
        (
            "misaligned Hertz α = 5, η = 1.28 (P1)",
            hertz(1.28, 5.0),
            Reference::Orbit(1),
            None,
        ),
        (
            "misaligned Hertz α = 0.2, η = 1.28 (P2)",
            hertz(1.28, 0.2),
            Reference::Orbit(2),
            Some(HERTZ_P2),
        ),
        (
            "misaligned linear η = 1.0318 (torus)",
            misaligned(1.0318),
            Reference::Value(0.0),
            Some(TORUS),
        ),
        (
            "misaligned linear η = 1.28 (chaotic)",
            misaligned(1.28),
            Reference::None,
            None,
        ),
        (
            "misaligned linear η = 1.30 (chaotic)",
            misaligned(1.30),
            Reference::None,
            None,
        ),
        (
            "misaligned Hertz α = 0, η = 1.28",
            hertz(1.28, 0.0),
            Reference::None,
            None,
        ),
    ];
    println!(
        "{:<42} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "case", "reference", "var 200", "two 200", "var 1000", "two 1000"
    );
    for (label, case, reference, start) in cases {
        let sim = start.map_or_else(|| settled(&case), |y| from_state(&case, y));
        let reference = match reference {
            Reference::Value(v) => format!("{v:.5}"),
            Reference::Orbit(n) => {
                let mut orbit = Simulation::new(
                    *sim.params(),
                    *sim.inputs(),
                    tight,
                    sim.time(),
                    *sim.state(),
                )
                .unwrap();
                settle(&mut orbit, 20 * n).unwrap();
                format!("{:.5}", period_map_exponents(&orbit, tight, n, 3e-5)[0])
            }
            Reference::None => "—".into(),
        };
        let var = |n| {
            lyapunov_spectrum(&sim, case.settings, &SpectrumSettings::new(n))
                .unwrap()
                .largest()
        };
        let two = |n| largest_lyapunov(&sim, case.settings, n, 1e-6).unwrap();
        println!(
            "{label:<42} {reference:>10} {:>10.5} {:>10.5} {:>10.5} {:>10.5}",
            var(200),
            two(200),
            var(1000),
            two(1000)
        );
    }
}

fn grazing() {
    println!("near grazing: misaligned linear, 100 periods after 500 (impact speed in c ω_n)");
    println!(
        "{:>8} {:>7} {:>12} {:>10} {:>10}",
        "η", "onsets", "min |δ'|", "var", "two"
    );
    for k in 0..10 {
        let case = misaligned(0.814 + 0.0005 * k as f64);
        let sim = settled(&case);
        let p = case.params;
        let mut probe = sim;
        let seen = probe.system().event_total;
        let (mut onsets, mut slowest) = (0, f64::INFINITY);
        let mut last = seen;
        for j in 1..=100 {
            probe
                .advance_to(sim.time() + j as f64 * case.forcing_period())
                .unwrap();
            for e in probe.system().events_since(last) {
                if e.kind == ContactEventKind::Onset {
                    onsets += 1;
                    slowest = slowest.min(e.penetration_rate.abs());
                }
            }
            last = probe.system().event_total;
        }
        let var = lyapunov_spectrum(&sim, case.settings, &SpectrumSettings::new(100))
            .unwrap()
            .largest();
        let two = largest_lyapunov(&sim, case.settings, 100, 1e-6).unwrap();
        println!(
            "{:>8.4} {onsets:>7} {:>12.2e} {var:>10.4} {two:>10.4}",
            case.eta(),
            slowest / (p.clearance * p.natural_frequency())
        );
        if k == 9 {
            separations("  η = 0.8185", &sim, 1000);
        }
    }
}

/// The two-trajectory estimate over `periods` at separations 1e-5 … 1e-8 from `sim` at the
/// classifier's rtol 1e-8 and continued at rtol 1e-11, with the variational one at each.
fn separations(label: &str, sim: &Simulation, periods: usize) {
    for rtol in [SolverSettings::default().rtol, 1e-11] {
        let settings = SolverSettings {
            rtol,
            ..SolverSettings::default()
        };
        let start = Simulation::new(
            *sim.params(),
            *sim.inputs(),
            settings,
            sim.time(),
            *sim.state(),
        )
        .unwrap();
        let var = lyapunov_spectrum(&start, settings, &SpectrumSettings::new(periods))
            .unwrap()
            .largest();
        let two: Vec<String> = [1e-5, 1e-6, 1e-7, 1e-8]
            .iter()
            .map(|&d| {
                format!(
                    "{:.4}",
                    largest_lyapunov(&start, settings, periods, d).unwrap()
                )
            })
            .collect();
        println!(
            "{label}, {periods} periods at rtol {rtol:e}: variational {var:.4}; two-trajectory at separations 1e-5, 1e-6, 1e-7, 1e-8: {}",
            two.join(", ")
        );
    }
}

fn torus() {
    let case = misaligned(1.0318);
    let sim = from_state(&case, TORUS);
    separations("torus η = 1.0318", &sim, 1000);
    let mut fine = case;
    fine.settings.rtol = 1e-10;
    let from_rest = settled(&fine);
    let s = lyapunov_spectrum(&from_rest, fine.settings, &SpectrumSettings::new(1000)).unwrap();
    let section = sample(&mut from_rest.clone(), 1000).unwrap();
    let k = rotor_studies::analysis::classify::zero_one_test(
        &section.points.iter().map(|p| p.x).collect::<Vec<_>>(),
    );
    println!(
        "η = 1.0318 from rest at rtol 1e-10 (500 periods): variational λ = {:.4} over 1000 periods, K = {k:.3}",
        s.largest()
    );
}

fn windows() {
    let case = misaligned(1.28);
    let mut sim = settled(&case);
    println!("η = 1.28, windows of 200 periods from the plain run's state at each start");
    for w in 0..20 {
        let var = lyapunov_spectrum(&sim, case.settings, &SpectrumSettings::new(200)).unwrap();
        let two = largest_lyapunov(&sim, case.settings, 200, 1e-6).unwrap();
        let section = sample(&mut sim, 200).unwrap();
        let k = rotor_studies::analysis::classify::zero_one_test(
            &section.points.iter().map(|p| p.x).collect::<Vec<_>>(),
        );
        println!(
            "  window {w:>2} (periods {:>4}–{:>4}): variational {:.4} (spectrum {:.3?}), two-trajectory {two:.4}, K {k:.3}",
            w * 200,
            (w + 1) * 200,
            var.largest(),
            var.exponents,
        );
    }
}

fn grid_labels() {
    let mut results = Vec::new();
    for method in [LyapunovMethod::Variational, LyapunovMethod::TwoTrajectory] {
        let spec = SweepSpec {
            case: misaligned(1.0),
            parameter: "eta".into(),
            values: grid(0.55, 1.5, 0.0073),
            transient: 500,
            sampled: 100,
            classify: ClassifySettings {
                lyapunov_method: method,
                ..ClassifySettings::default()
            },
            branches: vec![(Protocol::SameInitial, Direction::Up)],
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let t = Instant::now();
        let mut points = pool.install(|| run_sweep(&spec, &Default::default(), |_| {}));
        let wall = t.elapsed().as_secs_f64();
        points.sort_by_key(|p| p.index);
        println!(
            "misaligned linear grid, paper's protocol, {}: {} points in {wall:.2} s (1 thread)",
            method.label(),
            points.len()
        );
        results.push(points);
    }
    println!("points whose label differs (η: variational λ, label | two-trajectory λ, label | K)");
    let mut differ = 0;
    for (a, b) in results[0].iter().zip(&results[1]) {
        let (ca, cb) = (&a.classification, &b.classification);
        if ca.motion != cb.motion {
            differ += 1;
            println!(
                "  {:.4}: {:>8.4} {:<15} | {:>8.4} {:<15} | {:.3}",
                a.eta,
                ca.lyapunov,
                ca.motion.label(),
                cb.lyapunov,
                cb.motion.label(),
                ca.k01
            );
        }
    }
    println!(
        "RESULT {differ} of {} grid points labelled differently",
        results[0].len()
    );
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let all = args.is_empty();
    let wants = |name: &str| all || args.iter().any(|a| a == name);
    let benches: [(&str, fn()); 6] = [
        ("cost", cost),
        ("estimates", estimates),
        ("grazing", grazing),
        ("torus", torus),
        ("windows", windows),
        ("grid", grid_labels),
    ];
    for (name, bench) in benches {
        if wants(name) {
            bench();
        }
    }
}
