//! The checks of docs/model.md section 7 (rows 1–12 and 14), each at its stated tolerance.
//! Row 13 (communication-step independence) is tested through the FMU.

mod common;

use common::*;
use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::{BearingParameters, ContactEventKind, ContactLaw, Parameters, Ramp};
use rotor_aux_bearing::simulation::Simulation;

/// Row 1: free decay without contact: ω_n = 856.870 rad/s, ζ = 0.0173666, log decrement
/// Λ = 2πζ/√(1-ζ²) = 0.109134, each to 1e-6 relative.
#[test]
fn row_01_free_decay() {
    let p = Parameters {
        eccentricity: 0.0,
        ..Parameters::default()
    };
    let (wn, zeta) = (p.natural_frequency(), p.damping_ratio());
    // docs/model.md prints these to 6 significant digits: compare to half a unit in the last place.
    assert_abs(wn, 856.870, 5e-4, "ω_n from k1, m");
    assert_abs(zeta, 0.0173666, 5e-8, "ζ from d1, k1, m");
    let x0 = 0.5 * p.clearance;
    let sim = simulation(p, inputs(0.0, true), 1e-11, rotor_state(x0, 0.0, 0.0, 0.0));
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let period = TWO_PI / wd;

    // Log decrement from the displacement after 1..10 damped periods: x(kT_d) = x0 e^{-kΛ}.
    let decrement = TWO_PI * zeta / (1.0 - zeta * zeta).sqrt();
    assert_abs(decrement, 0.109134, 5e-7, "Λ from ζ (printed to 6 digits)");
    let mut probe = sim;
    for k in 1..=10 {
        probe.advance_to(k as f64 * period).unwrap();
        let measured = (x0 / probe.state()[state::X]).ln() / k as f64;
        assert_rel(
            measured,
            decrement,
            1e-6,
            &format!("log decrement over {k} periods"),
        );
    }

    // Natural frequency from the first zero crossing of x, at ω_d t = π - atan(√(1-ζ²)/ζ).
    let phase = std::f64::consts::PI - ((1.0 - zeta * zeta).sqrt() / zeta).atan();
    let t_zero = time_of_sign_change(&sim, 0.0, 0.5 * period, |s| s.state()[state::X]);
    let measured_wn = phase / t_zero / (1.0 - zeta * zeta).sqrt();
    assert_rel(measured_wn, wn, 1e-6, "ω_n from the zero crossing");
}

/// Row 2: linear unbalance response after 200 periods: X/c = (e/c)η²/√((1-η²)² + (2ζη)²)
/// = 0.042197 (η 0.55), 0.249194 (η 1.28); phase lag atan2(2ζη, 1-η²) = 1.569°, 176.016°;
/// the simulation against the formulas to 1e-5 relative, the formulas against docs/model.md's
/// printed values to their printed precision.
#[test]
fn row_02_linear_unbalance_response() {
    for (eta, amplitude, lag_deg) in [(0.55, 0.042197, 1.569), (1.28, 0.249194, 176.016)] {
        let p = Parameters::default();
        let zeta = p.damping_ratio();
        let formula = (p.eccentricity / p.clearance) * eta * eta
            / ((1.0 - eta * eta).powi(2) + (2.0 * zeta * eta).powi(2)).sqrt();
        assert_abs(formula, amplitude, 5e-7, "formula against docs/model.md");
        let omega = p.drive_speed_for(eta);
        let mut sim = simulation(
            p,
            inputs(omega, true),
            1e-10,
            rotor_state(0.0, 0.0, 0.0, 0.0),
        );
        sim.advance_to(200.0 * TWO_PI / omega).unwrap();
        assert_eq!(sim.outputs().contact_count, 0, "no contact at η = {eta}");
        let measured = radius(&sim) / p.clearance;
        assert_rel(measured, formula, 1e-5, &format!("X/c at η = {eta}"));
        let y = sim.state();
        let lag = (y[state::THETA] - y[state::Y].atan2(y[state::X]))
            .rem_euclid(TWO_PI)
            .to_degrees();
        let lag_formula = (2.0 * zeta * eta).atan2(1.0 - eta * eta).to_degrees();
        assert_abs(
            lag_formula,
            lag_deg,
            5e-4,
            "phase-lag formula against docs/model.md",
        );
        assert_rel(lag, lag_formula, 1e-5, &format!("phase lag at η = {eta}"));
    }
}

