//! The free rotor and the speed ramp, integrated with the `rotor_aux_bearing` integrator
//! (docs/two-planes.md section 5).

use nalgebra::Complex;
use rotor_aux_bearing::solver::{Integrator, SolverSettings};
use rotor_two_bearings::state::{
    tilt_phasor, State, BETA_X, BETA_Y, N, THETA, VX, VY, W_X, W_Y, X, Y,
};
use rotor_two_bearings::{Inputs, Parameters, SpeedRamp, TwoPlaneRotor};

fn integrator(rtol: f64, y0: State) -> Integrator<N, 0, 0> {
    let settings = SolverSettings {
        rtol,
        ..SolverSettings::default()
    };
    // The rotor's nine states; the others (the bearings' and Ω) do not evolve here.
    let mut nominal = [1.0; N];
    nominal[..9].copy_from_slice(&[1e-4, 1e-4, 0.1, 0.1, 1e-4, 1e-4, 0.1, 0.1, 1.0]);
    Integrator::new(settings, nominal, 0.0, y0, [])
}

/// No AMBs, no gravity, no unbalance, constant Ω = 857 rad/s, started translating, tilted and
/// nutating. Checked over 1 s (about 8 nutation periods), at 100 points:
/// - the transverse kinetic energy and the angular momentum (L_x, L_y) of
///   `TwoPlaneRotor::free_invariants` stay constant to 1e-9 relative (rtol 1e-11; measured:
///   about 1e-16 and 1e-14, the tilt being a rotation of its rate's phasor);
/// - the motion is the closed-form one of I_t Φ'' − i I_p Ω Φ' = 0: the axis at z = 0 moves
///   uniformly, and Φ(t) = Φ(0) + Φ'(0) (e^{iνt} − 1)/(iν) with the nutation ν = I_p Ω / I_t,
///   to 1e-8 of the tilt's scale.
#[test]
fn free_rotor_conserves_energy_and_angular_momentum() {
    let mut p = Parameters {
        eccentricity: 0.0,
        couple_angle: 0.0,
        gravity: 0.0,
        ..Parameters::default()
    };
    for amb in &mut p.amb {
        amb.active = false;
    }
    let omega = 857.0;
    let inputs = Inputs {
        drive: SpeedRamp::constant(omega),
        ..Inputs::default()
    };
    let mut rotor = TwoPlaneRotor::new(p, inputs).expect("valid");
    let mut y0 = [0.0; N];
    (y0[X], y0[VX], y0[VY]) = (1e-5, 0.01, -0.02);
    (y0[BETA_X], y0[BETA_Y], y0[W_X], y0[W_Y]) = (1e-4, -2e-4, 0.03, 0.01);
    let (e0, l0) = rotor.free_invariants(0.0, &y0);
    let nu = p.polar_inertia * omega / p.transverse_inertia;
    let phi_0 = Complex::new(y0[BETA_Y], -y0[BETA_X]);
    let rate_0 = Complex::new(y0[W_Y], -y0[W_X]);
    let scale = phi_0.norm() + rate_0.norm() / nu;
    let mut solver = integrator(1e-11, y0);
    let (mut drift_e, mut drift_l, mut motion) = (0.0_f64, 0.0_f64, 0.0_f64);
    for i in 1..=100 {
        let t = 0.01 * i as f64;
        solver.advance_to(&mut rotor, t).expect("integrates");
        let y = solver.state();
        let (e, l) = rotor.free_invariants(t, y);
        drift_e = drift_e.max((e - e0).abs() / e0);
        drift_l = drift_l.max((l - l0).norm() / l0.norm());
        let i_nu = Complex::new(0.0, nu);
        let exact = phi_0 + rate_0 * ((i_nu * t).exp() - 1.0) / i_nu;
        let phi = tilt_phasor(y);
        motion = motion.max((Complex::new(phi.x, phi.y) - exact).norm() / scale);
        let centre = [y0[X] + y0[VX] * t, y0[VY] * t];
        for (k, c) in [X, Y].into_iter().zip(centre) {
            motion = motion.max((y[k] - c).abs() / 1e-4);
        }
        assert_eq!((y[VX], y[VY]), (y0[VX], y0[VY]));
    }
    println!("free rotor over 1 s: energy drift {drift_e:.2e}, momentum drift {drift_l:.2e}, motion error {motion:.2e}");
    assert!(drift_e <= 1e-9, "energy drift {drift_e:e}");
    assert!(drift_l <= 1e-9, "angular momentum drift {drift_l:e}");
    assert!(motion <= 1e-8, "motion error {motion:e}");
}

/// The phase under a speed ramp Ω(t) = Ω0 + Ω' t (the two-plane counterpart of MODEL.md
/// section 7 row 12): θ(t) = Ω0 t + Ω' t²/2, 1e-9 relative, with the AMBs and both
/// unbalances acting.
#[test]
fn phase_follows_the_speed_ramp() {
    let p = Parameters {
        couple_angle: 1e-4,
        ..Parameters::default()
    };
    let drive = SpeedRamp {
        omega: 500.0,
        slope: 2000.0,
        t_ref: 0.0,
    };
    let mut rotor = TwoPlaneRotor::new(
        p,
        Inputs {
            drive,
            ..Inputs::default()
        },
    )
    .expect("valid");
    let mut solver = integrator(1e-10, [0.0; N]);
    for t in [0.1, 0.25, 0.5] {
        solver.advance_to(&mut rotor, t).expect("integrates");
        let expected = drive.omega * t + 0.5 * drive.slope * t * t;
        let theta = solver.state()[THETA];
        assert!(
            (theta - expected).abs() <= 1e-9 * expected,
            "t = {t}: θ = {theta} against {expected}"
        );
    }
}
