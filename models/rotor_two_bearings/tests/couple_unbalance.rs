//! The steady response to the unbalance against MODEL.md section 9.1 row 25 (couple
//! unbalance) and, for the cylindrical motion, section 7 row 2 (static unbalance)
//! (docs/two-planes.md section 5).

use nalgebra::Complex;
use rotor_aux_bearing::solver::{Integrator, SolverSettings};
use rotor_two_bearings::linear::LinearSystem;
use rotor_two_bearings::state::{tilt_phasor, N, THETA, X, Y};
use rotor_two_bearings::{Inputs, Parameters, SpeedRamp, TwoPlaneRotor};

/// Row 25's rotor: χ = 1e-4 rad, e = 0, the default AMBs (d = 50 N s/m each, c_θ = 1 N m s).
fn couple_only() -> Parameters {
    Parameters {
        couple_angle: 1e-4,
        eccentricity: 0.0,
        ..Parameters::default()
    }
}

/// η = Ω/ω_n with MODEL.md section 3's ω_n = √(k1/m) = 856.870 rad/s, which with the
/// defaults (each AMB k1/2) is the cylindrical √(Σk/m).
fn speed(p: &Parameters, eta: f64) -> f64 {
    eta * (p.translational_stiffness() / p.mass).sqrt()
}

/// Row 25's closed form: Φ0 = (I_t − I_p) χ Ω² / (k_θ − (I_t − I_p) Ω² + i c_θ Ω).
fn closed_form(p: &Parameters, omega: f64) -> Complex<f64> {
    let j = p.transverse_inertia - p.polar_inertia;
    let numerator = j * p.couple_angle * omega * omega;
    numerator
        / Complex::new(
            p.tilt_stiffness() - j * omega * omega,
            p.tilt_damping() * omega,
        )
}

/// MODEL.md's printed |Φ0| at η = 0.55 and 1.28.
const ROW_25: [(f64, f64); 2] = [(0.55, 1.68247e-5), (1.28, 3.47895e-4)];

fn relative_error(value: f64, expected: f64) -> f64 {
    (value - expected).abs() / expected.abs()
}

/// Row 25 from the formula and from the linear system's forced response Z(Ω) Q = F: |Φ0|
/// against the printed values, 1e-5 relative; the solved response against the formula (the
/// complex amplitude, phase included), 1e-12 relative; no backward part and no translation
/// (the symmetric layout does not couple them).
#[test]
fn row_25_couple_unbalance_response_linear() {
    let p = couple_only();
    let system = LinearSystem::about_centred_axis(&p).expect("valid");
    for (eta, printed) in ROW_25 {
        let omega = speed(&p, eta);
        let phi0 = closed_form(&p, omega);
        let err = relative_error(phi0.norm(), printed);
        println!(
            "row 25 η = {eta}: formula |Φ0| = {:.9e} against {printed:e}, relative error {err:.2e}",
            phi0.norm()
        );
        assert!(err <= 1e-5, "η = {eta}: {} against {printed}", phi0.norm());
        let response = system.unbalance_response(omega).expect("solvable");
        let solved = response.tilt[0];
        assert!(
            (solved - phi0).norm() <= 1e-12 * phi0.norm(),
            "η = {eta}: solved {solved} against the formula {phi0}"
        );
        assert!(
            response.tilt[1].norm() <= 1e-12 * phi0.norm(),
            "{response:?}"
        );
        assert!(
            response.translation.iter().all(|a| a.norm() == 0.0),
            "{response:?}"
        );
    }
}

