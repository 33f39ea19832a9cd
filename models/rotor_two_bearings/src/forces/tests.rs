use nalgebra::Vector2;

use super::*;
use crate::state::{station, State, BETA_X, BETA_Y, VX, W_X, W_Y, X, Y};

/// Two equal and opposite forces at ±z make a pure couple: no net force, moment 2 z F about
/// the right axis.
#[test]
fn resultant_of_a_couple() {
    let f = Vector2::new(3.0, -2.0);
    let r = Resultant::of([
        StationForce { z: 0.1, force: f },
        StationForce { z: -0.1, force: -f },
    ]);
    assert_eq!(r.force, Vector2::zeros());
    // M_x = −Σ z F_y = −(0.1 (−2) + (−0.1)(2)) = 0.4, M_y = Σ z F_x = 0.1·3 + (−0.1)(−3) = 0.6.
    assert!((r.moment - Vector2::new(0.4, 0.6)).norm() < 1e-15, "{r:?}");
}

/// The AMB force is −k u(z) − d u'(z) at its own station: for a pure tilt β_y the spring
/// pushes x back by −k z β_y, and a pure rate ω_x moves y at −z ω_x.
#[test]
fn amb_force_at_its_station() {
    let amb = Amb {
        z: 0.1,
        stiffness: 1e6,
        damping: 50.0,
        active: true,
        actuator: crate::parameters::ACTUATOR,
    };
    let mut y: State = [0.0; crate::state::N];
    y[BETA_Y] = 1e-3;
    y[W_X] = 2.0;
    let f = amb_force(&amb, &station(&y, amb.z), Vector2::zeros());
    assert_eq!(f.z, 0.1);
    assert!((f.force - Vector2::new(-1e6 * 0.1 * 1e-3, -50.0 * (-0.1 * 2.0))).norm() < 1e-12);
    // A failed AMB keeps only its input.
    let off = Amb {
        active: false,
        ..amb
    };
    let input = Vector2::new(1.0, 2.0);
    assert_eq!(amb_force(&off, &station(&y, off.z), input).force, input);
}

/// A current-driven AMB (docs/two-planes.md section 11) pulls per axis with the planar
/// `Actuator::force` at the axis's displacement at its own station (a tilt β_y moves x by
/// z β_y, β_x moves y by −z β_x), plus its input; a failed one keeps only its input.
#[test]
fn actuator_force_at_its_station() {
    let amb = Amb {
        z: -0.1,
        stiffness: 0.0,
        damping: 0.0,
        active: true,
        actuator: crate::parameters::ACTUATOR,
    };
    let mut y: State = [0.0; crate::state::N];
    (y[BETA_Y], y[BETA_X]) = (1e-3, 2e-3);
    let at = station(&y, amb.z);
    let input = Vector2::new(1.0, -2.0);
    let f = actuator_force(&amb, &at, [0.5, -1.0], input);
    let a = &amb.actuator;
    let expected = Vector2::new(
        a.force(-0.1 * 1e-3, 0.5) + 1.0,
        a.force(0.1 * 2e-3, -1.0) - 2.0,
    );
    assert_eq!(f.z, -0.1);
    assert!(
        (f.force - expected).norm() < 1e-12 * expected.norm(),
        "{f:?}"
    );
    let off = Amb {
        active: false,
        ..amb
    };
    assert_eq!(actuator_force(&off, &at, [0.5, -1.0], input).force, input);
}

/// The station kinematics: u(z) = (x + z β_y, y − z β_x), u'(z) likewise with the rates.
#[test]
fn station_kinematics() {
    let mut y: State = [0.0; crate::state::N];
    (y[X], y[Y], y[VX], y[BETA_X], y[BETA_Y], y[W_Y]) = (1.0, 2.0, 3.0, 0.5, 0.25, 4.0);
    let s = station(&y, 2.0);
    assert_eq!(s.position, Vector2::new(1.0 + 2.0 * 0.25, 2.0 - 2.0 * 0.5));
    assert_eq!(s.velocity, Vector2::new(3.0 + 2.0 * 4.0, 0.0));
}

/// F_u = −m d²/dt² [e (cos θ, sin θ)] along θ(t) = Ω0 t + Ω' t²/2: the closed form against a
/// central second difference of the mass centre's offset (relative error of the difference
/// ~h², here below 1e-6).
#[test]
fn unbalance_force_is_minus_m_times_the_offset_acceleration() {
    let (m, e, omega0, omega_dot) = (3.36, 2.92e-5, 800.0, 5e3);
    let theta = |t: f64| omega0 * t + 0.5 * omega_dot * t * t;
    let offset = |t: f64| e * Vector2::new(theta(t).cos(), theta(t).sin());
    let (t, h) = (0.0123, 1e-6);
    let accel = (offset(t + h) - 2.0 * offset(t) + offset(t - h)) / (h * h);
    let f = unbalance_force(m, e, omega0 + omega_dot * t, omega_dot, theta(t));
    assert!((f + m * accel).norm() <= 1e-6 * f.norm(), "{f} {accel}");
}

/// The couple moment in components equals the complex form (I_t − I_p) χ (Ω² − iΩ') e^{iψ}
/// mapped by M_uy = Re, M_ux = −Im.
#[test]
fn couple_moment_components_match_the_complex_form() {
    let (d, chi, omega, omega_dot, psi) = (0.016, 1e-4, 900.0, -3e3, 0.7);
    let m = couple_unbalance_moment(d, chi, omega, omega_dot, psi);
    let (re, im) = {
        let (a, b) = (d * chi * omega * omega, -d * chi * omega_dot);
        // (a + i b)(cos ψ + i sin ψ)
        (a * psi.cos() - b * psi.sin(), a * psi.sin() + b * psi.cos())
    };
    assert!(
        (m - Vector2::new(-im, re)).norm() <= 1e-15 * m.norm(),
        "{m}"
    );
}
