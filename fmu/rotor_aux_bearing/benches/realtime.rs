//! Real-time figures for controller-in-the-loop: the distribution of the wall time of one
//! `fmi2DoStep` through the C ABI of the real cdylib (loaded with `dlopen`, as an importer
//! does), at a fixed communication step over drops with contacts. Goal of issue 13: the largest
//! step under 25 µs, a quarter of a 10 kHz frame.
//!
//! Each step is timed alone with `Instant` (the outputs are read after it, untimed, to see
//! whether the step held a contact event: contact.count, contact.active or contact.sticking
//! changed). Each case runs `--runs` times (default 7, fresh instance each time); the table
//! gives the median over the runs of each run's median, 99 %, 99.9 % and largest step. The
//! machine may be shared: the largest step of one run is mostly the scheduler's. To separate
//! that from the model's own cost, the last columns take, for every step, the *smallest* time
//! over the runs (the same step is the same computation in every run, so the minimum is its
//! cost without interruptions) and give the largest of those, the step's time and whether it
//! held an event.
//!
//! What the slow steps are: the same drops run on `rotor_aux_bearing::simulation::Simulation`
//! (the computation behind the adapter's `fmi2DoStep`, with the FMU's default settings) give
//! the integrator's work in each communication step (right-hand sides, accepted and rejected
//! steps, events); printed for the steps of the largest own time.
//!
//! Run: `cargo bench -p rotor_aux_bearing_fmu --bench realtime` (`-- --runs 11`,
//! `-- --seconds 2`).

use std::hint::black_box;
use std::time::Instant;

use fmi_harness::fmi2::*;
use fmi_harness::timing::{distribution, median, repeat, time_steps, BenchArgs, Repeated};
use rotor_aux_bearing::interface::{self, friction_model, race_model, vr};
use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::{BearingParameters, Inputs, Parameters, RaceModel, Ramp};
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::{SolverSettings, SolverStats};

const CLEARANCE: f64 = 3e-4;

/// The RotorAuxBearing FMU: the cdylib of this package.
const ROTOR: FmuLibrary = FmuLibrary::new("rotor_aux_bearing_fmu", rotor_aux_bearing::GUID);

/// A drop: default parameters, drive.Omega = 857 rad/s, released at rotor.x(0) = 0.9 c.
#[derive(Clone, Copy)]
struct Case {
    name: &'static str,
    amb_active: bool,
    stick_slip: bool,
}

const CASES: [Case; 3] = [
    Case {
        name: "AMB on (13 contacts in 0.05 s)",
        amb_active: true,
        stick_slip: false,
    },
    Case {
        name: "AMB off, fixed race",
        amb_active: false,
        stick_slip: false,
    },
    Case {
        name: "AMB off, rotating race, stick-slip",
        amb_active: false,
        stick_slip: true,
    },
];

fn instance(case: Case) -> Fmu {
    let f = ROTOR.instantiate("realtime", false);
    assert_eq!(f.set_real(&[vr::DRIVE_OMEGA], &[857.0]), OK);
    assert_eq!(f.set_real(&[vr::ROTOR_X], &[0.9 * CLEARANCE]), OK);
    assert_eq!(f.set_boolean(&[vr::AMB_ACTIVE], &[case.amb_active]), OK);
    if case.stick_slip {
        assert_eq!(
            f.set_integer(
                &[vr::RACE_MODEL, vr::CONTACT_FRICTION_MODEL],
                &[race_model::ROTATING, friction_model::STICK_SLIP]
            ),
            OK
        );
    }
    f.initialize();
    f
}

/// The discrete outputs that change at an event.
fn events_state(f: &Fmu, ints: &mut [i32; 1], bools: &mut [i32; 2]) {
    let api = f.api;
    const INTS: [u32; 1] = [vr::CONTACT_COUNT];
    const BOOLS: [u32; 2] = [vr::CONTACT_ACTIVE, vr::CONTACT_STICKING];
    unsafe {
        let s1 = (api.get_integer.unwrap())(f.c, INTS.as_ptr(), 1, ints.as_mut_ptr());
        let s2 = (api.get_boolean.unwrap())(f.c, BOOLS.as_ptr(), 2, bools.as_mut_ptr());
        assert_eq!((s1, s2), (OK, OK));
    }
}

