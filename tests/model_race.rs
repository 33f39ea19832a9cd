//! docs/model.md section 8.4 row 18: the rotating race and the stick–slip friction law.

mod common;

use common::*;
use rotor_aux_bearing::model::system::{quadrature, state};
use rotor_aux_bearing::model::{ContactEventKind, FrictionModel, Parameters, RaceModel};

/// Row 18, race spin-up: Ω = 857 rad/s, AMB off, g = 9.81, e = 0, rotating race from rest, the
/// rotor lying on the race. While slipping, J ω_r' = A - b ω_r with A = μ N R_r - T_c, so
/// R_r ω_r = R Ω at t* = -(J/b) ln(1 - b ω*/A), ω* = R Ω / R_r; then it sticks (v_s = 0, no
/// more friction heat). N = m g / √(1 + μ²): the rotor at rest on the race leans by atan μ so
/// that N and the friction μ N together carry its weight. Tolerances: t* 1e-3 rel (the drag's
/// sgn ramp of width v_ε shifts it by about 1e-4), ω_r = ω* 1e-9 rel.
///
/// ω_r = ω* holds where the rotor's centre is at rest (v_t = 0): at the stick. Sticking, the
/// friction drops from μ N to about f = (T_c + b ω*)/R_r, so the weight no longer holds the
/// rotor at the lean atan μ: it swings (period about 35 ms) about the lean φ_eq with
/// m g sin φ_eq = f, the race rolling with it, R_r ω_r = R Ω + v_t (ω_r within ±9e-5 of ω*).
/// Nothing damps the swing but the race's viscous drag (rate about b/(R_r² m) = 3e-4 1/s).
/// So after the stick the test checks v_s = 0 and ω_r = (R Ω + v_t)/R_r to 1e-9 rel, the
/// swing's centre at φ_eq and the friction's range centred on f (1e-2 rel).
#[test]
fn row_18_race_spin_up_then_stick() {
    let p = Parameters {
        gravity: 9.81,
        eccentricity: 0.0,
        race_model: RaceModel::Rotating,
        friction_model: FrictionModel::StickSlip,
        ..Parameters::default()
    };
    let omega = 857.0;
    let mu = p.friction_coefficient;
    let normal = p.mass * p.gravity / (1.0 + mu * mu).sqrt();
    let delta = (normal / p.hertz_stiffness).powf(2.0 / 3.0);
    let (sin_a, cos_a) = (-mu / (1.0 + mu * mu).sqrt(), 1.0 / (1.0 + mu * mu).sqrt());
    let r = p.clearance + delta;
    let y0 = rotor_state(r * sin_a, -r * cos_a, 0.0, 0.0);
    let start = || simulation(p, inputs(omega, false), 1e-10, y0);
    let mut sim = start();
    assert!(sim.system().mode.in_contact && !sim.system().mode.sticking);
    let rr = p.race_radius();
    let surface = p.contact_radius * omega;
    let a = mu * normal * rr - p.race_drag_coulomb;
    let (j, b) = (p.race_inertia, p.race_drag_viscous);
    let omega_star = surface / rr;
    let t_star = -(j / b) * (1.0 - b * omega_star / a).ln();
    sim.advance_to(t_star + 0.05).expect("integrates");
    let stick = sim
        .system()
        .events_since(0)
        .find(|e| e.kind == ContactEventKind::Stick)
        .expect("the race catches up and sticks");
    assert_rel(stick.time, t_star, 1e-3, "t*");

    // at the stick the rotor is still at rest: ω_r = ω*
    let mut at_stick = start();
    at_stick.advance_to(stick.time).expect("integrates");
    let vt = at_stick
        .system()
        .kinematics(at_stick.state())
        .tangential_velocity;
    assert!(vt.abs() < 1e-9 * surface, "v_t = {vt:e} at the stick");
    assert_rel(
        at_stick.state()[state::OMEGA_R],
        omega_star,
        1e-9,
        "ω_r = ω*",
    );

    // then it sticks and swings: over 0.1 s (about three swings) sampled every 0.25 ms
    let heat = sim.quadratures()[quadrature::FRICTION_HEAT];
    let (mut lean, mut force) = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    let t0 = sim.time();
    for k in 1..=400 {
        sim.advance_to(t0 + 2.5e-4 * k as f64).expect("integrates");
        let y = *sim.state();
        let out = sim.outputs();
        assert!(
            out.sticking && sim.system().mode.sticking,
            "sticking at {}",
            sim.time()
        );
        assert!(out.slip_velocity.abs() < 1e-9 * surface, "{out:?}");
        let vt = sim.system().kinematics(&y).tangential_velocity;
        assert_rel(
            y[state::OMEGA_R],
            (surface + vt) / rr,
            1e-9,
            "R_r ω_r = R Ω + v_t",
        );
        let phi = y[state::X].atan2(-y[state::Y]);
        lean = (lean.0.min(phi), lean.1.max(phi));
        force = (
            force.0.min(out.friction_force),
            force.1.max(out.friction_force),
        );
    }
    assert_eq!(
        sim.quadratures()[quadrature::FRICTION_HEAT],
        heat,
        "no friction heat while sticking"
    );
    let f = (p.race_drag_coulomb + b * omega_star) / rr;
    assert!(lean.1 - lean.0 > 0.02, "it swings: lean {lean:?}");
    // φ < 0: the rotor leans against the race's turn (x < 0 for friction along +x at the bottom)
    let phi_eq = -(f / (p.mass * p.gravity)).asin();
    assert_rel(
        0.5 * (lean.0 + lean.1),
        phi_eq,
        1e-2,
        "the swing's centre φ_eq",
    );
    assert_rel(0.5 * (force.0 + force.1), f, 1e-2, "f = (T_c + b ω*)/R_r");
}

/// Row 7's energy balance with the rotating race, for both friction laws: the run of row 7
/// (η = 1, AMB on, η0 = 0.9, 50 revolutions, rubbing contacts) with race.motion = rotating. The
/// race's kinetic energy ½ J ω_r² joins the mechanical energy, its drag ∫ T_d ω_r dt the
/// dissipations, and the friction's work counts the race's surface speed (F_f · (v_t - R_r ω_r)).
/// Residual ≤ 1e-6 W_unbalance, as in row 7.
#[test]
fn row_07_energy_balance_with_a_rotating_race() {
    for friction_model in [FrictionModel::Regularised, FrictionModel::StickSlip] {
        let sim = row_07_energy_balance_run(Parameters {
            race_model: RaceModel::Rotating,
            friction_model,
            ..Parameters::default()
        });
        let (omega_r, drag) = (
            sim.state()[state::OMEGA_R],
            sim.quadratures()[quadrature::RACE_DRAG],
        );
        assert!(
            omega_r > 0.0 && drag > 0.0,
            "{friction_model:?}: the race spins up (ω_r = {omega_r}) and its drag dissipates ({drag:e} J)"
        );
    }
}
