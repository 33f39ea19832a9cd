use super::*;
use crate::rotor::{Inputs, SpeedRamp, TwoPlaneRotor};
use crate::state::{BETA_X, BETA_Y, N, VX, VY, W_X, W_Y, X, Y};

/// The state index of each entry of (q, q').
const FIRST_ORDER_STATE: [usize; 8] = [X, Y, BETA_X, BETA_Y, VX, VY, W_X, W_Y];

/// An off-centre layout, so that translation and tilt couple (Σ k z ≠ 0, Σ d z ≠ 0).
fn asymmetric() -> Parameters {
    let mut p = Parameters::default();
    p.amb[0].z = -0.08;
    p.amb[1].z = 0.16;
    p.amb[1].stiffness = 1.5e6;
    p.amb[0].damping = 80.0;
    p
}

/// docs/two-planes.md section 4: the first-order matrix is the Jacobian of the nonlinear
/// right-hand side of `rotor` about the centred axis (no unbalance, no gravity, constant Ω),
/// by central differences. The right-hand side is linear in these states, so the differences
/// are exact to round-off: tolerance 1e-7 of the largest entry of each column.
#[test]
fn linear_matrices_are_the_jacobian_of_the_right_hand_side() {
    for params in [Parameters::default(), asymmetric()] {
        let params = Parameters {
            eccentricity: 0.0,
            ..params
        };
        let omega = 1100.0;
        let inputs = Inputs {
            drive: SpeedRamp::constant(omega),
            ..Inputs::default()
        };
        let rotor = TwoPlaneRotor::new(params, inputs).expect("valid");
        let a = LinearSystem::about_centred_axis(&params)
            .expect("valid")
            .first_order(omega);
        for (col, &state_col) in FIRST_ORDER_STATE.iter().enumerate() {
            let h = 1e-6;
            let (mut plus, mut minus) = ([0.0; N], [0.0; N]);
            plus[state_col] = h;
            minus[state_col] = -h;
            let (fp, fm) = (
                rotor.derivatives_with(0.0, &plus, []),
                rotor.derivatives_with(0.0, &minus, []),
            );
            let column: Vec<f64> = FIRST_ORDER_STATE
                .iter()
                .map(|&r| (fp[r] - fm[r]) / (2.0 * h))
                .collect();
            let scale = column.iter().fold(1.0_f64, |s, c| s.max(c.abs()));
            for (row, jac) in column.iter().enumerate() {
                assert!(
                    (a[(row, col)] - jac).abs() <= 1e-7 * scale,
                    "A[{row}][{col}] = {} against the Jacobian {jac}",
                    a[(row, col)]
                );
            }
        }
    }
}

/// Each mode's vector is an eigenvector: the classification's shares are in [0, 1], and with
/// isotropic stations every mode whirls purely one way (forward share 0 or 1 to 1e-9), also
/// where a forward and a backward mode share one frequency (Ω = 0).
#[test]
fn modes_whirl_purely_one_way() {
    for params in [Parameters::default(), asymmetric()] {
        let system = LinearSystem::about_centred_axis(&params).expect("valid");
        for omega in [0.0, 300.0, 857.0, 2000.0] {
            let modes = system.modes(omega).expect("converges");
            assert_eq!(modes.len(), 4, "Ω = {omega}: {modes:?}");
            let forward = modes.iter().filter(|m| m.whirl == Whirl::Forward).count();
            assert_eq!(forward, 2, "Ω = {omega}: {modes:?}");
            for m in &modes {
                let purity = m.forward_share.min(1.0 - m.forward_share);
                assert!(purity <= 1e-9, "Ω = {omega}: {m:?}");
                assert!((0.0..=1.0).contains(&m.tilt_share), "{m:?}");
                assert!(m.decay_rate > 0.0, "damped: {m:?}");
            }
        }
    }
}

/// Not finite Ω is an error, not a panic.
#[test]
fn non_finite_speed_is_an_error() {
    let system = LinearSystem::about_centred_axis(&Parameters::default()).expect("valid");
    for omega in [f64::NAN, f64::INFINITY] {
        assert!(matches!(
            system.modes(omega),
            Err(LinearError::InvalidSpeed(_))
        ));
        assert!(matches!(
            system.unbalance_response(omega),
            Err(LinearError::InvalidSpeed(_))
        ));
    }
}

/// Valid but overflowing parameters (Σk = 2e308 is infinite) end in an error, not a panic.
#[test]
fn overflow_is_an_error() {
    let mut p = Parameters::default();
    for amb in &mut p.amb {
        amb.stiffness = 1e308;
    }
    let system = LinearSystem::about_centred_axis(&p).expect("each value is valid");
    assert!(matches!(
        system.modes(857.0),
        Err(LinearError::NoConvergence { .. })
    ));
    assert!(matches!(
        system.unbalance_response(857.0),
        Err(LinearError::NoConvergence { .. })
    ));
}
