//! Helpers shared by the physics tests.
#![allow(dead_code)]

use rotor_aux_bearing::model::system::{quadrature, state};
use rotor_aux_bearing::model::{BearingParameters, Inputs, Parameters, Ramp, State};
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::SolverSettings;

pub const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// A rotor state with the given position (m) and velocity (m/s), θ = 0, bearing at rest.
pub fn rotor_state(x: f64, y: f64, vx: f64, vy: f64) -> State {
    let mut s = [0.0; state::COUNT];
    s[state::X] = x;
    s[state::Y] = y;
    s[state::VX] = vx;
    s[state::VY] = vy;
    s
}

pub fn settings(rtol: f64) -> SolverSettings {
    SolverSettings {
        rtol,
        ..SolverSettings::default()
    }
}

/// Inputs with a constant drive speed and the AMB spring–damper on or off.
pub fn inputs(omega: f64, amb_active: bool) -> Inputs {
    Inputs {
        drive_speed: Ramp::constant(omega),
        amb_active,
        ..Inputs::default()
    }
}

pub fn simulation(params: Parameters, inputs: Inputs, rtol: f64, y0: State) -> Simulation {
    Simulation::new(params, inputs, settings(rtol), 0.0, y0).expect("valid set-up")
}

/// A free rotor hitting the race: AMB off, no unbalance, no friction, no gravity.
pub fn impact_params() -> Parameters {
    Parameters {
        eccentricity: 0.0,
        bearing: BearingParameters {
            friction_coefficient: 0.0,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    }
}

/// Advance in steps of `dt` until `done` holds (or `t_max`, which fails the test).
pub fn run_until(
    sim: &mut Simulation,
    dt: f64,
    t_max: f64,
    mut done: impl FnMut(&Simulation) -> bool,
) {
    while !done(sim) {
        let t = sim.time() + dt;
        assert!(t <= t_max, "condition not reached by t = {t_max} s");
        sim.advance_to(t).expect("integration succeeds");
    }
}

/// Bisect the time in [t_lo, t_hi] at which `f` of the simulation (advanced from `sim`, a
/// copy) changes sign from positive to non-positive.
pub fn time_of_sign_change(
    sim: &Simulation,
    mut t_lo: f64,
    mut t_hi: f64,
    f: impl Fn(&Simulation) -> f64,
) -> f64 {
    for _ in 0..60 {
        let mid = 0.5 * (t_lo + t_hi);
        let mut probe = *sim;
        probe.advance_to(mid).expect("integration succeeds");
        if f(&probe) > 0.0 {
            t_lo = mid;
        } else {
            t_hi = mid;
        }
    }
    0.5 * (t_lo + t_hi)
}

pub fn radius(sim: &Simulation) -> f64 {
    let y = sim.state();
    y[state::X].hypot(y[state::Y])
}

/// The slipping backward dry whip of MODEL row 10 (linear contact, no unbalance): its whirl
/// speed W = |ψ'|/ω_n = ζ/μ + √(1 + ζ²/μ²) and radius A = 1/(1 - (W² - 1)/κ) in units of the
/// clearance, κ = kc/k1.
pub fn dry_whip(p: &Parameters) -> (f64, f64) {
    let (zeta, mu) = (p.damping_ratio(), p.friction_coefficient);
    let w = zeta / mu + (1.0 + (zeta / mu).powi(2)).sqrt();
    let kappa = p.linear_stiffness / p.amb_stiffness;
    (w, 1.0 / (1.0 - (w * w - 1.0) / kappa))
}

pub fn assert_rel(measured: f64, expected: f64, tol: f64, what: &str) {
    let rel = ((measured - expected) / expected).abs();
    assert!(rel <= tol, "{what}: measured {measured:.9e}, expected {expected:.9e}, relative error {rel:.2e} > {tol:.0e}");
}

pub fn assert_abs(measured: f64, expected: f64, tol: f64, what: &str) {
    let err = (measured - expected).abs();
    assert!(
        err <= tol,
        "{what}: measured {measured:.9e}, expected {expected:.9e}, error {err:.2e} > {tol:.0e}"
    );
}

/// docs/model.md row 7's run and check with the parameters `p`: η = 1, AMB on, released at
/// x = 0.9 c, 50 revolutions with rubbing contacts; the energy balance closes to 1e-6 of the
/// unbalance's work. Returns the simulation at the end.
pub fn row_07_energy_balance_run(p: Parameters) -> Simulation {
    let omega = p.drive_speed_for(1.0);
    let mut sim = simulation(
        p,
        inputs(omega, true),
        1e-10,
        rotor_state(0.9 * p.clearance, 0.0, 0.0, 0.0),
    );
    let e0 = sim.mechanical_energy();
    sim.advance_to(50.0 * TWO_PI / omega).unwrap();
    let q = *sim.quadratures();
    assert!(
        sim.outputs().contact_count > 0,
        "the run must include contacts"
    );
    assert!(q[quadrature::FRICTION_HEAT] > 0.0 && q[quadrature::CONTACT_DAMPING] > 0.0);
    let w_unbalance = q[quadrature::UNBALANCE_WORK].abs();
    let residual = sim.energy_balance_residual(e0).abs();
    assert!(
        residual <= 1e-6 * w_unbalance,
        "residual {residual:.3e} J against W_unbalance {w_unbalance:.3e} J"
    );
    sim
}
