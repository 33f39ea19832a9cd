//! docs/model.md section 8.4 rows 15, 16, 17 and 20: the rotor's spin as a state
//! (`drive.mode = torque`, section 8.3).

mod common;

use common::*;
use rotor_aux_bearing::model::system::{quadrature, state};
use rotor_aux_bearing::model::{
    BearingParameters, DriveMode, FrictionModel, Inputs, Mount, Parameters, RaceModel, Ramp, State,
};
use rotor_aux_bearing::simulation::Simulation;

/// Torque mode with the constant drive torque `torque` (N m) and the AMB on or off.
fn torque_inputs(torque: f64, amb_active: bool) -> Inputs {
    Inputs {
        drive_torque: Ramp::constant(torque),
        amb_active,
        ..Inputs::default()
    }
}

/// A rotor state with the given position and velocity and the spin Ω (rad/s).
fn spinning(x: f64, y: f64, vx: f64, vy: f64, omega: f64) -> State {
    let mut s = rotor_state(x, y, vx, vy);
    s[state::OMEGA] = omega;
    s
}

/// Row 15, free spin: torque mode, T = 0, no damping (amb.d = 0), no contact, unbalance on
/// (e = 2.92e-5 m), I_p = 1e-6 kg m² (so that spin and whirl visibly exchange energy),
/// started at the centre at rest with η0 = 0.5. Nothing supplies or dissipates energy, so E of
/// docs/model.md 8.3 stays constant: to 1e-8 relative over 0.2 s (docs/model.md row 15; rtol
/// 1e-11). The exchange is real: the spin changes by far more than that tolerance allows.
#[test]
fn row_15_free_spin_conserves_energy() {
    let p = Parameters {
        drive_mode: DriveMode::Torque,
        amb_damping: 0.0,
        polar_inertia: 1e-6,
        ..Parameters::default()
    };
    let omega0 = p.drive_speed_for(0.5);
    let mut sim = simulation(
        p,
        torque_inputs(0.0, true),
        1e-11,
        spinning(0.0, 0.0, 0.0, 0.0, omega0),
    );
    let e0 = sim.energy_balance().energy;
    let (mut worst, mut spin_range) = (0.0f64, (omega0, omega0));
    for k in 1..=400 {
        sim.advance_to(0.2 * k as f64 / 400.0).unwrap();
        let b = sim.energy_balance();
        worst = worst.max(((b.energy - e0) / e0).abs());
        // the balance's residual is the same drift (no works, no dissipation)
        assert!((b.residual - (b.energy - e0)).abs() <= 1e-12 * e0);
        let omega = sim.state()[state::OMEGA];
        spin_range = (spin_range.0.min(omega), spin_range.1.max(omega));
    }
    assert_eq!(sim.outputs().contact_count, 0, "no contact");
    assert!(worst <= 1e-8, "E drifts by {worst:.3e} relative");
    let exchange = (spin_range.1 - spin_range.0) / omega0;
    assert!(exchange > 1e-4, "the spin changes by {exchange:.3e} only");
    eprintln!("row 15: E drift {worst:.3e} rel; spin range {exchange:.4e} of Omega0");
}

/// N = m g / √(1 + μ²): the rotor resting on the race leans by atan μ, so that N and the
/// friction μ N together carry its weight.
fn resting_normal_force(p: &Parameters) -> f64 {
    let mu = p.friction_coefficient;
    p.mass * p.gravity / (1.0 + mu * mu).sqrt()
}

/// The rotor at rest on the race at the lean atan μ (Hertz penetration of N), spinning at Ω.
fn resting(p: &Parameters, omega: f64) -> State {
    let mu = p.friction_coefficient;
    let delta = (resting_normal_force(p) / p.hertz_stiffness).powf(2.0 / 3.0);
    let (sin_a, cos_a) = (-mu / (1.0 + mu * mu).sqrt(), 1.0 / (1.0 + mu * mu).sqrt());
    let r = p.clearance + delta;
    spinning(r * sin_a, -r * cos_a, 0.0, 0.0, omega)
}

