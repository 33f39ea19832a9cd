//! Benchmark of the physics core (issue: physics core; issue 11: the rotating race).
//!
//! For the default Hertz model at η = 1.0 and η = 1.28 and for linear kc = 1e8 at η = 1.28,
//! from x = 0.9 c at rest, over 200 forcing periods with communication steps of T/64 and
//! rtol 1e-8: wall time (median of the runs), right-hand-side evaluations, accepted and
//! rejected steps, events, the cost of one right-hand side, and the share of the time not
//! spent in it (integrator overhead); each case with DOPRI5 and DOP853 (issue 13) side by
//! side, with the error against a reference run (DOP853, rtol 1e-12): the largest distance of
//! the rotor's centre from the reference's over the communication points, over c.
//!
//! The race (docs/model.md 8.1, 8.2): the same η = 1 rub (AMB on) and a drop (AMB off,
//! g = 9.81, docs/touchdown.md), both from x = 0.9 c at rest, each with the fixed race and
//! the rotating race under both friction laws, with both methods: the wall time per forcing
//! period and its ratio to the fixed race with DOPRI5 of the same run.
//!
//! How the cost grows (issue 13): the Hertz η = 1 case with both methods over 50, 100, 200,
//! 400 and 800 forcing periods (T/64, rtol 1e-8): wall time per forcing period (median),
//! right-hand-side evaluations and accepted steps per period, the ratio of the time per period
//! to the 50-period run's, which a cost that does not grow with the length of the run keeps
//! near 1, and the marginal time and evaluations per period of the periods each length adds to
//! the previous one; a RESULT line gives the largest and the smallest ratio.
//!
//! Two planes (docs/two-planes.md, section 9 "Cost"): the η = 1 rub (AMB on) and the drop (AMB
//! off, g = 9.81), both from x = 0.9 c at rest with the fixed race and the regularised
//! friction, on the planar model and on the symmetric two-plane rotor of the row-22 reduction
//! (each AMB k/2, d/2, each bearing kH/2, kc/2: the same motion with twice the bearings), with
//! both methods: the wall time per forcing period (median), the integrator's work, the cost of
//! one right-hand side, and the ratio two-plane / planar (median of the per-repetition
//! ratios; the goal is at most 2). A line per case splits the ratio into the ratio of
//! right-hand-side evaluations, of their cost, and the rest (integrator, events).
//!
//! Run: `cargo bench --bench solver` (add `-- --runs 21` for more repetitions;
//! `-- --growth-only` for the cost-growth table alone, `-- --two-planes-only` for the
//! two-plane table alone, `--skip-methods`, `--skip-race`, `--skip-two-planes`,
//! `--skip-growth` to leave a section out).

use std::hint::black_box;
use std::time::Instant;

use rotor_aux_bearing::model::system::{state, EVENT_LOG_LEN};
use rotor_aux_bearing::model::{
    BearingParameters, ContactEventKind, ContactLaw, FrictionModel, Inputs, Parameters, RaceModel,
    Ramp, RotorSystem, State,
};
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::{HybridSystem, Method, SolverSettings, SolverStats};
use rotor_two_bearings::state as two_plane_state;
use rotor_two_bearings::{SpeedRamp, TwoBearingSystem};

const PERIODS: usize = 200;
const STEPS_PER_PERIOD: usize = 64;

struct Case {
    name: &'static str,
    params: Parameters,
    eta: f64,
    amb_active: bool,
    method: Method,
    rtol: f64,
}

fn start(case: &Case) -> Simulation {
    let (params, eta, amb_active) = (&case.params, case.eta, case.amb_active);
    let mut y0 = [0.0; state::COUNT];
    y0[state::X] = 0.9 * params.clearance;
    let inputs = Inputs {
        drive_speed: Ramp::constant(params.drive_speed_for(eta)),
        amb_active,
        ..Inputs::default()
    };
    let settings = SolverSettings {
        rtol: case.rtol,
        method: case.method,
        ..SolverSettings::default()
    };
    Simulation::new(*params, inputs, settings, 0.0, y0).expect("valid benchmark set-up")
}