/// Restitution of a Hunt–Crossley impact: x_in - ln(1+x_in) = -x_out - ln(1-x_out),
/// x = 3/2 α v, e = x_out/x_in (solved here by bisection on x_out in (0, x_in)).
fn hunt_crossley_restitution(alpha: f64, v: f64) -> f64 {
    let x_in = 1.5 * alpha * v;
    let lhs = x_in - (1.0 + x_in).ln();
    let (mut lo, mut hi) = (0.0, x_in.min(1.0 - 1e-15));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        // g(x) = -x - ln(1-x) grows from 0 at x = 0.
        if -mid - (1.0 - mid).ln() < lhs {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi) / x_in
}

/// Row 3: Hunt–Crossley restitution (AMB off, no friction), α = 5 s/m:
/// e = 0.95237, 0.79920, 0.66296 at v = 0.01, 0.05, 0.1 m/s; 1e-4 absolute.
#[test]
fn row_03_hunt_crossley_restitution() {
    for (v, expected) in [(0.01, 0.95237), (0.05, 0.79920), (0.1, 0.66296)] {
        let p = impact_params();
        assert_abs(
            hunt_crossley_restitution(p.hunt_crossley_alpha, v),
            expected,
            1e-4,
            "restitution formula",
        );
        let start = p.clearance - 1e-6;
        let mut sim = simulation(
            p,
            inputs(0.0, false),
            1e-10,
            rotor_state(start, 0.0, v, 0.0),
        );
        run_until(&mut sim, 1e-4, 0.1, |s| {
            s.outputs().contact_count == 1 && !s.outputs().contact_active
        });
        let restitution = -sim.state()[state::VX] / v;
        assert_abs(
            restitution,
            expected,
            1e-4,
            &format!("restitution at v = {v} m/s"),
        );
    }
}

/// The onset and loss times of the first contact, from the event log.
fn first_contact_times(sim: &Simulation) -> (f64, f64) {
    let mut events = sim.system().events_since(0);
    let onset = events.next().expect("an onset");
    let loss = events.next().expect("a loss");
    assert_eq!(
        (onset.kind, loss.kind),
        (ContactEventKind::Onset, ContactEventKind::Loss)
    );
    (onset.time, loss.time)
}

/// A rotor launched 1 µm short of the race at speed `v` (AMB off, rtol 1e-10), run until its
/// first contact has ended: the start, the end, and the contact's onset and loss times.
fn first_impact(p: Parameters, v: f64) -> (Simulation, Simulation, f64, f64) {
    let start = rotor_state(p.clearance - 1e-6, 0.0, v, 0.0);
    let sim0 = simulation(p, inputs(0.0, false), 1e-10, start);
    let mut sim = sim0;
    run_until(&mut sim, 1e-4, 0.1, |s| {
        s.outputs().contact_count == 1 && !s.outputs().contact_active
    });
    let (onset, loss) = first_contact_times(&sim);
    (sim0, sim, onset, loss)
}

/// Largest penetration of the first impact: where the radial velocity turns negative.
fn impact_peak(sim: &Simulation, onset: f64, loss: f64) -> f64 {
    let t_peak = time_of_sign_change(sim, onset, loss, |s| s.state()[state::VX]);
    let mut probe = *sim;
    probe.advance_to(t_peak).unwrap();
    probe.outputs().penetration
}