/// One run of `n` steps of `h`: each step's wall time (s) and whether it held an event.
fn run(case: Case, h: f64, n: usize) -> (Vec<f64>, Vec<bool>, i32) {
    let f = instance(case);
    let (mut ints, mut bools) = ([0; 1], [0; 2]);
    let (times, events) = time_steps(&f, h, n, |f| {
        let before = (ints, bools);
        events_state(f, &mut ints, &mut bools);
        (ints, bools) != before
    });
    (times, events, ints[0])
}

/// The machine's noise floor: `n` timings of a fixed computation of about a microsecond (a
/// chain of dependent multiply-adds), timed the same way as the steps.
fn noise(n: usize) -> Vec<f64> {
    (0..n)
        .map(|_| {
            let start = Instant::now();
            let mut x = black_box(1.0f64);
            for _ in 0..500 {
                x = x.mul_add(0.999_999, 1e-9);
            }
            black_box(x);
            start.elapsed().as_secs_f64()
        })
        .collect()
}

/// The same drop on the simulation behind the FMU: the integrator's work in each of `n`
/// communication steps of `h`, and the contact count at the end.
fn work(case: Case, h: f64, n: usize) -> (Vec<SolverStats>, u64) {
    let params = Parameters {
        bearing: BearingParameters {
            race_model: if case.stick_slip {
                RaceModel::Rotating
            } else {
                RaceModel::Fixed
            },
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let inputs = Inputs {
        drive_speed: Ramp::constant(857.0),
        amb_active: case.amb_active,
        ..Inputs::default()
    };
    let settings = SolverSettings {
        rtol: interface::defaults::SOLVER_RTOL,
        max_step: interface::defaults::SOLVER_MAX_STEP,
        ..SolverSettings::default()
    };
    let mut y0 = [0.0; state::COUNT];
    y0[state::X] = 0.9 * CLEARANCE;
    y0[state::OMEGA] = interface::defaults::ROTOR_OMEGA;
    let mut sim = Simulation::new(params, inputs, settings, 0.0, y0).expect("valid drop");
    let mut per_step = Vec::with_capacity(n);
    let mut before = sim.stats();
    for k in 1..=n {
        sim.advance_to(k as f64 * h).expect("the drop integrates");
        let after = sim.stats();
        per_step.push(SolverStats {
            rhs_evaluations: after.rhs_evaluations - before.rhs_evaluations,
            accepted_steps: after.accepted_steps - before.accepted_steps,
            rejected_steps: after.rejected_steps - before.rejected_steps,
            events: after.events - before.events,
        });
        before = after;
    }
    (per_step, sim.system().contact_count)
}

fn main() {
    let BenchArgs { runs, seconds } = BenchArgs::from_env();
    println!(
        "fmi2DoStep wall time through the C ABI of {}",
        ROTOR.api().path.display()
    );
    println!(
        "drive.Omega = 857 rad/s, rotor.x(0) = 0.9 c, {seconds} s simulated, logging off; {runs} \
         runs: the median over the runs of each statistic (µs). 'own' = the largest over the \
         steps of each step's smallest time over the runs; 'ev' = it held a contact event"
    );
    println!();
    println!(
        "{:<36} {:>7} {:>6} {:>7} {:>7} {:>7} {:>8} {:>9} {:>8} {:>10} {:>3} {:>8} {:>8}",
        "case",
        "h [s]",
        "steps",
        "events",
        "median",
        "99 %",
        "99.9 %",
        "largest",
        "own max",
        "at t [s]",
        "ev",
        "ev med",
        "no-ev"
    );
    let mut slowest = Vec::new();
    for h in [1e-4, 1e-5] {
        for case in CASES {
            let n = (seconds / h).round() as usize;
            let rep = repeat(runs, n, |n| run(case, h, n));
            let column = [0, 1, 2, 3].map(|k| rep.column(k) * 1e6);
            let (worst, worst_time) = rep.worst();
            let Repeated {
                own,
                events,
                last: contacts,
                ..
            } = rep;
            let split = |with: bool| -> f64 {
                let v: Vec<f64> = own
                    .iter()
                    .zip(&events)
                    .filter(|(_, &e)| e == with)
                    .map(|(&t, _)| t)
                    .collect();
                if v.is_empty() {
                    f64::NAN
                } else {
                    median(v) * 1e6
                }
            };
            println!(
                "{:<36} {:>7.0e} {:>6} {:>7} {:>7.2} {:>7.2} {:>8.2} {:>9.2} {:>8.2} {:>10.4} {:>3} {:>8.2} {:>8.2}",
                case.name,
                h,
                n,
                events.iter().filter(|&&e| e).count(),
                column[0],
                column[1],
                column[2],
                column[3],
                worst_time * 1e6,
                (worst + 1) as f64 * h,
                if events[worst] { "yes" } else { "no" },
                split(true),
                split(false),
            );
            if h == 1e-4 {
                slowest.push((case, own, contacts));
            }
        }
    }
    let n = (seconds / 1e-4).round() as usize;
    let floor: Vec<[f64; 4]> = (0..runs).map(|_| distribution(&noise(n))).collect();
    let column = |k: usize| median(floor.iter().map(|s| s[k]).collect()) * 1e6;
    println!(
        "{:<36} {:>7} {:>6} {:>7} {:>7.2} {:>7.2} {:>8.2} {:>9.2}",
        "noise floor: a fixed loop (~1.5 µs)",
        "",
        n,
        "",
        column(0),
        column(1),
        column(2),
        column(3)
    );
    println!();
    println!(
        "'ev med' / 'no-ev': the median of the steps' own times with and without a contact \
         event (µs). The machine is shared: the 99.9 % and largest columns include preemption."
    );
    println!();
    println!(
        "The 5 steps of the largest own time at h = 1e-4 s, with the integrator's work in them \
         (Simulation, same drop): rhs = right-hand sides, acc/rej = accepted/rejected steps"
    );
    for (case, own, contacts) in slowest {
        let h = 1e-4;
        let (per_step, sim_contacts) = work(case, h, own.len());
        assert_eq!(
            sim_contacts, contacts as u64,
            "the Simulation's drop differs from the FMU's"
        );
        let mut order: Vec<usize> = (0..own.len()).collect();
        order.sort_by(|&a, &b| own[b].total_cmp(&own[a]));
        let rhs: Vec<f64> = per_step.iter().map(|w| w.rhs_evaluations as f64).collect();
        let max_rhs = per_step
            .iter()
            .map(|w| w.rhs_evaluations)
            .max()
            .unwrap_or(0);
        // Least squares of own time against right-hand sides: the cost of one, and the rest.
        let n = own.len() as f64;
        let (mx, my) = (rhs.iter().sum::<f64>() / n, own.iter().sum::<f64>() / n);
        let sxy: f64 = rhs.iter().zip(&own).map(|(x, y)| (x - mx) * (y - my)).sum();
        let sxx: f64 = rhs.iter().map(|x| (x - mx) * (x - mx)).sum();
        let slope = sxy / sxx;
        println!(
            "{}: rhs per step median {}, largest {max_rhs}; own time = {:.2} µs + {:.1} ns per rhs",
            case.name,
            median(rhs.clone()),
            (my - slope * mx) * 1e6,
            slope * 1e9
        );
        for &k in order.iter().take(5) {
            let w = per_step[k];
            println!(
                "    t = {:.4} s: {:6.2} µs, rhs {:3}, acc {:2}, rej {:2}, events {}",
                (k + 1) as f64 * h,
                own[k] * 1e6,
                w.rhs_evaluations,
                w.accepted_steps,
                w.rejected_steps,
                w.events
            );
        }
    }
}