/// The communication step of the case: T/[`STEPS_PER_PERIOD`] (s).
fn comm_step(case: &Case) -> f64 {
    2.0 * std::f64::consts::PI / case.params.drive_speed_for(case.eta) / STEPS_PER_PERIOD as f64
}

/// Run the case over `periods` forcing periods; optionally keep every 50th
/// communication-point state for the RHS timing.
fn run(case: &Case, periods: usize, samples: Option<&mut Vec<State>>) -> Simulation {
    let mut sim = start(case);
    let dt = comm_step(case);
    let mut keep = samples;
    for k in 1..=periods * STEPS_PER_PERIOD {
        sim.advance_to(k as f64 * dt)
            .expect("benchmark run integrates");
        if let Some(v) = keep.as_deref_mut() {
            if k % 50 == 0 {
                v.push(*sim.state());
            }
        }
    }
    sim
}

/// The run of [`run`], counting the stick events on the way (the model's log keeps only the
/// latest events, so they are read after every communication step).
fn run_counting_sticks(case: &Case) -> (Simulation, usize) {
    let mut sim = start(case);
    let dt = comm_step(case);
    let mut sticks = 0;
    for k in 1..=PERIODS * STEPS_PER_PERIOD {
        let seen = sim.system().event_total;
        sim.advance_to(k as f64 * dt)
            .expect("benchmark run integrates");
        assert!(
            sim.system().event_total - seen <= EVENT_LOG_LEN as u64,
            "more events in one communication step than the log keeps"
        );
        sticks += sim
            .system()
            .events_since(seen)
            .filter(|e| e.kind == ContactEventKind::Stick)
            .count();
    }
    (sim, sticks)
}

/// The rotor's position (x, y) at every communication point of the case.
fn trajectory(case: &Case) -> Vec<[f64; 2]> {
    let mut sim = start(case);
    let dt = comm_step(case);
    (1..=PERIODS * STEPS_PER_PERIOD)
        .map(|k| {
            sim.advance_to(k as f64 * dt)
                .expect("benchmark run integrates");
            [sim.state()[state::X], sim.state()[state::Y]]
        })
        .collect()
}

fn method_name(method: Method) -> &'static str {
    match method {
        Method::Dopri5 => "dopri5",
        Method::Dop853 => "dop853",
    }
}