/// Row 17, spin-down on a fixed race: torque mode, T = 0, AMB off, g = 9.81, e = 0, the rotor
/// resting on the race (at the lean atan μ) and spinning at 857 rad/s. It slips, so the friction
/// μ N acts at the radius R: I_p Ω' = -μ N R with N = m g / √(1 + μ²) (docs/model.md row 17,
/// 1e-3 rel; rtol 1e-10). Ω' is measured over 0.1 s (about 0.5 rad/s of spin-down) by a
/// straight-line fit.
#[test]
fn row_17_spin_down_on_a_fixed_race() {
    let p = Parameters {
        drive_mode: DriveMode::Torque,
        gravity: 9.81,
        eccentricity: 0.0,
        ..Parameters::default()
    };
    let omega0 = 857.0;
    let mut sim = simulation(p, torque_inputs(0.0, false), 1e-10, resting(&p, omega0));
    assert!(sim.system().mode.in_contact && !sim.system().mode.sticking);
    let expected =
        -p.friction_coefficient * resting_normal_force(&p) * p.contact_radius / p.polar_inertia;
    let (mut st, mut so, mut stt, mut sto, n) = (0.0, 0.0, 0.0, 0.0, 100);
    for k in 1..=n {
        let t = 0.1 * k as f64 / n as f64;
        sim.advance_to(t).unwrap();
        let omega = sim.state()[state::OMEGA];
        (st, so, stt, sto) = (st + t, so + omega, stt + t * t, sto + t * omega);
    }
    let n = n as f64;
    let slope = (n * sto - st * so) / (n * stt - st * st);
    assert_eq!(sim.outputs().contact_count, 0, "it stays on the race");
    assert_rel(slope, expected, 1e-3, "Omega'");
    eprintln!(
        "row 17: Omega' = {slope:.9e} rad/s2, expected {expected:.9e}, rel {:.2e}",
        (slope / expected - 1.0).abs()
    );
}

