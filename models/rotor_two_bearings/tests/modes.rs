//! The linearised rotor's modes against MODEL.md section 9.1 rows 23 and 24
//! (docs/two-planes.md section 5).

use rotor_two_bearings::campbell::{campbell, undamped_critical_speeds};
use rotor_two_bearings::linear::{LinearSystem, Mode, Shape, Whirl};
use rotor_two_bearings::Parameters;

/// The defaults with both AMBs undamped (rows 23 and 24: "AMBs only, no damping").
fn undamped() -> Parameters {
    let mut p = Parameters::default();
    for amb in &mut p.amb {
        amb.damping = 0.0;
    }
    p
}

fn relative_error(value: f64, expected: f64) -> f64 {
    (value - expected).abs() / expected.abs()
}

/// The single mode of a class, or a failure naming what was found.
fn mode_of(modes: &[Mode], shape: Shape, whirl: Whirl) -> Mode {
    let found: Vec<&Mode> = modes
        .iter()
        .filter(|m| m.shape == shape && m.whirl == whirl)
        .collect();
    assert_eq!(found.len(), 1, "{shape:?} {whirl:?} in {modes:?}");
    *found[0]
}

fn check(name: &str, value: f64, expected: f64, tolerance: f64) {
    let err = relative_error(value, expected);
    println!("{name}: {value:.9} against {expected:.9}, relative error {err:.2e}");
    assert!(
        err <= tolerance,
        "{name}: {value} against {expected} ({err:e})"
    );
}

/// Row 23: at Ω = 0, AMBs only, no damping, the cylindrical pair at √(Σk/m) and the conical
/// pair at √(k_θ/I_t), k_θ = Σ k_j z_j²; MODEL.md prints 856.870 and 1204.648 rad/s.
/// Tolerance 1e-6 relative, against the closed forms and the printed values.
#[test]
fn row_23_rigid_body_frequencies_at_rest() {
    let p = undamped();
    let modes = LinearSystem::about_centred_axis(&p)
        .expect("valid")
        .modes(0.0)
        .expect("converges");
    assert_eq!(modes.len(), 4, "{modes:?}");
    let cylindrical = (p.translational_stiffness() / p.mass).sqrt();
    let conical = (p.tilt_stiffness() / p.transverse_inertia).sqrt();
    for whirl in [Whirl::Forward, Whirl::Backward] {
        let cyl = mode_of(&modes, Shape::Cylindrical, whirl).frequency;
        let con = mode_of(&modes, Shape::Conical, whirl).frequency;
        check(
            &format!("row 23 cylindrical {whirl:?}"),
            cyl,
            cylindrical,
            1e-6,
        );
        check(
            &format!("row 23 cylindrical {whirl:?}, printed"),
            cyl,
            856.870,
            1e-6,
        );
        check(&format!("row 23 conical {whirl:?}"), con, conical, 1e-6);
        check(
            &format!("row 23 conical {whirl:?}, printed"),
            con,
            1204.648,
            1e-6,
        );
    }
    // Undamped: the eigenvalues are on the imaginary axis.
    for m in &modes {
        assert!(m.decay_rate.abs() <= 1e-9 * m.frequency, "{m:?}");
    }
}

/// Row 24: at Ω = 857 rad/s the conical pair splits into the roots of
/// I_t ω² ∓ I_p Ω ω − k_θ = 0: forward 1230.117, backward 1179.706 rad/s (printed); the
/// cylindrical pair stays at √(Σk/m) (no gyroscopic moment on a translation). Tolerance 1e-6
/// relative.
#[test]
fn row_24_gyroscopic_split() {
    let p = undamped();
    let omega = 857.0;
    let modes = LinearSystem::about_centred_axis(&p)
        .expect("valid")
        .modes(omega)
        .expect("converges");
    let (it, ip, k_theta) = (p.transverse_inertia, p.polar_inertia, p.tilt_stiffness());
    // The positive root of I_t ω² − s I_p Ω ω − k_θ = 0, s = +1 forward, −1 backward.
    let root =
        |s: f64| (s * ip * omega + ((ip * omega).powi(2) + 4.0 * it * k_theta).sqrt()) / (2.0 * it);
    let forward = mode_of(&modes, Shape::Conical, Whirl::Forward).frequency;
    let backward = mode_of(&modes, Shape::Conical, Whirl::Backward).frequency;
    check("row 24 conical forward", forward, root(1.0), 1e-6);
    check("row 24 conical forward, printed", forward, 1230.117, 1e-6);
    check("row 24 conical backward", backward, root(-1.0), 1e-6);
    check("row 24 conical backward, printed", backward, 1179.706, 1e-6);
    let cylindrical = (p.translational_stiffness() / p.mass).sqrt();
    for whirl in [Whirl::Forward, Whirl::Backward] {
        let f = mode_of(&modes, Shape::Cylindrical, whirl).frequency;
        check(
            &format!("row 24 cylindrical {whirl:?}"),
            f,
            cylindrical,
            1e-6,
        );
    }
}

