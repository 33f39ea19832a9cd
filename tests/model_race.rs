//! docs/model.md section 8.4 rows 18, 19 and 21 and row 7's balance with the rotating race: the
//! rotating race and the stick–slip friction law; and a stick at a grazing zero of the slip
//! speed inside one integrator step.

mod common;

use common::*;
use rotor_aux_bearing::model::system::{event, quadrature, state};
use rotor_aux_bearing::model::{
    BearingParameters, ContactEventKind, ContactLaw, FrictionModel, Inputs, Parameters, RaceModel,
    Ramp, RotorSystem, State,
};
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::{HybridSystem, IndexSet, Integrator, SolverSettings};

/// Drive speed of row 18's race spin-up (rad/s).
const SPIN_UP_OMEGA: f64 = 857.0;

/// Row 18's parameters: AMB off (an input), g = 9.81, e = 0, rotating race, with the friction
/// law and v_ε (`contact.vSlip`, which also sets the width of the race drag's sgn ramp) given.
fn spin_up_params(friction_model: FrictionModel, slip_regularisation: f64) -> Parameters {
    Parameters {
        gravity: 9.81,
        eccentricity: 0.0,
        bearing: BearingParameters {
            race_model: RaceModel::Rotating,
            friction_model,
            slip_regularisation,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    }
}

/// N = m g / √(1 + μ²): the rotor at rest on the race leans by atan μ, so that N and the
/// friction μ N together carry its weight.
fn resting_normal_force(p: &Parameters) -> f64 {
    let mu = p.friction_coefficient;
    p.mass * p.gravity / (1.0 + mu * mu).sqrt()
}

/// Row 18's start: the rotor at rest on the race at the lean atan μ (Hertz penetration of N),
/// the race at rest, rtol 1e-10.
fn spin_up_start(p: Parameters) -> Simulation {
    let mu = p.friction_coefficient;
    let delta = (resting_normal_force(&p) / p.hertz_stiffness).powf(2.0 / 3.0);
    let (sin_a, cos_a) = (-mu / (1.0 + mu * mu).sqrt(), 1.0 / (1.0 + mu * mu).sqrt());
    let r = p.clearance + delta;
    let y0 = rotor_state(r * sin_a, -r * cos_a, 0.0, 0.0);
    simulation(p, inputs(SPIN_UP_OMEGA, false), 1e-10, y0)
}

/// Row 18's t* = -(J/b) ln(1 - b ω*/A), A = μ N R_r - T_c, ω* = R Ω / R_r (a sharp sgn in the
/// race drag).
fn spin_up_time(p: &Parameters) -> f64 {
    let a =
        p.friction_coefficient * resting_normal_force(p) * p.race_radius() - p.race_drag_coulomb;
    let omega_star = p.contact_radius * SPIN_UP_OMEGA / p.race_radius();
    let (j, b) = (p.race_inertia, p.race_drag_viscous);
    -(j / b) * (1.0 - b * omega_star / a).ln()
}

/// How much earlier than t* the race catches up because the drag's sgn(ω_r) is ramped over
/// R_r ω_r < v_ε: while in the ramp, J ω_r' = μ N R_r - T_c R_r ω_r / v_ε (b ω_r is
/// negligible there), so R_r ω_r reaches v_ε after -(J v_ε / (R_r T_c)) ln(1 - T_c / (μ N R_r))
/// instead of J v_ε / (R_r (μ N R_r - T_c)); from there on both runs are the same.
fn drag_ramp_advance(p: &Parameters) -> f64 {
    let (j, rr, tc) = (p.race_inertia, p.race_radius(), p.race_drag_coulomb);
    let drive = p.friction_coefficient * resting_normal_force(p) * rr;
    let v = p.slip_regularisation;
    j * v / rr * (1.0 / (drive - tc) + (1.0 - tc / drive).ln() / tc)
}

/// Row 18, race spin-up: Ω = 857 rad/s, AMB off, g = 9.81, e = 0, rotating race from rest, the
/// rotor lying on the race. While slipping, J ω_r' = A - b ω_r with A = μ N R_r - T_c, so
/// R_r ω_r = R Ω at t* = -(J/b) ln(1 - b ω*/A), ω* = R Ω / R_r; then it sticks (v_s = 0, no
/// more friction heat). N = m g / √(1 + μ²): the rotor at rest on the race leans by atan μ so
/// that N and the friction μ N together carry its weight. Tolerances: t* 1e-3 rel, as
/// docs/model.md states (measured: 6.2e-6 rel early, all of it from the drag's sgn ramp of width
/// v_ε, see `drag_ramp_advance` and row 19), ω_r = ω* 1e-9 rel.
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
    let p = spin_up_params(
        FrictionModel::StickSlip,
        Parameters::default().slip_regularisation,
    );
    let start = || spin_up_start(p);
    let mut sim = start();
    assert!(sim.system().mode.in_contact && !sim.system().mode.sticking);
    let rr = p.race_radius();
    let surface = p.contact_radius * SPIN_UP_OMEGA;
    let b = p.race_drag_viscous;
    let omega_star = surface / rr;
    let t_star = spin_up_time(&p);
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
            bearing: BearingParameters {
                race_model: RaceModel::Rotating,
                friction_model,
                ..Parameters::default().bearing
            },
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

/// Row 19: the regularised friction law converges to the stick–slip law as v_ε → 0, on the run
/// of row 18 (v_ε = 1e-3, 1e-4, 1e-5 m/s). While |v_s| > v_ε both laws are -μ N sgn v_s, so the
/// runs agree (to 1e-12 rel, checked 8 ms before the stick) until the race's surface gets within
/// v_ε of R Ω. After that the stick–slip race rolls with the rotor (v_s = 0), while the
/// regularised one settles at the slip v_s ≈ v_ε f/(μ N) at which the ramp supplies the force
/// f ≈ (T_c + b ω*)/R_r that keeps the race turning against its drag (f/(μ N) = 0.118): its
/// surface lags by that slip and its friction heats at f v_s. Measures, each against the
/// stick–slip run, over 2–122 ms after the stick:
/// - race surface speed, max |R_r Δω_r|: 1.2245e-4, 1.2245e-5, 1.2253e-6 m/s (ratios 10.000 and
///   9.994 per decade); the mean slip of the regularised runs is 0.11790 v_ε against
///   f/(μ N) = 0.11795 (asserted to 1e-2; the swing makes f vary by a few per cent);
/// - friction heat at the end: 8.415e-7, 8.406e-8, 8.405e-9 J (ratios 10.01 and 10.00), which
///   is f v_s over the 0.122 s since the stick to 3e-3 (asserted to 5e-2).
///
/// So the error falls monotonically and in proportion to v_ε (first order); the test asserts
/// monotone decrease and ratios within 10 % of 10 per decade.
///
/// The race drag's sgn(ω_r) is ramped over R_r ω_r < v_ε as well (docs/model.md 8.1), in both
/// laws. It matters: it lets the race start faster and catch up earlier by `drag_ramp_advance`,
/// 2.357e-6 s at v_ε = 1e-3 (6.2e-6 of t*), and starting the spin-up earlier by Δt lowers its
/// friction heat by μ N R Ω Δt: 9.60e-6 J from v_ε = 1e-5 to 1e-3 (1.3e-3 from that formula,
/// asserted to 2e-2), eleven times the regularised law's own error at v_ε = 1e-3 and a thousand
/// times it at 1e-5. A single stick–slip reference would therefore mix the drag ramp into the
/// comparison; each regularised run is compared with the stick–slip run of the same
/// `contact.vSlip`, whose stick time is asserted to be t* minus that advance (1e-8 rel; measured
/// at most 5.2e-9 rel).
#[test]
fn row_19_regularised_friction_converges_to_stick_slip() {
    let v_eps = [1e-3, 1e-4, 1e-5];
    let (mut race_errors, mut heat_errors, mut ss_heat) = (Vec::new(), Vec::new(), Vec::new());
    for &v in &v_eps {
        let p_ss = spin_up_params(FrictionModel::StickSlip, v);
        let p_reg = spin_up_params(FrictionModel::Regularised, v);
        let (mut ss, mut reg) = (spin_up_start(p_ss), spin_up_start(p_reg));
        let t_star = spin_up_time(&p_ss);
        let stick = {
            let mut probe = ss;
            probe.advance_to(t_star + 0.01).expect("integrates");
            let stick = probe
                .system()
                .events_since(0)
                .find(|e| e.kind == ContactEventKind::Stick);
            stick.expect("the race catches up and sticks").time
        };
        assert_rel(
            stick,
            t_star - drag_ramp_advance(&p_ss),
            1e-8,
            &format!("v_ε = {v:e}: stick at t* less the drag ramp's advance"),
        );

        // before the ramp of the friction law is reached, both laws give the same run
        ss.advance_to(stick - 8e-3).expect("integrates");
        reg.advance_to(stick - 8e-3).expect("integrates");
        assert!(reg.outputs().slip_velocity > 10.0 * v);
        assert_rel(
            reg.state()[state::OMEGA_R],
            ss.state()[state::OMEGA_R],
            1e-12,
            "same run while |v_s| > v_ε",
        );

        let rr = p_ss.race_radius();
        let (mut race_error, mut slip_sum, mut samples) = (0.0_f64, 0.0, 0);
        for k in 0..=240 {
            let t = stick + 2e-3 + 5e-4 * k as f64;
            ss.advance_to(t).expect("integrates");
            reg.advance_to(t).expect("integrates");
            assert!(ss.outputs().sticking, "stick–slip run sticks at {t}");
            let d = rr * (reg.state()[state::OMEGA_R] - ss.state()[state::OMEGA_R]);
            race_error = race_error.max(d.abs());
            slip_sum += reg.outputs().slip_velocity;
            samples += 1;
        }
        let f = (p_ss.race_drag_coulomb
            + p_ss.race_drag_viscous * p_ss.contact_radius * SPIN_UP_OMEGA / rr)
            / rr;
        let mu_n = p_ss.friction_coefficient * resting_normal_force(&p_ss);
        let mean_slip = slip_sum / samples as f64;
        assert_rel(
            mean_slip / v,
            f / mu_n,
            1e-2,
            "regularised slip v_s / v_ε = f/(μN)",
        );
        let heat_error = reg.quadratures()[quadrature::FRICTION_HEAT]
            - ss.quadratures()[quadrature::FRICTION_HEAT];
        assert_rel(
            heat_error,
            f * mean_slip * (ss.time() - stick),
            5e-2,
            "extra heat of the regularised law: f v_s since the stick",
        );
        race_errors.push(race_error);
        heat_errors.push(heat_error);
        ss_heat.push((ss.quadratures()[quadrature::FRICTION_HEAT], p_ss));
    }
    let ((heat_wide, p_wide), (heat_narrow, p_narrow)) = (ss_heat[0], ss_heat[2]);
    let advance = drag_ramp_advance(&p_wide) - drag_ramp_advance(&p_narrow);
    let mu_n = p_wide.friction_coefficient * resting_normal_force(&p_wide);
    assert_rel(
        heat_wide - heat_narrow,
        -mu_n * p_wide.contact_radius * SPIN_UP_OMEGA * advance,
        2e-2,
        "stick–slip spin-up heat, v_ε = 1e-3 against 1e-5: the drag ramp's advance",
    );
    assert!((heat_wide - heat_narrow).abs() > 10.0 * heat_errors[0]);
    for (name, errors) in [
        ("race speed", &race_errors),
        ("friction heat", &heat_errors),
    ] {
        for k in 0..2 {
            let ratio = errors[k] / errors[k + 1];
            assert!(
                (9.0..=11.0).contains(&ratio),
                "{name} errors {errors:?}: ratio {ratio} from v_ε = {:e} to {:e}, not about 10",
                v_eps[k],
                v_eps[k + 1]
            );
        }
    }
}

/// Drive speed of row 21's rolling whip (rad/s): low, so that rolling (|ψ'| = R Ω / r > ω_n)
/// needs only a small penetration.
const ROLLING_OMEGA: f64 = 50.0;

/// Row 21's parameters: those of row 10 (e = 0, no gravity, AMB on, μ = 0.1, linear contact,
/// kc = 1e8 N/m), fixed race, with the friction law and v_ε given.
fn rolling_whip_params(friction_model: FrictionModel, slip_regularisation: f64) -> Parameters {
    Parameters {
        eccentricity: 0.0,
        bearing: BearingParameters {
            friction_coefficient: 0.1,
            contact_law: ContactLaw::PiecewiseLinear,
            linear_stiffness: 1e8,
            friction_model,
            slip_regularisation,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    }
}

/// Radius of a circular orbit in contact with tangential speed u (AMB on, linear contact):
/// m u² / r = k1 r + kc (r - c), the larger root.
fn contact_orbit_radius(p: &Parameters, u: f64) -> f64 {
    let (k, kc, c, m) = (p.amb_stiffness, p.linear_stiffness, p.clearance, p.mass);
    (kc * c + ((kc * c).powi(2) + 4.0 * (k + kc) * m * u * u).sqrt()) / (2.0 * (k + kc))
}

/// The regularised law's steady orbit in row 21 (radius, slip): with u = R Ω - v_s the whirl's
/// tangential speed, the radial balance of `contact_orbit_radius` and the tangential one,
/// μ N v_s / v_ε = d1 u (the ramp's friction against the AMB damping), by fixed-point iteration.
fn regularised_rolling_orbit(p: &Parameters) -> (f64, f64) {
    let surface = p.contact_radius * ROLLING_OMEGA;
    let mut slip = 0.0;
    let mut r = contact_orbit_radius(p, surface);
    for _ in 0..50 {
        r = contact_orbit_radius(p, surface - slip);
        let mu_n = p.friction_coefficient * p.linear_stiffness * (r - p.clearance);
        slip = p.amb_damping * surface * p.slip_regularisation
            / (mu_n + p.amb_damping * p.slip_regularisation);
    }
    (r, slip)
}

/// The tolerance of the rolling-whip runs.
const ROLLING_RTOL: f64 = 1e-10;

/// Row 21's start: row 10's slipping backward dry whip (radius A c, whirl -W ω_n), 1 % faster.
/// At Ω = 50 rad/s it slips forward (v_s = R Ω + v_t = 0.485 - 0.309 m/s > 0); the orbit is
/// unstable (row 10) and the 1 % excess makes the friction outgrow the AMB damping.
fn rolling_whip_start(p: Parameters) -> Simulation {
    let wn = p.natural_frequency();
    let (w, a) = dry_whip(&p);
    let r = p.clearance * a;
    simulation(
        p,
        inputs(ROLLING_OMEGA, true),
        ROLLING_RTOL,
        rotor_state(r, 0.0, 0.0, -1.01 * w * wn * r),
    )
}

/// Row 21, rolling dry whip: fixed race, prescribed Ω = 50 rad/s, stick–slip law. Rolling on a
/// fixed race means v_s = v_t + R Ω = 0, so ψ' = v_t / r = -R Ω / r, and a circular rolling orbit
/// needs m r ψ'² = k1 r + N, i.e. |ψ'| > ω_n, with the tangential force f = d1 R Ω (the AMB
/// damping of the whirl) within μ N. Here r = 1.05700 c (δ = 0.057 c, N = 1710 N),
/// ψ' = -1.78496 ω_n, f = 48.5 N against μ N = 171 N.
///
/// Run: the rotor starts 1 % faster than row 10's slipping whip; the whirl speeds up until v_s
/// reaches 0 at t = 0.0258 s and sticks (the only event). The rolling orbit is stable: with
/// v_t held at -R Ω only the radial motion is free, m r'' = m (RΩ)²/r - k1 r - kc (r - c) - d1 r',
/// so the radial ringing left by the stick decays at d1/(2m) = 14.88 1/s (measured from the
/// envelope over 0.1–0.15 s and 0.3–0.35 s: 14.889 1/s, asserted to 1 %), and the stick holds
/// throughout. At t = 1 s: r and ψ' against the orbit to 1e-8 rel (measured 4.1e-10 and
/// 3.5e-9), the friction force d1 R Ω to 1e-6 rel (measured 1.6e-7), no friction heat since
/// the stick (exactly). v_s = 0 is an invariant of the sticking flow that the Runge–Kutta steps
/// do not conserve exactly: with f* aiming at v_s' = 0 alone it drifted by about 40 rtol R Ω per
/// second of rolling (3.9e-9 R Ω after 1 s at rtol 1e-10); f* now aims at v_s' = -λ v_s
/// (`STICK_DRIFT_RATE`), and the slip stays at the integrator's tolerance instead of
/// growing: measured with DOP853 (the default), the largest |v_s| over the samples is
/// 1.6e-11 R Ω and at 1 s 1.8e-11 R Ω; with DOPRI5, whose steps are shorter, 4.0e-12 R Ω over the samples and
/// 2.2e-12 R Ω at 1 s. Asserted: |v_s| ≤ rtol R Ω = 1e-10 R Ω at every sample and at 1 s
/// (v_s = v_t + R Ω is a difference of velocities each accurate to rtol; docs/model.md row 21
/// asks for 1e-8 R Ω), which the uncorrected drift exceeds 39 times at 1 s.
///
/// The same run with the regularised law settles instead on an orbit that slips by
/// v_s = d1 R Ω v_ε / (μ N + d1 v_ε) ≈ 0.284 v_ε (`regularised_rolling_orbit`), whirls slower by
/// about v_s / r and heats at f v_s: measured at t = 0.4 s, v_s = 2.8387e-4, 2.8362e-5,
/// 2.8352e-6 m/s (ratios 10.009 and 10.003; the formula's are 10.009 and 10.001: the
/// v_ε-dependent state of the regularised law), heat rate 1.3760e-2, 1.3755e-3, 1.3755e-4 W,
/// ψ' shifted from the rolling -R Ω / r by 5.0e-4 rel at v_ε = 1e-3. Asserted: v_s against the
/// formula to 1e-3 (measured 1e-8, 3e-5, 2.8e-4: the radial ringing that is left at 0.4 s), the
/// heat rate over 0.3–0.4 s to 1e-4 (measured at most 5.7e-6), ψ' to 2e-5 (5.2e-6), and the
/// ratios of v_s within 1 % of 10 per decade.
#[test]
fn row_21_rolling_dry_whip() {
    let p = rolling_whip_params(
        FrictionModel::StickSlip,
        Parameters::default().slip_regularisation,
    );
    let wn = p.natural_frequency();
    let surface = p.contact_radius * ROLLING_OMEGA;
    let r_roll = contact_orbit_radius(&p, surface);
    let whirl_roll = -surface / r_roll;
    let n_roll = p.linear_stiffness * (r_roll - p.clearance);
    let f_roll = p.amb_damping * surface;
    assert!(whirl_roll.abs() > wn, "a rolling orbit needs |ψ'| > ω_n");
    assert!(
        f_roll < p.friction_coefficient * n_roll,
        "rolling needs d1 R Ω ≤ μ N"
    );
    assert_abs(r_roll / p.clearance, 1.05700, 5e-6, "rolling radius / c");
    assert_abs(whirl_roll / wn, -1.78496, 5e-6, "rolling whirl / ω_n");

    let mut sim = rolling_whip_start(p);
    assert!(sim.system().mode.in_contact && !sim.outputs().sticking);
    assert!(sim.outputs().slip_velocity > 0.0, "starts slipping forward");
    sim.advance_to(0.1).expect("integrates");
    let events: Vec<_> = sim.system().events_since(0).collect();
    assert!(
        events.len() == 1 && events[0].kind == ContactEventKind::Stick,
        "the whip speeds up into rolling: {events:?}"
    );
    let heat = sim.quadratures()[quadrature::FRICTION_HEAT];
    let mut envelope = [0.0_f64; 2];
    let mut largest_slip = 0.0_f64;
    for (window, start) in [0.1, 0.3].into_iter().enumerate() {
        sim.advance_to(start).expect("integrates");
        for k in 0..5000 {
            sim.advance_to(start + 1e-5 * k as f64).expect("integrates");
            let out = sim.outputs();
            assert!(
                out.sticking && sim.system().mode.sticking,
                "rolls at {}",
                sim.time()
            );
            largest_slip = largest_slip.max(out.slip_velocity.abs());
            assert_eq!(
                sim.quadratures()[quadrature::FRICTION_HEAT],
                heat,
                "no heat while rolling"
            );
            envelope[window] = envelope[window].max((radius(&sim) - r_roll).abs());
        }
    }
    eprintln!(
        "row 21: largest |v_s| over the samples {:.2e} R Ω",
        largest_slip / surface
    );
    assert!(
        largest_slip <= ROLLING_RTOL * surface,
        "{largest_slip:e} m/s"
    );
    let decay = (envelope[0] / envelope[1]).ln() / 0.2;
    assert_rel(
        decay,
        p.amb_damping / (2.0 * p.mass),
        1e-2,
        "radial decay rate d1/(2m)",
    );
    sim.advance_to(1.0).expect("integrates");
    assert_eq!(
        sim.system().events_since(0).count(),
        1,
        "still the one stick"
    );
    let out = sim.outputs();
    assert!(out.sticking && sim.system().mode.sticking);
    eprintln!(
        "row 21: |v_s| at 1 s {:.2e} R Ω",
        out.slip_velocity.abs() / surface
    );
    assert!(
        out.slip_velocity.abs() <= ROLLING_RTOL * surface,
        "v_s = {:e}",
        out.slip_velocity
    );
    assert_rel(radius(&sim), r_roll, 1e-8, "rolling radius");
    assert_rel(out.whirl_speed, whirl_roll, 1e-8, "ψ' = -R Ω / r");
    assert_rel(out.friction_force, f_roll, 1e-6, "rolling friction d1 R Ω");
    assert_eq!(sim.quadratures()[quadrature::FRICTION_HEAT], heat);

    let mut slips = Vec::new();
    for v in [1e-3, 1e-4, 1e-5] {
        let p = rolling_whip_params(FrictionModel::Regularised, v);
        let (r_eq, slip_eq) = regularised_rolling_orbit(&p);
        let mut reg = rolling_whip_start(p);
        reg.advance_to(0.3).expect("integrates");
        let heat_before = reg.quadratures()[quadrature::FRICTION_HEAT];
        reg.advance_to(0.4).expect("integrates");
        let out = reg.outputs();
        let heat_rate = (reg.quadratures()[quadrature::FRICTION_HEAT] - heat_before) / 0.1;
        let what = |q: &str| format!("v_ε = {v:e}: {q}");
        assert_rel(
            out.slip_velocity,
            slip_eq,
            1e-3,
            &what("slip of the regularised orbit"),
        );
        assert_rel(
            heat_rate,
            p.amb_damping * (surface - slip_eq) * slip_eq,
            1e-4,
            &what("heat rate f v_s"),
        );
        assert_rel(
            out.whirl_speed,
            (slip_eq - surface) / r_eq,
            2e-5,
            &what("whirl speed"),
        );
        slips.push(out.slip_velocity);
    }
    for k in 0..2 {
        assert_rel(slips[k] / slips[k + 1], 10.0, 1e-2, "slip ∝ v_ε");
    }
}

/// Parameters of the grazing stick: the rotor swinging in the bottom of a fixed race (AMB off,
/// g = 9.81, e = 0, Hertz contact, μ = 0.015), stick–slip law.
fn swing_params() -> Parameters {
    Parameters {
        gravity: 9.81,
        eccentricity: 0.0,
        bearing: BearingParameters {
            friction_model: FrictionModel::StickSlip,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    }
}

/// At rest at the bottom of the race, pressed in by its weight.
fn swing_start(p: &Parameters) -> State {
    let delta = (p.mass * p.gravity / p.hertz_stiffness).powf(2.0 / 3.0);
    rotor_state(0.0, -(p.clearance + delta), 0.0, 0.0)
}

fn swing_settings(max_step: f64) -> SolverSettings {
    SolverSettings {
        rtol: 1e-10,
        max_step,
        ..SolverSettings::default()
    }
}

/// v_t' of the simulation's current state, from the right-hand side.
fn tangential_acceleration(sim: &Simulation) -> f64 {
    let (mut dydt, mut dqdt) = ([0.0; state::COUNT], [0.0; quadrature::COUNT]);
    let y = *sim.state();
    sim.system()
        .derivatives(sim.time(), &y, &mut dydt, &mut dqdt);
    let rel_accel = nalgebra::Vector2::new(dydt[state::VX], dydt[state::VY]);
    sim.system()
        .kinematics(&y)
        .tangential_acceleration(rel_accel)
}

/// The rotor system with the rate of the slip event function hidden (reported as 0), so that
/// the integrator can only see a change of the sign of v_s between the ends of a step; it also
/// records v_s at every step end (`observe`).
struct SignsOnly {
    sys: RotorSystem,
    step_ends: Vec<(f64, f64)>,
}

impl HybridSystem<{ state::COUNT }, { quadrature::COUNT }, { event::COUNT }> for SignsOnly {
    fn derivatives(
        &self,
        t: f64,
        y: &State,
        dydt: &mut State,
        dqdt: &mut [f64; quadrature::COUNT],
    ) {
        self.sys.derivatives(t, y, dydt, dqdt)
    }
    fn event_functions(
        &self,
        t: f64,
        y: &State,
        dydt: &State,
        s: &mut [f64; event::COUNT],
        dsdt: &mut [f64; event::COUNT],
    ) {
        self.sys.event_functions(t, y, dydt, s, dsdt);
        dsdt[event::SLIP] = 0.0;
    }
    fn handle_event(&mut self, t: f64, y: &State, index: usize) {
        self.sys.handle_event(t, y, index)
    }
    fn evolving_states(&self) -> IndexSet {
        self.sys.evolving_states()
    }
    fn evolving_quadratures(&self) -> IndexSet {
        self.sys.evolving_quadratures()
    }
    fn observe(&mut self, t: f64, y: &State) {
        let v_t = self.sys.kinematics(y).tangential_velocity;
        let v_s = v_t + self.sys.params.contact_radius * self.sys.inputs.drive_speed.at(t);
        self.step_ends.push((t, v_s));
        self.sys.observe(t, y)
    }
}

/// A stick at a grazing zero of the slip speed, inside one integrator step. The rotor, released
/// at the bottom of a fixed race, slides forward (v_s = v_t + R Ω > 0) and swings like a
/// pendulum (ω ≈ √(g/c) = 181 rad/s) about the lean atan μ; the friction -μ N does not depend on
/// Ω while it slips, so neither does the motion. Its v_t is lowest, -V = -8.2159e-4 m/s, at
/// t_min = 8.770 ms (found from a run at Ω = 857 rad/s as the zero of v_t'). With R Ω = V (1 - ε),
/// ε = 1e-6, v_s dips to -ε V = -8.2e-10 m/s for only 2 √(2ε)/ω ≈ 1.6e-5 s (measured 1.58e-5 s
/// between the two zeros), while the steps (rtol 1e-10, solver.maxStep 1e-2 s, so the accuracy
/// sets them) are 3.6e-4 s long on average; the one across the dip is 3.0e-4 s.
///
/// At the first zero of v_s (t_c) the force to stick is -m v_t'(free) with v_t' still slightly
/// negative, within μ N: it sticks, and it slips again (forward) once |f*| reaches μ N, near
/// t_min. Checks:
/// - with the slip event's rate hidden (`SignsOnly`: sign checks at step ends only) the stick is
///   missed: one step spans the whole dip, v_s > 0 at every step end, no event;
/// - the event locator's grazing search finds the stick at t_c, the first zero of v_t + R Ω on
///   the Ω = 857 run (bisection on its dense output), and at the stick time of a run with
///   solver.maxStep = 1e-7 s (whose step ends see v_s < 0), each to 1e-7 s (measured 3e-9 and
///   1.7e-8 s; the time resolves a velocity error δv as δv / v_s', with v_s' = 2.1e-4 m/s² at
///   t_c); the Slip that ends it, 7.9e-6 s later, matches the fine run's to 1e-9 s (measured
///   1e-13 s).
#[test]
fn grazing_stick_inside_one_step_is_found() {
    let p = swing_params();
    let y0 = swing_start(&p);
    let run = |omega: f64, max_step: f64| {
        Simulation::new(p, inputs(omega, false), swing_settings(max_step), 0.0, y0)
            .expect("valid set-up")
    };
    let slipping = run(857.0, 1e-2);
    let t_min = time_of_sign_change(&slipping, 1e-3, 0.0175, |s| -tangential_acceleration(s));
    let v_min = {
        let mut at = slipping;
        at.advance_to(t_min).expect("integrates");
        at.system().kinematics(at.state()).tangential_velocity
    };
    let eps = 1e-6;
    let omega = -v_min * (1.0 - eps) / p.contact_radius;
    let surface = p.contact_radius * omega;
    let v_s = |s: &Simulation| s.system().kinematics(s.state()).tangential_velocity + surface;
    let t_c = time_of_sign_change(&slipping, 1e-3, t_min, v_s);
    let t_back = time_of_sign_change(&slipping, t_min + 1e-3, t_min, v_s);
    let dip = t_back - t_c;
    assert!(dip > 0.0 && dip < 3e-5, "v_s < 0 for {dip:e} s");

    // sign checks at the step ends only: the dip lies inside one step and is missed
    let nominals =
        rotor_aux_bearing::interface::state_nominals(p.clearance, p.amb_stiffness, p.mass);
    let mut nominal = [0.0; state::COUNT];
    nominal.copy_from_slice(&nominals[..state::COUNT]);
    let mut blind = SignsOnly {
        sys: RotorSystem::new(p, inputs(omega, false), &y0),
        step_ends: Vec::new(),
    };
    let mut integrator: Integrator<{ state::COUNT }, { quadrature::COUNT }, { event::COUNT }> =
        Integrator::new(
            swing_settings(1e-2),
            nominal,
            0.0,
            y0,
            [0.0; quadrature::COUNT],
        )
        .with_quadrature_nominal([nominals[nominals.len() - 1]; quadrature::COUNT]);
    integrator
        .advance_to(&mut blind, 0.0175)
        .expect("integrates");
    assert_eq!(blind.sys.event_total, 0, "no stick seen");
    assert!(
        blind.step_ends.iter().all(|&(_, v)| v > 0.0),
        "v_s > 0 at every step end"
    );
    let before = blind
        .step_ends
        .iter()
        .rev()
        .find(|e| e.0 < t_c)
        .expect("a step before")
        .0;
    let after = blind
        .step_ends
        .iter()
        .find(|e| e.0 > t_back)
        .expect("a step after")
        .0;
    assert!(
        blind
            .step_ends
            .iter()
            .all(|e| e.0 <= before || e.0 >= after)
            && after - before > 10.0 * dip,
        "one step [{before}, {after}] spans the dip [{t_c}, {t_back}]"
    );

    // the grazing search finds it; against a run with small steps
    let events = |max_step: f64| {
        let mut sim = run(omega, max_step);
        sim.advance_to(0.0175).expect("integrates");
        sim.system().events_since(0).collect::<Vec<_>>()
    };
    let (coarse, fine) = (events(1e-2), events(1e-7));
    for e in [&coarse, &fine] {
        let kinds: Vec<_> = e.iter().map(|e| e.kind).collect();
        assert_eq!(
            kinds,
            [ContactEventKind::Stick, ContactEventKind::Slip],
            "{e:?}"
        );
    }
    assert_abs(coarse[0].time, t_c, 1e-7, "stick at the first zero of v_s");
    assert_abs(
        coarse[0].time,
        fine[0].time,
        1e-7,
        "stick as with small steps",
    );
    assert_abs(
        coarse[1].time,
        fine[1].time,
        1e-9,
        "slip again as with small steps",
    );
    assert!(
        coarse[1].time - coarse[0].time < dip,
        "a short stick inside the dip"
    );
}

/// A jump of the drive speed from outside (an input set between communication steps) makes the
/// slip jump, and the stick–slip mode must follow it at once (`Simulation::set_inputs`
/// re-evaluates it as at a contact onset). The rotor rests on a fixed race at Ω = 857 rad/s,
/// slipping forward (v_s = R Ω); Ω is then set to -857 rad/s: v_s = -R Ω < 0, so it slips
/// backward, and the friction heats at f v_s = μ N R |Ω| > 0. With the old forward mode kept,
/// the friction would push along the slip and the "heat" rate would be -μ N R |Ω|. Over the next
/// 0.1 ms the rotor barely moves (|v_t| < 1e-3 R |Ω|), so the heat is μ N R |Ω| Δt to 1e-2 rel.
#[test]
fn a_drive_speed_jump_reverses_the_slip_mode() {
    let p = Parameters {
        bearing: BearingParameters {
            race_model: RaceModel::Fixed,
            ..spin_up_params(FrictionModel::StickSlip, 1e-3).bearing
        },
        ..spin_up_params(FrictionModel::StickSlip, 1e-3)
    };
    let mut sim = spin_up_start(p);
    sim.advance_to(1e-3).expect("integrates");
    assert!(sim.system().mode.in_contact && !sim.system().mode.slip_backward);
    let reversed = Inputs {
        drive_speed: Ramp::constant(-SPIN_UP_OMEGA),
        ..*sim.inputs()
    };
    sim.set_inputs(reversed);
    assert!(
        sim.system().mode.slip_backward && !sim.system().mode.sticking,
        "slips backward after the jump: {:?}",
        sim.system().mode
    );
    let heat = sim.quadratures()[quadrature::FRICTION_HEAT];
    let dt = 1e-4;
    sim.advance_to(1e-3 + dt).expect("integrates");
    let expected =
        p.friction_coefficient * resting_normal_force(&p) * p.contact_radius * SPIN_UP_OMEGA * dt;
    assert_rel(
        sim.quadratures()[quadrature::FRICTION_HEAT] - heat,
        expected,
        1e-2,
        "friction heat after the reversal, μ N R |Ω| Δt",
    );
}