/// Row 4: undamped Hertz impact (m = 3.36 kg, AMB off), v = 0.1 m/s:
/// δmax = (5 m v²/(4 kH))^{2/5} = 49.798 µm, duration 2.943275 δmax/v = 1465.70 µs,
/// Fmax = kH δmax^{1.5} = 843.40 N; 1e-4 relative.
#[test]
fn row_04_undamped_hertz_impact() {
    let p = Parameters {
        bearing: BearingParameters {
            hunt_crossley_alpha: 0.0,
            ..impact_params().bearing
        },
        ..impact_params()
    };
    let v: f64 = 0.1;
    let dmax = (5.0 * p.mass * v * v / (4.0 * p.hertz_stiffness)).powf(0.4);
    assert_rel(dmax, 49.798e-6, 1e-4, "δmax formula");
    assert_rel(2.943275 * dmax / v, 1465.70e-6, 1e-4, "duration formula");
    assert_rel(
        p.hertz_stiffness * dmax.powf(1.5),
        843.40,
        1e-4,
        "Fmax formula",
    );

    let (sim0, sim, onset, loss) = first_impact(p, v);
    assert_rel(loss - onset, 1465.70e-6, 1e-4, "impact duration");
    let peak = impact_peak(&sim0, onset, loss);
    assert_rel(peak, 49.798e-6, 1e-4, "δmax");
    assert_rel(p.hertz_stiffness * peak.powf(1.5), 843.40, 1e-4, "Fmax");
    // contact.Nmax is sampled at accepted steps and events (docs/interface.md), so it may fall
    // short of the true peak by the sampling error, never exceed it.
    let sampled = sim.outputs().peak_normal_force;
    let true_peak = p.hertz_stiffness * peak.powf(1.5);
    assert!(
        sampled <= true_peak * (1.0 + 1e-9),
        "Nmax {sampled} above the peak {true_peak}"
    );
    assert_rel(sampled, 843.40, 1e-3, "contact.Nmax output (sampled)");
}

/// Row 5: linear impact (AMB off): duration π√(m/kc) = 1821.0 µs for kc = 1e7,
/// Fmax = v√(m kc); 1e-4 relative.
#[test]
fn row_05_linear_impact() {
    let p = Parameters {
        bearing: BearingParameters {
            contact_law: ContactLaw::PiecewiseLinear,
            ..impact_params().bearing
        },
        ..impact_params()
    };
    let v: f64 = 0.1;
    let duration = std::f64::consts::PI * (p.mass / p.linear_stiffness).sqrt();
    assert_rel(duration, 1821.0e-6, 1e-4, "duration formula");
    let (sim0, sim, onset, loss) = first_impact(p, v);
    assert_rel(loss - onset, duration, 1e-4, "impact duration");
    let fmax = v * (p.mass * p.linear_stiffness).sqrt();
    let peak = impact_peak(&sim0, onset, loss);
    assert_rel(p.linear_stiffness * peak, fmax, 1e-4, "Fmax");
    assert_abs(
        -sim.state()[state::VX],
        v,
        1e-4 * v,
        "elastic rebound speed",
    );
}

/// Row 6: energy conservation with no damping, friction or unbalance over ~100 impacts:
/// relative drift ≤ 1e-6 over τ = 200.
#[test]
fn row_06_energy_conservation() {
    let p = Parameters {
        amb_damping: 0.0,
        bearing: BearingParameters {
            hunt_crossley_alpha: 0.0,
            ..impact_params().bearing
        },
        ..impact_params()
    };
    let wn = p.natural_frequency();
    // Launched off-centre so that the orbit bounces around the race.
    let v0 = 2.0 * p.clearance * wn;
    let mut sim = simulation(
        p,
        inputs(857.0, true),
        1e-10,
        rotor_state(0.0, 0.3 * p.clearance, v0, 0.2 * v0),
    );
    let e0 = sim.mechanical_energy();
    sim.advance_to(200.0 / wn).unwrap();
    let impacts = sim.outputs().contact_count;
    assert!(impacts >= 80, "expected ~100 impacts, got {impacts}");
    let drift = ((sim.mechanical_energy() - e0) / e0).abs();
    assert!(
        drift <= 1e-6,
        "energy drift {drift:.2e} over {impacts} impacts"
    );
}

/// Row 7: energy balance with everything on (AMB damping, Hunt–Crossley damping, friction,
/// unbalance): ΔE = W_unbalance - W_AMB - W_friction - W_contact, residual ≤ 1e-6 W_unbalance.
#[test]
fn row_07_energy_balance() {
    row_07_energy_balance_run(Parameters::default());
}