/// Row 25 by time integration of the nonlinear equations (`TwoPlaneRotor` with the
/// `rotor_aux_bearing` integrator, DOP853, rtol 1e-11), from the centred axis at rest to the
/// steady orbit: the transient decays at about c_θ/(2 I_t) ≈ 29 1/s, so after 1.2 s it is
/// below 1e-14 of the orbit. Over the next two periods Φ(t) = β_y − i β_x must equal
/// Φ0 e^{iθ(t)} of the formula (amplitude and phase) to 1e-5 of |Φ0|, and so |Φ| its |Φ0|.
#[test]
fn row_25_couple_unbalance_response_integrated() {
    let p = couple_only();
    for (eta, printed) in ROW_25 {
        let omega = speed(&p, eta);
        let phi0 = closed_form(&p, omega);
        let inputs = Inputs {
            drive: SpeedRamp::constant(omega),
            ..Inputs::default()
        };
        let mut rotor = TwoPlaneRotor::new(p, inputs).expect("valid");
        let settings = SolverSettings {
            rtol: 1e-11,
            ..SolverSettings::default()
        };
        // Typical magnitudes: 0.1 mm, 0.1 m/s, 1e-4 rad, 0.1 rad/s, 1 rad.
        // The rotor's nine states; the others (the bearings' and Ω) do not evolve here.
        let mut nominal = [1.0; N];
        nominal[..9].copy_from_slice(&[1e-4, 1e-4, 0.1, 0.1, 1e-4, 1e-4, 0.1, 0.1, 1.0]);
        let mut integrator = Integrator::<N, 0, 0>::new(settings, nominal, 0.0, [0.0; N], []);
        let settle = 1.2;
        integrator
            .advance_to(&mut rotor, settle)
            .expect("integrates");
        let period = 2.0 * std::f64::consts::PI / omega;
        let (mut worst, mut smallest, mut largest) = (0.0_f64, f64::INFINITY, 0.0_f64);
        for i in 1..=200 {
            let t = settle + 2.0 * period * i as f64 / 200.0;
            integrator.advance_to(&mut rotor, t).expect("integrates");
            let y = integrator.state();
            let phi = tilt_phasor(y);
            let phi = Complex::new(phi.x, phi.y);
            let expected = phi0 * Complex::from_polar(1.0, y[THETA]);
            worst = worst.max((phi - expected).norm() / phi0.norm());
            smallest = smallest.min(phi.norm());
            largest = largest.max(phi.norm());
            assert_eq!((y[X], y[Y]), (0.0, 0.0), "no translation is excited");
        }
        println!(
            "row 25 η = {eta}: integrated |Φ| in [{smallest:.9e}, {largest:.9e}], formula {:.9e}, printed {printed:e}; max |Φ − Φ0 e^(iθ)| / |Φ0| = {worst:.2e}; {} steps",
            phi0.norm(),
            integrator.stats().accepted_steps
        );
        assert!(worst <= 1e-5, "η = {eta}: {worst:e}");
        for amplitude in [smallest, largest] {
            assert!(relative_error(amplitude, phi0.norm()) <= 1e-5);
            assert!(relative_error(amplitude, printed) <= 1e-5);
        }
    }
}

/// MODEL.md section 7 row 2 for the cylindrical motion of the symmetric rotor (each AMB
/// k1/2, d1/2, χ = 0): the static unbalance's steady orbit X/c = (e/c) η² / √((1 − η²)² +
/// (2ζη)²) = 0.042197 (η 0.55) and 0.249194 (η 1.28), c = 0.3 mm; tolerance 1e-5 relative;
/// no tilt.
#[test]
fn row_2_static_unbalance_response_of_the_symmetric_rotor() {
    let p = Parameters::default();
    let clearance = 3.0e-4;
    let system = LinearSystem::about_centred_axis(&p).expect("valid");
    for (eta, printed) in [(0.55, 0.042197), (1.28, 0.249194)] {
        let response = system.unbalance_response(speed(&p, eta)).expect("solvable");
        let radius = response.translation[0].norm() / clearance;
        let err = relative_error(radius, printed);
        println!("row 2 η = {eta}: X/c = {radius:.7} against {printed}, relative error {err:.2e}");
        assert!(err <= 1e-5, "η = {eta}: {radius}");
        assert_eq!(response.tilt[0].norm(), 0.0);
    }
}