/// Row 20's run: torque mode with a constant drive torque, rotating race, compliant mount,
/// Hertz contact, the friction law `friction_model`, unbalance, AMB on (spring and damper)
/// with an external force input, gravity; released at x = 0.9 c at η = 1 (rubbing contacts
/// follow), 0.06 s (about eight revolutions), rtol 1e-10.
fn row_20_run(friction_model: FrictionModel) -> Simulation {
    let p = Parameters {
        drive_mode: DriveMode::Torque,
        gravity: 9.81,
        bearing: BearingParameters {
            race_model: RaceModel::Rotating,
            mount: Mount::Compliant,
            friction_model,
            friction_coefficient: 0.1,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let inputs = Inputs {
        amb_force: [Ramp::constant(20.0), Ramp::constant(-5.0)],
        ..torque_inputs(0.05, true)
    };
    let omega0 = p.drive_speed_for(1.0);
    let mut sim = simulation(
        p,
        inputs,
        1e-10,
        spinning(0.9 * p.clearance, 0.0, 0.0, 0.0, omega0),
    );
    sim.advance_to(0.06).unwrap();
    sim
}

/// Row 20, the energy balance with everything on (see `row_20_run`), both friction laws:
/// E - E0 = ∫ T Ω + ∫ F_in · v - (AMB, mount, contact damping, friction heat, race drag), the
/// residual within 1e-6 of the largest term (docs/model.md row 20). The terms of the balance
/// are the change of E and the works and dissipations (E itself holds ½ I_p Ω², 367 J, whose
/// size says nothing about the balance: the potential's zero is arbitrary).
#[test]
fn row_20_energy_balance_with_everything_on() {
    for friction_model in [FrictionModel::StickSlip, FrictionModel::Regularised] {
        let sim = row_20_run(friction_model);
        let q = *sim.quadratures();
        let b = sim.energy_balance();
        let out = sim.outputs();
        assert!(out.contact_count > 0, "the run must include contacts");
        assert!(
            q[quadrature::FRICTION_HEAT] > 0.0
                && q[quadrature::CONTACT_DAMPING] > 0.0
                && q[quadrature::RACE_DRAG] > 0.0
                && q[quadrature::MOUNT_DAMPING] > 0.0
                && q[quadrature::AMB_DAMPING] > 0.0,
            "every dissipation is active: {q:?}"
        );
        let largest = b.largest_term();
        assert!(
            b.residual.abs() <= 1e-6 * largest,
            "{friction_model:?}: residual {:.3e} J against the largest term {largest:.3e} J ({b:?})",
            b.residual
        );
        assert_eq!(out.energy_residual, b.residual);
        eprintln!(
            "row 20 {friction_model:?}: residual {:.3e} J, largest term {largest:.4e} J, ratio {:.2e}; balance {b:?}; contacts {}",
            b.residual,
            b.residual.abs() / largest,
            out.contact_count
        );
    }
}

/// Row 16's set-up: torque mode with the constant torque `torque`, AMB on, e = 2.92e-5 m,
/// I_p = 1e-4 kg m² (a tenth of Table 1's, so that the run-up takes seconds, not tens of
/// seconds), a clearance of 2 mm so that the resonant orbit (e/2ζ = 0.84 mm) does not touch,
/// started at the centre at rest spinning at 0.6 ω_n; rtol 1e-8.
fn sommerfeld_run(torque: f64) -> (Parameters, Simulation) {
    let p = Parameters {
        drive_mode: DriveMode::Torque,
        polar_inertia: 1e-4,
        bearing: BearingParameters {
            clearance: 2e-3,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let omega0 = 0.6 * p.natural_frequency();
    let sim = simulation(
        p,
        torque_inputs(torque, true),
        1e-8,
        spinning(0.0, 0.0, 0.0, 0.0, omega0),
    );
    (p, sim)
}

/// The steady unbalance orbit's radius A(η) = e η² / √((1 - η²)² + (2ζη)²) (row 2) and the
/// torque that holds the spin there, T(η) = d1 Ω A²: the power d1 |v|² = d1 A² Ω² that the
/// AMB damper takes from the whirl, which the spin must supply.
fn steady_torque(p: &Parameters, eta: f64) -> (f64, f64) {
    let zeta = p.damping_ratio();
    let a = p.eccentricity * eta * eta
        / ((1.0 - eta * eta).powi(2) + (2.0 * zeta * eta).powi(2)).sqrt();
    (a, p.amb_damping * p.drive_speed_for(eta) * a * a)
}

/// Row 16, the Sommerfeld effect. The torque the whirl takes at a steady speed,
/// T(η) = d1 Ω A(η)² (`steady_torque`), peaks near η = 1 at T_max = 0.0606 N m (d1 ω_n
/// (e/2ζ)²). A constant drive torque below T_max cannot pass: T = 0.02 N m accelerates the
/// spin from 0.6 ω_n until the resonance takes all of it, and the rotor stalls where
/// T(η) = 0.02, η* = 0.9768 (bisection on the rising branch), with the orbit grown to
/// A(η*) = 0.49 mm (from 0.02 mm). The circular orbit at constant Ω is an exact solution, so
/// the run settles on it (time constant about 0.1 s): after 3.5 s the spin is within 1e-7 of
/// η* ω_n and has stopped rising (by less than 1e-6 ω_n over the last 0.5 s), the orbit
/// within 1e-5 of A(η*) (measured 1.5e-9 and 3.5e-7). A torque above T_max (0.08 N m)
/// passes the resonance: above 1.4 ω_n after 1 s, and the orbit shrinks again past it (below
/// a tenth of its peak). docs/model.md row 16.
#[test]
fn row_16_sommerfeld_capture_and_passage() {
    let (p, _) = sommerfeld_run(0.0);
    let wn = p.natural_frequency();
    // T_max and the stall point of T = 0.02 N m on the rising branch (η < the peak)
    let peak = (0..=4000)
        .map(|k| 0.9 + 0.2 * k as f64 / 4000.0)
        .max_by(|a, b| steady_torque(&p, *a).1.total_cmp(&steady_torque(&p, *b).1))
        .unwrap();
    let t_max = steady_torque(&p, peak).1;
    assert!((t_max - 0.0606).abs() < 5e-4, "T_max = {t_max}");
    let small = 0.02;
    let (mut lo, mut hi) = (0.6, peak);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if steady_torque(&p, mid).1 < small {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let eta_stall = 0.5 * (lo + hi);
    let (a_stall, _) = steady_torque(&p, eta_stall);
    assert!((eta_stall - 0.9768).abs() < 5e-5, "eta* = {eta_stall}");

    // too little torque: captured below the resonance, the orbit grown
    let (_, mut sim) = sommerfeld_run(small);
    let (mut max_eta, mut spin_at_3s, r_start) = (0.0f64, 0.0, {
        sim.advance_to(0.1).unwrap();
        radius(&sim)
    });
    for k in 2..=35 {
        sim.advance_to(0.1 * k as f64).unwrap();
        max_eta = max_eta.max(sim.state()[state::OMEGA] / wn);
        if k == 30 {
            spin_at_3s = sim.state()[state::OMEGA];
        }
    }
    let omega = sim.state()[state::OMEGA];
    assert!(max_eta < 1.0, "the spin passed the resonance: {max_eta}");
    assert_rel(omega / wn, eta_stall, 1e-7, "stall speed / omega_n");
    assert!(
        (omega - spin_at_3s).abs() < 1e-6 * wn,
        "still accelerating: {} rad/s over the last 0.5 s",
        omega - spin_at_3s
    );
    assert_rel(radius(&sim), a_stall, 1e-5, "orbit at the stall");
    assert!(radius(&sim) > 10.0 * r_start, "the orbit grows");
    assert_eq!(sim.outputs().contact_count, 0);
    eprintln!(
        "row 16: T = {small}: eta {:.6} (eta* {eta_stall:.6}, rel {:.1e}), orbit {:.4e} m (A* {a_stall:.4e}, rel {:.1e}), from {r_start:.3e} m",
        omega / wn,
        (omega / wn / eta_stall - 1.0).abs(),
        radius(&sim),
        (radius(&sim) / a_stall - 1.0).abs()
    );

    // enough torque: through the resonance
    let large = 0.08;
    assert!(large > t_max);
    let (_, mut sim) = sommerfeld_run(large);
    let mut peak_radius = 0.0f64;
    for k in 1..=100 {
        sim.advance_to(0.01 * k as f64).unwrap();
        peak_radius = peak_radius.max(radius(&sim));
    }
    let omega = sim.state()[state::OMEGA];
    assert!(
        omega > 1.4 * wn,
        "T = {large}: Omega = {} omega_n",
        omega / wn
    );
    assert!(
        radius(&sim) < 0.1 * peak_radius,
        "the orbit shrinks past the resonance"
    );
    assert_eq!(sim.outputs().contact_count, 0);
    eprintln!(
        "row 16: T = {large}: eta {:.3} after 1 s, peak orbit {peak_radius:.3e} m, now {:.3e} m",
        omega / wn,
        radius(&sim)
    );
}

/// The sticking force f* in torque mode (docs/model.md 8.2 with the slope of the 3×3 system of
/// 8.3): with the contact sticking, the right-hand side must give v_s' = -λ v_s
/// (`STICK_DRIFT_RATE`) exactly, up to rounding (1e-9 of the largest term of v_s'), whatever
/// the state: unbalance on (so the m e terms couple spin and translation), the normal force's
/// torque about the mass centre, a compliant mount, a rotating race, an external force, a drive
/// torque, gravity, several phases θ and slip speeds.
#[test]
fn sticking_force_holds_the_slip_in_torque_mode() {
    use rotor_aux_bearing::model::contact::slip_acceleration;
    use rotor_aux_bearing::model::system::STICK_DRIFT_RATE;
    use rotor_aux_bearing::model::{ContactMode, RotorSystem};
    use rotor_aux_bearing::solver::HybridSystem;
    for (k, (mount, race)) in [
        (Mount::Fixed, RaceModel::Fixed),
        (Mount::Compliant, RaceModel::Fixed),
        (Mount::Fixed, RaceModel::Rotating),
        (Mount::Compliant, RaceModel::Rotating),
    ]
    .into_iter()
    .enumerate()
    {
        let p = Parameters {
            drive_mode: DriveMode::Torque,
            eccentricity: 2e-4,
            polar_inertia: 1e-4,
            gravity: 9.81,
            bearing: BearingParameters {
                mount,
                race_model: race,
                ..Parameters::default().bearing
            },
            ..Parameters::default()
        };
        let inputs = Inputs {
            amb_force: [Ramp::constant(3.0), Ramp::constant(-7.0)],
            ..torque_inputs(0.3, true)
        };
        for theta in [0.3, 2.0, 4.1] {
            let c = p.clearance;
            let mut y = spinning(0.7 * c, -0.72 * c, 0.01, 0.02, 300.0 + 100.0 * k as f64);
            y[state::THETA] = theta;
            y[state::XB] = 1e-6;
            y[state::VYB] = -0.003;
            y[state::OMEGA_R] = 1200.0;
            let mut sys = RotorSystem::new(p, inputs, &y);
            assert!(sys.mode.in_contact);
            sys.mode = ContactMode {
                sticking: true,
                slip_backward: false,
                ..sys.mode
            };
            let (mut dydt, mut dqdt) = ([0.0; state::COUNT], [0.0; quadrature::COUNT]);
            sys.derivatives(0.0, &y, &mut dydt, &mut dqdt);
            let f = sys.forces(0.0, &y);
            let kin = sys.kinematics(&y);
            let rel = nalgebra::Vector2::new(
                dydt[state::VX] - dydt[state::VXB],
                dydt[state::VY] - dydt[state::VYB],
            );
            let race_surface = sys.race_surface(&y, Some(&dydt));
            let rate = slip_acceleration(&p, &kin, rel, dydt[state::OMEGA], race_surface);
            let v_s = f.contact.slip_velocity;
            let scale = rel.norm()
                + p.contact_radius * dydt[state::OMEGA].abs()
                + race_surface.acceleration.abs();
            let error = (rate + STICK_DRIFT_RATE * v_s).abs();
            assert!(
                error <= 1e-9 * scale,
                "{mount:?} {race:?} theta {theta}: v_s' = {rate:e}, -lambda v_s = {:e} (scale {scale:e})",
                -STICK_DRIFT_RATE * v_s
            );
            assert_eq!(f.contact.friction, sys.stick_force(0.0, &y));
            assert_eq!(dqdt[quadrature::FRICTION_HEAT], 0.0);
        }
    }
}

/// A spin-down on a rotating race that ends in rolling: torque mode, T = 0, AMB off,
/// g = 9.81, e = 0, the rotor resting on the race (lean atan μ) at 857 rad/s, the race at rest.
/// While slipping, I_p Ω' = -μ N R and J ω_r' = μ N R_r - T_d: the rotor slows and the race
/// spins up until R_r ω_r = R Ω, and there they stick (stick–slip law). Rolling, the pair turns
/// as one against the race's drag: with R Ω = R_r ω_r (the rotor's centre nearly at rest),
/// Ω' = -(R_r/R) T_d / (J + I_p (R_r/R)²). Checked: the stick at the t* where
/// R Ω(t) = R_r ω_r(t) of the slipping phase (1e-3 rel, as row 18; measured ~1e-5), v_s stays
/// 0 (1e-9 R Ω) with no friction heat for 0.1 s after it, and the mean Ω' over that time
/// matches the rolling rate to 1e-2 (measured 6.5e-4: the rotor swings on the race as in row
/// 18, v_t of a few 1e-4 m/s, which the mean does not fully cancel).
#[test]
fn spin_down_on_a_rotating_race_ends_in_rolling() {
    use rotor_aux_bearing::model::ContactEventKind;
    let p = Parameters {
        drive_mode: DriveMode::Torque,
        gravity: 9.81,
        eccentricity: 0.0,
        bearing: BearingParameters {
            race_model: RaceModel::Rotating,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let mut sim = simulation(p, torque_inputs(0.0, false), 1e-10, resting(&p, 857.0));
    sim.advance_to(0.5).unwrap();
    let stick = sim
        .system()
        .events_since(0)
        .find(|e| e.kind == ContactEventKind::Stick)
        .expect("the race catches up and sticks");
    // slipping: Ω = Ω0 - (μ N R / I_p) t, ω_r = (A/b)(1 - exp(-b t / J)), A = μ N R_r - T_c
    let mu_n = p.friction_coefficient * resting_normal_force(&p);
    let (j, b) = (p.race_inertia, p.race_drag_viscous);
    let a = mu_n * p.race_radius() - p.race_drag_coulomb;
    let gap = |t: f64| {
        p.contact_radius * (857.0 - mu_n * p.contact_radius / p.polar_inertia * t)
            - p.race_radius() * (a / b) * (1.0 - (-b * t / j).exp())
    };
    let t_star = time_of_zero(gap, 0.0, 1.0);
    assert_rel(stick.time, t_star, 1e-3, "stick time");
    let mut start = simulation(p, torque_inputs(0.0, false), 1e-10, resting(&p, 857.0));
    start.advance_to(stick.time + 0.01).unwrap();
    let (t0, omega0, heat0) = (
        start.time(),
        start.state()[state::OMEGA],
        start.quadratures()[quadrature::FRICTION_HEAT],
    );
    let mut drag_sum = 0.0;
    let n = 200;
    for k in 1..=n {
        start.advance_to(t0 + 0.1 * k as f64 / n as f64).unwrap();
        let out = start.outputs();
        assert!(out.sticking, "rolling at {}", start.time());
        assert!(out.slip_velocity.abs() <= 1e-9 * p.contact_radius * omega0);
        drag_sum += p.race_drag(start.state()[state::OMEGA_R]);
    }
    assert_eq!(start.quadratures()[quadrature::FRICTION_HEAT], heat0);
    let ratio = p.race_radius() / p.contact_radius;
    let expected =
        -ratio * (drag_sum / n as f64) / (p.race_inertia + p.polar_inertia * ratio * ratio);
    let measured = (start.state()[state::OMEGA] - omega0) / 0.1;
    assert_rel(measured, expected, 1e-2, "rolling Omega'");
    eprintln!(
        "rolling: stick at {:.6} s (t* {t_star:.6} s), Omega' {measured:.6e} (expected {expected:.6e}, rel {:.2e})",
        stick.time,
        (measured / expected - 1.0).abs()
    );
}

/// The zero of `f` in [lo, hi] (a sign change), by bisection.
fn time_of_zero(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let positive = f(lo) > 0.0;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == positive {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The balance closes across an AMB failure: the drop of a bearing designer's test, in torque
/// mode with the drive off (T = 0). Levitated and whirling at η = 1 with rubs (released at
/// 0.9 c), AMB and gravity on, then at 0.03 s `amb.active` goes off: the AMB spring's energy
/// ½ k1 |x|² leaves E at that instant, and `Simulation::set_inputs` books the jump into the
/// balance's reference (`RotorSystem::switch_to`). The residual stays within 1e-6 of the largest
/// term of the balance over the drop (0.03 s more), while the jump itself is far larger.
#[test]
fn the_balance_closes_across_an_amb_failure() {
    let p = Parameters {
        drive_mode: DriveMode::Torque,
        gravity: 9.81,
        ..Parameters::default()
    };
    let omega0 = p.drive_speed_for(1.0);
    let mut sim = simulation(
        p,
        torque_inputs(0.0, true),
        1e-10,
        spinning(0.9 * p.clearance, 0.0, 0.0, 0.0, omega0),
    );
    sim.advance_to(0.03).unwrap();
    let before = sim.energy_balance();
    let failed = Inputs {
        amb_active: false,
        ..*sim.inputs()
    };
    sim.set_inputs(failed);
    let after = sim.energy_balance();
    let jump = after.energy - before.energy;
    let y = sim.state();
    assert_rel(
        -jump,
        0.5 * p.amb_stiffness * (y[state::X].powi(2) + y[state::Y].powi(2)),
        1e-12,
        "the AMB spring's energy leaves E",
    );
    assert_eq!(
        after.residual,
        before.residual + (jump - (after.reference - before.reference))
    );
    sim.advance_to(0.06).unwrap();
    let b = sim.energy_balance();
    let largest = b.largest_term();
    assert!(sim.outputs().contact_count > 0);
    assert!(b.residual.abs() <= 1e-6 * largest, "{b:?}");
    assert!(jump.abs() > 1e3 * b.residual.abs());
    eprintln!(
        "AMB failure: jump {jump:.4e} J, residual {:.3e} J of the largest term {largest:.4e} J",
        b.residual
    );
}

/// The drive's failure mid-run (`Simulation::switch_to_torque_mode`, the drop study's torque
/// mode): speed mode with the AMB on, a rotating race on a compliant mount, stick–slip
/// friction (μ = 0.1), gravity and unbalance, released at 0.9 c at η = 1 (rubbing contacts);
/// at 0.03 s the drive switches to torque mode with T = 0. At the switch the spin state takes
/// drive.Omega, and the time, the rest of the state, the quadratures, the contact count and
/// the balance (E, its reference, its residual) are bit for bit those before (Ω is
/// continuous, so E does not jump). After it the friction decelerates the free spin, and the
/// balance closes to 1e-6 of its largest term at 0.06 s (row 20's tolerance), rtol 1e-10.
#[test]
fn switching_to_torque_mode_keeps_the_run_and_its_balance() {
    let p = Parameters {
        gravity: 9.81,
        bearing: BearingParameters {
            race_model: RaceModel::Rotating,
            mount: Mount::Compliant,
            friction_model: FrictionModel::StickSlip,
            friction_coefficient: 0.1,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let omega0 = p.drive_speed_for(1.0);
    let mut sim = simulation(
        p,
        Inputs {
            drive_speed: Ramp::constant(omega0),
            amb_active: true,
            ..Inputs::default()
        },
        1e-10,
        rotor_state(0.9 * p.clearance, 0.0, 0.0, 0.0),
    );
    sim.advance_to(0.03).unwrap();
    let (t, y, q) = (sim.time(), *sim.state(), *sim.quadratures());
    let (count, before) = (sim.outputs().contact_count, sim.energy_balance());
    assert!(count > 0, "the run must include contacts");
    sim.switch_to_torque_mode(Ramp::constant(0.0));
    assert_eq!(sim.params().drive_mode, DriveMode::Torque);
    assert_eq!(sim.inputs().drive_torque, Ramp::constant(0.0));
    assert_eq!(sim.time(), t);
    let mut expected = y;
    expected[state::OMEGA] = omega0;
    assert_eq!(*sim.state(), expected);
    assert_eq!(*sim.quadratures(), q);
    assert_eq!(sim.outputs().contact_count, count);
    assert_eq!(sim.energy_balance(), before);
    sim.advance_to(0.06).unwrap();
    let omega = sim.state()[state::OMEGA];
    assert!(omega < omega0, "the friction decelerates the spin: {omega}");
    assert!(sim.outputs().contact_count > count, "contacts go on");
    let b = sim.energy_balance();
    let largest = b.largest_term();
    assert!(
        b.residual.abs() <= 1e-6 * largest,
        "residual {:.3e} J against the largest term {largest:.3e} J ({b:?})",
        b.residual
    );
    eprintln!(
        "switch to torque mode: Omega {omega0:.3} -> {omega:.3} rad/s, residual {:.3e} J of {largest:.4e} J ({:.2e})",
        b.residual,
        b.residual.abs() / largest
    );
}