/// The larger root A of [(1-η²)A + N̂]² + [2ζηA + μN̂]² = (e/c)²η⁴ with N̂(A), and the
/// orbit phase lag φ: the steady full annular rub.
fn annular_rub(p: &Parameters, eta: f64) -> (f64, f64) {
    let zeta = p.damping_ratio();
    let n_hat = |a: f64| match p.contact_law {
        ContactLaw::Hertz => {
            p.hertz_stiffness * p.clearance.sqrt() / p.amb_stiffness * (a - 1.0).powf(1.5)
        }
        ContactLaw::PiecewiseLinear => p.linear_stiffness / p.amb_stiffness * (a - 1.0),
    };
    let residual = |a: f64| {
        let n = n_hat(a);
        ((1.0 - eta * eta) * a + n).powi(2)
            + (2.0 * zeta * eta * a + p.friction_coefficient * n).powi(2)
            - (p.eccentricity / p.clearance * eta * eta).powi(2)
    };
    // Scan down from a large radius to the first sign change (the larger root), then bisect.
    let mut hi = 3.0;
    let step = 1e-4;
    while residual(hi - step) > 0.0 {
        hi -= step;
        assert!(hi > 1.0, "no rub solution");
    }
    let mut lo = hi - step;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let a = 0.5 * (lo + hi);
    let n = n_hat(a);
    let phase =
        (2.0 * zeta * eta * a + p.friction_coefficient * n).atan2((1.0 - eta * eta) * a + n);
    (a, phase)
}

/// Start on the steady rub orbit (forward synchronous, radius A c, lag φ) and run it.
fn run_rub(p: Parameters, eta: f64, periods: f64) -> (f64, f64, Simulation) {
    let (a, phase) = annular_rub(&p, eta);
    let omega = p.drive_speed_for(eta);
    let r = a * p.clearance;
    let (x, y) = (r * (-phase).cos(), r * (-phase).sin());
    let sim0 = simulation(
        p,
        inputs(omega, true),
        1e-10,
        rotor_state(x, y, -omega * y, omega * x),
    );
    let mut sim = sim0;
    sim.advance_to(periods * TWO_PI / omega).unwrap();
    (a, omega, sim)
}

/// Mean radius and whirl ratio over `periods` periods, sampled 64 times per period.
fn orbit_means(sim: &mut Simulation, omega: f64, periods: usize) -> (f64, f64) {
    let dt = TWO_PI / omega / 64.0;
    let t0 = sim.time();
    let (mut r, mut w) = (0.0, 0.0);
    let n = periods * 64;
    for k in 1..=n {
        sim.advance_to(t0 + k as f64 * dt).unwrap();
        r += radius(sim) / sim.params().clearance;
        w += sim.outputs().whirl_ratio;
    }
    (r / n as f64, w / n as f64)
}

