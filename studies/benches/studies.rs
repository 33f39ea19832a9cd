//! Benchmark of the studies (issue 5): the paper's full bifurcation grid, η = 0.55 … 1.5 in
//! steps of 0.0073 (131 points), 500 transient and 100 sampled forcing periods per point,
//! default parameters (Hertz contact, docs/model.md §3), from rest; both protocols together (every
//! point from the same state, and continuation up and down: 393 points), on every core.
//!
//! Also printed, to show where the time goes: each protocol alone, the cost of one point
//! by kind of motion (single thread), and the same grid for the misaligned case of
//! docs/figures.md (bearing.xs = 0.8 c, linear kc = 1e8), whose chaotic points also run the
//! Lyapunov twin.
//!
//! Run: `cargo bench -p rotor_studies --bench studies`.

use std::time::Instant;

use rotor_aux_bearing::model::ContactLaw;
use rotor_studies::analysis::classify::{ClassifySettings, Motion};
use rotor_studies::analysis::setup::Case;
use rotor_studies::analysis::sweep::{
    grid, run_point, run_sweep, Direction, Protocol, Start, SweepSpec,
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
    let t = Instant::now();
    let points = run_sweep(s, &Default::default(), |_| {});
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
        let (_, cls, _, _) = run_point(&c, Start::Initial, 500, 100, &ClassifySettings::default());
        motion = Some(cls.motion);
    }
    let ms = 1e3 * t.elapsed().as_secs_f64() / runs as f64;
    println!(
        "  one point, {label:<30} η = {eta:<5}: {ms:>6.2} ms ({:.1} µs per forcing period), {}",
        1e3 * ms / 600.0,
        motion.map_or("?".into(), |m| m.label())
    );
}

fn main() {
    let threads = rayon::current_num_threads();
    println!("studies benchmark: η 0.55 … 1.5 step 0.0073 (131 points), 500 transient + 100 sampled periods per point, {threads} threads");
    let hertz = Case::default();
    let both = timed(
        "Hertz (default), both protocols",
        &spec(hertz, vec![SAME, UP, DOWN]),
    );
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
    println!(
        "RESULT: both protocols on the paper's grid (Hertz, default parameters): {both:.3} s wall on {threads} threads (goal < 5 s)"
    );
}