/// Row 24: the forward synchronous conical critical speed √(k_θ/(I_t − I_p)) = 1241.723 rad/s
/// (printed), found on a Campbell diagram over 0…1500 rad/s where the forward frequency
/// crosses Ω (bisection), and the cylindrical one at √(Σk/m). Tolerance 1e-6 relative.
#[test]
fn row_24_forward_synchronous_critical_speed() {
    let p = undamped();
    let system = LinearSystem::about_centred_axis(&p).expect("valid");
    let omegas: Vec<f64> = (0..=30).map(|i| 50.0 * i as f64).collect();
    let diagram = campbell(&system, &omegas).expect("converges");
    assert_eq!(diagram.rows.len(), omegas.len());
    for row in &diagram.rows {
        assert_eq!(row.modes.len(), 4, "Ω = {}: {:?}", row.omega, row.modes);
    }
    let speeds = &diagram.critical_speeds;
    assert_eq!(speeds.len(), 2, "{speeds:?}");
    let conical = (p.tilt_stiffness() / (p.transverse_inertia - p.polar_inertia)).sqrt();
    let cylindrical = (p.translational_stiffness() / p.mass).sqrt();
    assert_eq!(speeds[0].shape, Shape::Cylindrical);
    check(
        "cylindrical critical speed",
        speeds[0].omega,
        cylindrical,
        1e-6,
    );
    assert_eq!(speeds[1].shape, Shape::Conical);
    check(
        "row 24 conical critical speed",
        speeds[1].omega,
        conical,
        1e-6,
    );
    check(
        "row 24 conical critical speed, printed",
        speeds[1].omega,
        1241.723,
        1e-6,
    );
}

/// The critical speeds located on the Campbell diagram equal the closed form of the undamped
/// synchronous problem det(K_c − Ω² diag(m, I_t − I_p)) = 0, also when translation and tilt
/// couple (off-centre AMBs, unequal stiffness): two independent computations, 1e-9 relative.
#[test]
fn critical_speeds_of_a_coupled_rotor_match_the_closed_form() {
    let mut p = undamped();
    p.amb[0].z = -0.08;
    p.amb[1].z = 0.16;
    p.amb[1].stiffness = 1.5e6;
    let system = LinearSystem::about_centred_axis(&p).expect("valid");
    let omegas: Vec<f64> = (0..=40).map(|i| 60.0 * i as f64).collect();
    let diagram = campbell(&system, &omegas).expect("converges");
    let closed = undamped_critical_speeds(&p).expect("valid");
    assert_eq!(closed.len(), 2, "{closed:?}");
    assert_eq!(
        diagram.critical_speeds.len(),
        2,
        "{:?}",
        diagram.critical_speeds
    );
    for (found, expected) in diagram.critical_speeds.iter().zip(&closed) {
        check("coupled critical speed", found.omega, *expected, 1e-9);
    }
    // Every class once at a spin speed away from the degenerate Ω = 0.
    for row in &diagram.rows[1..] {
        for shape in [Shape::Cylindrical, Shape::Conical] {
            for whirl in [Whirl::Forward, Whirl::Backward] {
                mode_of(&row.modes, shape, whirl);
            }
        }
    }
}

/// A disc-like rotor (I_p > I_t) has no conical forward critical speed: the closed form and
/// the diagram find only the cylindrical one.
#[test]
fn a_disc_has_no_conical_critical_speed() {
    let p = Parameters {
        polar_inertia: 0.03,
        ..undamped()
    };
    let closed = undamped_critical_speeds(&p).expect("valid");
    assert_eq!(closed.len(), 1, "{closed:?}");
    let system = LinearSystem::about_centred_axis(&p).expect("valid");
    let omegas: Vec<f64> = (0..=40).map(|i| 100.0 * i as f64).collect();
    let diagram = campbell(&system, &omegas).expect("converges");
    assert_eq!(
        diagram.critical_speeds.len(),
        1,
        "{:?}",
        diagram.critical_speeds
    );
    check(
        "disc critical speed",
        diagram.critical_speeds[0].omega,
        closed[0],
        1e-9,
    );
}