/// Rows 8 and 9: steady full annular rub radius (Hertz 1.03055 at η 1.0; kc = 1e7: 1.02222 at
/// η 1.0 and 1.22909 at η 1.28, started on the race), to 1e-4; forward synchronous whirl,
/// mean whirl ratio 1.0000 ± 1e-4.
#[test]
fn rows_08_09_full_annular_rub() {
    let linear = Parameters {
        bearing: BearingParameters {
            contact_law: ContactLaw::PiecewiseLinear,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    for (p, eta, expected) in [
        (Parameters::default(), 1.0, 1.03055),
        (linear, 1.0, 1.02222),
        (linear, 1.28, 1.22909),
    ] {
        let (a, omega, mut sim) = run_rub(p, eta, 100.0);
        assert_abs(a, expected, 1e-4, "rub radius from the algebraic equation");
        assert!(sim.outputs().contact_active, "still rubbing at η = {eta}");
        let (mean_radius, mean_whirl) = orbit_means(&mut sim, omega, 10);
        assert_abs(
            mean_radius,
            expected,
            1e-4,
            &format!("{:?} rub radius at η = {eta}", p.contact_law),
        );
        assert_abs(
            mean_whirl,
            1.0,
            1e-4,
            &format!("{:?} whirl ratio at η = {eta}", p.contact_law),
        );
        assert_eq!(sim.outputs().contact_count, 0, "the rub never lifted off");
    }
}

/// Row 10: slip dry whip (no unbalance, μ = 0.1, kc = 1e8), started on it in backward whirl:
/// |ψ'|/ω_n = W = ζ/μ + √(1 + ζ²/μ²) = 1.1886, radius 1/(1 - (W²-1)/κ) = 1.01029, measured
/// over t = 0.04–0.05 s (the orbit is unstable); 1e-4.
#[test]
fn row_10_backward_dry_whip() {
    let p = Parameters {
        eccentricity: 0.0,
        bearing: BearingParameters {
            friction_coefficient: 0.1,
            contact_law: ContactLaw::PiecewiseLinear,
            linear_stiffness: 1e8,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let wn = p.natural_frequency();
    let (w, a) = dry_whip(&p);
    assert_abs(w, 1.1886, 1e-4, "whip speed formula");
    assert_abs(a, 1.01029, 1e-4, "whip radius formula");
    let r = a * p.clearance;
    let mut sim = simulation(
        p,
        inputs(857.0, true),
        1e-12,
        rotor_state(r, 0.0, 0.0, -w * wn * r),
    );
    sim.advance_to(0.04).unwrap();
    let dt = 1e-5;
    for k in 1..=1000 {
        sim.advance_to(0.04 + k as f64 * dt).unwrap();
        let o = sim.outputs();
        assert!(o.backward_whirl, "backward whirl at t = {}", sim.time());
        assert_abs(o.whirl_speed / wn, -w, 1e-4, "whirl speed / ω_n");
        assert_abs(radius(&sim) / p.clearance, a, 1e-4, "whip radius");
    }
}

/// Row 12: time-varying Ω. θ' = Ω gives θ = Ω0 t + ½ Ω' t² for a linear ramp, and the Ω'
/// term makes F_u = -m d²/dt²[e (cos θ, sin θ)]: a free rotor (AMB off, no contact) keeps
/// x + e cos θ and y + e sin θ linear in time. Both to 1e-9 (relative to θ, and to e).
#[test]
fn row_12_time_varying_drive_speed() {
    let p = Parameters {
        eccentricity: 2.92e-5,
        ..Parameters::default()
    };
    let (omega0, slope) = (300.0, 2.0e4); // rad/s and rad/s² (a fast run-up)
    let drive = Ramp {
        value: omega0,
        slope,
        t_ref: 0.0,
    };
    let inputs = rotor_aux_bearing::model::Inputs {
        drive_speed: drive,
        amb_active: false,
        ..Default::default()
    };
    let mut sim = simulation(p, inputs, 1e-11, rotor_state(0.0, 0.0, 0.0, 0.0));
    let e = p.eccentricity;
    // u = x + e cos θ: u(0) = e, u'(0) = vx(0) - e Ω0 sin 0 = 0;  w = y + e sin θ: w(0) = 0, w'(0) = e Ω0.
    for k in 1..=100 {
        let t = k as f64 * 2e-4;
        sim.advance_to(t).unwrap();
        let y = sim.state();
        let theta = omega0 * t + 0.5 * slope * t * t;
        assert_abs(
            y[state::THETA],
            theta,
            1e-9 * theta,
            "θ against the closed-form phase",
        );
        assert_abs(
            y[state::X] + e * theta.cos(),
            e,
            1e-9 * e,
            "x + e cos θ stays constant",
        );
        assert_abs(
            y[state::Y] + e * theta.sin(),
            e * omega0 * t,
            1e-9 * e,
            "y + e sin θ grows linearly",
        );
        assert_eq!(sim.outputs().contact_count, 0);
    }
}

/// Row 14: η = 0.55 from rest and from a start on the race: no contact after the transient,
/// stroboscopic radius 0.042197 (1e-5 relative).
#[test]
fn row_14_no_contact_at_eta_055() {
    let p = Parameters::default();
    let omega = p.drive_speed_for(0.55);
    let period = TWO_PI / omega;
    let starts = [
        rotor_state(0.0, 0.0, 0.0, 0.0),
        rotor_state(p.clearance + 1e-6, 0.0, 0.0, 0.0),
    ];
    for start in starts {
        let mut sim = simulation(p, inputs(omega, true), 1e-10, start);
        sim.advance_to(150.0 * period).unwrap();
        let contacts_after_transient = sim.outputs().contact_count;
        for k in 151..=200 {
            sim.advance_to(k as f64 * period).unwrap();
            assert_rel(
                radius(&sim) / p.clearance,
                0.042197,
                1e-5,
                "stroboscopic radius",
            );
        }
        assert_eq!(
            sim.outputs().contact_count,
            contacts_after_transient,
            "no contact after the transient"
        );
        assert!(!sim.outputs().contact_active);
    }
}