/// Median wall time of `runs` runs of the case (s).
fn wall_time(case: &Case, runs: usize) -> f64 {
    median(
        (0..runs)
            .map(|_| {
                let t0 = Instant::now();
                black_box(run(case, PERIODS, None));
                t0.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

/// Nanoseconds per right-hand-side evaluation over states of the run, each in its own mode.
fn rhs_cost(case: &Case, states: &[State], runs: usize) -> f64 {
    let sim = start(case);
    let systems: Vec<RotorSystem> = states
        .iter()
        .map(|y| RotorSystem::new(case.params, *sim.inputs(), y))
        .collect();
    let reps = 200_000 / states.len().max(1) + 1;
    let mut per_eval = Vec::new();
    for _ in 0..runs {
        let t0 = Instant::now();
        let (mut dydt, mut dqdt) = (
            [0.0; state::COUNT],
            [0.0; rotor_aux_bearing::model::system::quadrature::COUNT],
        );
        for _ in 0..reps {
            for (sys, y) in systems.iter().zip(states) {
                black_box(sys).derivatives(black_box(0.01), black_box(y), &mut dydt, &mut dqdt);
                black_box((&dydt, &dqdt));
            }
        }
        per_eval.push(t0.elapsed().as_secs_f64() * 1e9 / (reps * states.len()) as f64);
    }
    median(per_eval)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let flag = |f: &str| args.iter().any(|a| a == f);
    let runs = args
        .iter()
        .skip_while(|a| *a != "--runs")
        .nth(1)
        .and_then(|n| n.parse().ok())
        .unwrap_or(9usize)
        .max(5);
    let two_planes_only = flag("--two-planes-only");
    let growth_only = flag("--growth-only") || two_planes_only;
    if !growth_only && !flag("--skip-methods") {
        methods(runs);
    }
    if !growth_only && !flag("--skip-race") {
        race_cases(runs);
    }
    if !flag("--growth-only") && !flag("--skip-two-planes") {
        two_planes(runs);
    }
    if !two_planes_only && !flag("--skip-growth") {
        cost_growth(runs);
    }
}

/// The methods side by side: the three cases with DOPRI5 and DOP853, against a reference run.
fn methods(runs: usize) {
    let linear = Parameters {
        bearing: BearingParameters {
            contact_law: ContactLaw::PiecewiseLinear,
            linear_stiffness: 1e8,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let cases = [
        ("Hertz, eta 1.00", Parameters::default(), 1.0),
        ("Hertz, eta 1.28", Parameters::default(), 1.28),
        ("linear kc 1e8, eta 1.28", linear, 1.28),
    ];
    println!(
        "{PERIODS} forcing periods, communication step T/{STEPS_PER_PERIOD}, rtol 1e-8, start x = 0.9 c at rest; median of {runs} runs"
    );
    println!(
        "error: largest |x - x_ref| / c over the communication points, x_ref the same case with DOP853 at rtol 1e-12"
    );
    println!(
        "{:<24} {:<7} {:>10} {:>9} {:>9} {:>9} {:>7} {:>9} {:>9} {:>10}",
        "case",
        "method",
        "wall ms",
        "rhs",
        "accepted",
        "rejected",
        "events",
        "ns/rhs",
        "overhead",
        "error/c"
    );
    for &(name, params, eta) in &cases {
        let case_of = |method, rtol| Case {
            name,
            params,
            eta,
            amb_active: true,
            method,
            rtol,
        };
        let reference = trajectory(&case_of(Method::Dop853, 1e-12));
        for method in [Method::Dopri5, Method::Dop853] {
            let case = case_of(method, 1e-8);
            let mut samples = Vec::new();
            let sim = run(&case, PERIODS, Some(&mut samples));
            let stats = sim.stats();
            let error = trajectory(&case)
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
                .fold(0.0, f64::max)
                / params.clearance;
            let wall = wall_time(&case, runs);
            let ns_rhs = rhs_cost(&case, &samples, runs);
            let overhead = 1.0 - stats.rhs_evaluations as f64 * ns_rhs * 1e-9 / wall;
            println!(
                "{:<24} {:<7} {:>10.3} {:>9} {:>9} {:>9} {:>7} {:>9.1} {:>8.0}% {:>10.2e}",
                case.name,
                method_name(method),
                wall * 1e3,
                stats.rhs_evaluations,
                stats.accepted_steps,
                stats.rejected_steps,
                stats.events,
                ns_rhs,
                overhead * 100.0,
                error
            );
        }
    }
}

/// A run of the race and two-plane tables: η = 1 from x = 0.9 c at rest, rtol 1e-8.
#[derive(Clone, Copy)]
struct RaceRun {
    name: &'static str,
    gravity: f64,
    amb_active: bool,
}

/// The rub (AMB on) and the drop (AMB off, g = 9.81) of the race and two-plane tables.
const RACE_RUNS: [RaceRun; 2] = [
    RaceRun {
        name: "rub, eta 1.00",
        gravity: 0.0,
        amb_active: true,
    },
    RaceRun {
        name: "drop, AMB off, g 9.81",
        gravity: 9.81,
        amb_active: false,
    },
];

impl RaceRun {
    /// The run with this method, race and friction law (default parameters otherwise).
    fn case(self, method: Method, race_model: RaceModel, friction_model: FrictionModel) -> Case {
        Case {
            name: self.name,
            params: Parameters {
                gravity: self.gravity,
                bearing: BearingParameters {
                    race_model,
                    friction_model,
                    ..Parameters::default().bearing
                },
                ..Parameters::default()
            },
            eta: 1.0,
            amb_active: self.amb_active,
            method,
            rtol: 1e-8,
        }
    }
}

/// The race's cost: the η = 1 rub and the drop with the fixed race and the rotating race
/// under both friction laws: wall time per forcing period (median) and its ratio to the fixed
/// race of the same run (median of the ratios within each round of repetitions).
fn race_cases(runs: usize) {
    let variants = [
        (
            "fixed, regularised",
            RaceModel::Fixed,
            FrictionModel::Regularised,
        ),
        (
            "rotating, regularised",
            RaceModel::Rotating,
            FrictionModel::Regularised,
        ),
        (
            "rotating, stickSlip",
            RaceModel::Rotating,
            FrictionModel::StickSlip,
        ),
    ];
    println!();
    println!(
        "race (docs/model.md 8.1, 8.2): {PERIODS} forcing periods at eta 1.00 from x = 0.9 c at rest, T/{STEPS_PER_PERIOD}, rtol 1e-8; median of {runs} runs"
    );
    println!(
        "{:<22} {:<7} {:<22} {:>10} {:>9} {:>9} {:>9} {:>7} {:>7} {:>9} {:>6}",
        "run",
        "method",
        "race, friction",
        "us/period",
        "rhs",
        "accepted",
        "rejected",
        "events",
        "sticks",
        "omega_r",
        "ratio"
    );
    for race_run in RACE_RUNS {
        let cases: Vec<Case> = [Method::Dopri5, Method::Dop853]
            .into_iter()
            .flat_map(|method| {
                variants.iter().map(move |&(name, race, friction)| Case {
                    name,
                    ..race_run.case(method, race, friction)
                })
            })
            .collect();
        // Round robin: every repetition times each variant once, so that a change of the
        // machine's load hits them alike; the ratio is the median of the per-repetition ratios.
        let mut walls = vec![Vec::new(); cases.len()];
        let mut ratios = vec![Vec::new(); cases.len()];
        for _ in 0..runs {
            let round: Vec<f64> = cases
                .iter()
                .map(|case| {
                    let t0 = Instant::now();
                    black_box(run(case, PERIODS, None));
                    t0.elapsed().as_secs_f64() / PERIODS as f64
                })
                .collect();
            for (k, w) in round.iter().enumerate() {
                walls[k].push(*w);
                // relative to the fixed race with DOPRI5
                ratios[k].push(w / round[0]);
            }
        }
        for (k, case) in cases.iter().enumerate() {
            let (sim, sticks) = run_counting_sticks(case);
            let stats = sim.stats();
            println!(
                "{:<22} {:<7} {:<22} {:>10.2} {:>9} {:>9} {:>9} {:>7} {:>7} {:>9.2} {:>6.2}",
                race_run.name,
                method_name(case.method),
                case.name,
                median(walls[k].clone()) * 1e6,
                stats.rhs_evaluations,
                stats.accepted_steps,
                stats.rejected_steps,
                stats.events,
                sticks,
                sim.state()[state::OMEGA_R],
                median(ratios[k].clone())
            );
        }
    }
}

/// The lengths of run (forcing periods) of the cost-growth table; the first is the reference.
const GROWTH_PERIODS: [usize; 5] = [50, 100, 200, 400, 800];

/// How the cost grows with the length of the run: the Hertz η = 1 case with both methods over
/// [`GROWTH_PERIODS`] forcing periods (T/64, rtol 1e-8): wall time per forcing period (median),
/// right-hand-side evaluations and accepted steps per period, and the ratio of the median time
/// per period to that of the 50-period run (every round times each length once, so that a
/// slow change of the machine's load hits them alike). Prints a RESULT line with the largest
/// and the smallest ratio: a flat cost keeps both near 1. The marginal columns are the cost of
/// the periods a length adds to the previous one, per period: without the start (the fall from
/// rest into the rub), which costs more per period and weighs most in the shortest run.
fn cost_growth(runs: usize) {
    println!();
    println!(
        "cost growth: Hertz, eta 1.00, from x = 0.9 c at rest, T/{STEPS_PER_PERIOD}, rtol 1e-8; time per forcing period, median of {runs} runs; ratio to the {}-period run",
        GROWTH_PERIODS[0]
    );
    println!(
        "marginal: the periods added since the previous length alone, per period (the start's transient left out)"
    );
    println!(
        "{:<7} {:>8} {:>10} {:>11} {:>13} {:>6} {:>12} {:>13}",
        "method",
        "periods",
        "us/period",
        "rhs/period",
        "steps/period",
        "ratio",
        "marginal us",
        "marginal rhs"
    );
    let mut largest = (Method::Dopri5, GROWTH_PERIODS[0], f64::NEG_INFINITY);
    let mut smallest = (Method::Dopri5, GROWTH_PERIODS[0], f64::INFINITY);
    for method in [Method::Dopri5, Method::Dop853] {
        let case = Case {
            name: "Hertz, eta 1.00",
            params: Parameters::default(),
            eta: 1.0,
            amb_active: true,
            method,
            rtol: 1e-8,
        };
        // warm-up, untimed
        black_box(run(&case, GROWTH_PERIODS[0], None));
        let mut walls = vec![Vec::new(); GROWTH_PERIODS.len()];
        let mut stats = Vec::new();
        for _ in 0..runs {
            stats.clear();
            let round: Vec<f64> = GROWTH_PERIODS
                .iter()
                .map(|&periods| {
                    let t0 = Instant::now();
                    let sim = black_box(run(&case, periods, None));
                    let per_period = t0.elapsed().as_secs_f64() / periods as f64;
                    stats.push(sim.stats());
                    per_period
                })
                .collect();
            for (k, w) in round.into_iter().enumerate() {
                walls[k].push(w);
            }
        }
        let per_period: Vec<f64> = walls.into_iter().map(median).collect();
        for (k, &periods) in GROWTH_PERIODS.iter().enumerate() {
            let ratio = per_period[k] / per_period[0];
            if k > 0 && ratio > largest.2 {
                largest = (method, periods, ratio);
            }
            if k > 0 && ratio < smallest.2 {
                smallest = (method, periods, ratio);
            }
            let (marginal_us, marginal_rhs) = match k {
                0 => ("-".to_string(), "-".to_string()),
                _ => {
                    let (before, added) = (GROWTH_PERIODS[k - 1], periods - GROWTH_PERIODS[k - 1]);
                    let time = per_period[k] * periods as f64 - per_period[k - 1] * before as f64;
                    let rhs = stats[k].rhs_evaluations - stats[k - 1].rhs_evaluations;
                    (
                        format!("{:.2}", time * 1e6 / added as f64),
                        format!("{:.1}", rhs as f64 / added as f64),
                    )
                }
            };
            println!(
                "{:<7} {:>8} {:>10.2} {:>11.1} {:>13.1} {:>6.3} {:>12} {:>13}",
                method_name(method),
                periods,
                per_period[k] * 1e6,
                stats[k].rhs_evaluations as f64 / periods as f64,
                stats[k].accepted_steps as f64 / periods as f64,
                ratio,
                marginal_us,
                marginal_rhs
            );
        }
    }
    println!(
        "RESULT: cost growth (Hertz, eta 1.00, {} to {} periods): time per period at most {:.3} x that of the {}-period run ({}, {} periods), at least {:.3} x ({}, {} periods); flat means about 1",
        GROWTH_PERIODS[0],
        GROWTH_PERIODS[GROWTH_PERIODS.len() - 1],
        largest.2,
        GROWTH_PERIODS[0],
        method_name(largest.0),
        largest.1,
        smallest.2,
        method_name(smallest.0),
        smallest.1
    );
}

/// The symmetric two-plane rotor whose motion is the planar case's (docs/two-planes.md, the
/// row-22 reduction): the two-plane defaults (z_A = −z_B, z_1 = −z_2, each AMB k/2, d/2 of the
/// planar defaults, χ = 0) with the case's gravity and AMB switch, each bearing the case's
/// bearing with kH/2 and kc/2; Ω of the case, the axis at x = 0.9 c at rest, no tilt.
fn two_plane_start(case: &Case) -> (TwoBearingSystem, two_plane_state::State) {
    let mut p = rotor_two_bearings::Parameters {
        gravity: case.params.gravity,
        ..rotor_two_bearings::Parameters::default()
    };
    assert_eq!(p.amb[0].stiffness, 0.5 * case.params.amb_stiffness);
    assert_eq!(p.amb[0].z, -p.amb[1].z);
    assert_eq!(p.bearing[0].z, -p.bearing[1].z);
    assert_eq!(p.mass, case.params.mass);
    for amb in &mut p.amb {
        amb.active = case.amb_active;
    }
    for b in &mut p.bearing {
        b.params = case.params.bearing;
        b.params.hertz_stiffness *= 0.5;
        b.params.linear_stiffness *= 0.5;
    }
    let inputs = rotor_two_bearings::Inputs {
        drive: SpeedRamp::constant(case.params.drive_speed_for(case.eta)),
        ..rotor_two_bearings::Inputs::default()
    };
    let mut y0 = [0.0; two_plane_state::N];
    y0[two_plane_state::X] = 0.9 * case.params.clearance;
    let system = TwoBearingSystem::new(p, inputs, &y0).expect("valid two-plane set-up");
    (system, y0)
}

/// The two-plane run of the case over `periods` forcing periods on the communication grid of
/// [`run`]: the integrator's work, the axis (x, y) at every communication point, and every
/// 50th communication-point state (for the right-hand side's cost).
fn two_plane_run(
    case: &Case,
    periods: usize,
) -> (SolverStats, Vec<[f64; 2]>, Vec<two_plane_state::State>) {
    let (mut system, y0) = two_plane_start(case);
    let settings = SolverSettings {
        rtol: case.rtol,
        method: case.method,
        ..SolverSettings::default()
    };
    let mut solver = system.integrator(settings, 0.0, y0);
    let dt = comm_step(case);
    let (mut axis, mut samples) = (Vec::new(), Vec::new());
    for k in 1..=periods * STEPS_PER_PERIOD {
        solver
            .advance_to(&mut system, k as f64 * dt)
            .expect("benchmark run integrates");
        let y = solver.state();
        axis.push([y[two_plane_state::X], y[two_plane_state::Y]]);
        if k % 50 == 0 {
            samples.push(*y);
        }
    }
    (solver.stats(), axis, samples)
}

/// Nanoseconds per two-plane right-hand side over `states`, each system in the mode its state
/// implies (as [`rhs_cost`] for the planar model).
fn two_plane_rhs_cost(case: &Case, states: &[two_plane_state::State], runs: usize) -> f64 {
    let (system, _) = two_plane_start(case);
    let systems: Vec<TwoBearingSystem> = states
        .iter()
        .map(|y| TwoBearingSystem::new(*system.params(), system.rotor().inputs, y).unwrap())
        .collect();
    let reps = 200_000 / states.len().max(1) + 1;
    median(
        (0..runs)
            .map(|_| {
                let t0 = Instant::now();
                let (mut dydt, mut dqdt) = (
                    [0.0; two_plane_state::N],
                    [0.0; rotor_two_bearings::contacts::quadrature::COUNT],
                );
                for _ in 0..reps {
                    for (sys, y) in systems.iter().zip(states) {
                        black_box(sys).derivatives(
                            black_box(0.01),
                            black_box(y),
                            &mut dydt,
                            &mut dqdt,
                        );
                        black_box((&dydt, &dqdt));
                    }
                }
                t0.elapsed().as_secs_f64() * 1e9 / (reps * states.len()) as f64
            })
            .collect(),
    )
}

/// The two-plane table (module documentation): per run and method, the planar model and the
/// symmetric two-plane rotor, timed round robin.
fn two_planes(runs: usize) {
    println!();
    println!(
        "two planes (docs/two-planes.md, 9. Cost): {PERIODS} forcing periods at eta 1.00 from x = 0.9 c at rest, T/{STEPS_PER_PERIOD}, rtol 1e-8, fixed race, regularised friction; the planar model against the symmetric two-plane rotor (each AMB k/2, d/2, each bearing kH/2, kc/2); median of {runs} runs"
    );
    println!(
        "{:<22} {:<7} {:<10} {:>10} {:>9} {:>9} {:>9} {:>7} {:>8} {:>6}",
        "run",
        "method",
        "model",
        "us/period",
        "rhs",
        "accepted",
        "rejected",
        "events",
        "ns/rhs",
        "ratio"
    );
    for race_run in RACE_RUNS {
        let run_name = race_run.name;
        for method in [Method::Dopri5, Method::Dop853] {
            let case = race_run.case(method, RaceModel::Fixed, FrictionModel::Regularised);
            // Round robin, as the race table: each repetition times both models once.
            let (mut planar, mut two, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
            for _ in 0..runs {
                let t0 = Instant::now();
                black_box(run(&case, PERIODS, None));
                let p = t0.elapsed().as_secs_f64() / PERIODS as f64;
                let t0 = Instant::now();
                black_box(two_plane_run(&case, PERIODS));
                let w = t0.elapsed().as_secs_f64() / PERIODS as f64;
                planar.push(p);
                two.push(w);
                ratios.push(w / p);
            }
            let mut samples = Vec::new();
            let planar_stats = run(&case, PERIODS, Some(&mut samples)).stats();
            let planar_rhs = rhs_cost(&case, &samples, runs);
            let (two_stats, axis, two_samples) = two_plane_run(&case, PERIODS);
            let two_rhs = two_plane_rhs_cost(&case, &two_samples, runs);
            let rows = [
                (
                    "planar",
                    median(planar.clone()),
                    planar_stats,
                    planar_rhs,
                    1.0,
                ),
                (
                    "two-plane",
                    median(two.clone()),
                    two_stats,
                    two_rhs,
                    median(ratios),
                ),
            ];
            for (model, wall, stats, ns, ratio) in rows {
                println!(
                    "{:<22} {:<7} {:<10} {:>10.2} {:>9} {:>9} {:>9} {:>7} {:>8.1} {:>6.2}",
                    run_name,
                    method_name(method),
                    model,
                    wall * 1e6,
                    stats.rhs_evaluations,
                    stats.accepted_steps,
                    stats.rejected_steps,
                    stats.events,
                    ns,
                    ratio
                );
            }
            // Where the time goes: the right-hand sides' share of each model's time, and the
            // ratio as (evaluations) x (cost of one) x (the rest).
            let rhs_share = |stats: &SolverStats, ns: f64, wall: f64| {
                stats.rhs_evaluations as f64 * ns * 1e-9 / (wall * PERIODS as f64)
            };
            let (pw, tw) = (median(planar), median(two));
            let evaluations =
                two_stats.rhs_evaluations as f64 / planar_stats.rhs_evaluations as f64;
            let planar_rest = pw * (1.0 - rhs_share(&planar_stats, planar_rhs, pw));
            let two_rest = tw * (1.0 - rhs_share(&two_stats, two_rhs, tw));
            // The same motion: the axis against the planar rotor's over the first 10 periods
            // (later the rub's chaos separates any two integrations).
            let planar_axis = trajectory(&case);
            let early = 10 * STEPS_PER_PERIOD;
            let difference = axis[..early]
                .iter()
                .zip(&planar_axis[..early])
                .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
                .fold(0.0, f64::max)
                / case.params.clearance;
            println!(
                "    {}: rhs evaluations x{evaluations:.2}, one rhs x{:.2}, rhs share {:.0}% / {:.0}% (planar / two-plane), the rest per period {:.2} / {:.2} us; axis within {difference:.1e} c of the planar over the first 10 periods",
                method_name(method),
                two_rhs / planar_rhs,
                100.0 * rhs_share(&planar_stats, planar_rhs, pw),
                100.0 * rhs_share(&two_stats, two_rhs, tw),
                planar_rest * 1e6,
                two_rest * 1e6,
            );
        }
    }
}
