use nalgebra::Vector2;
use rotor_aux_bearing::model as planar;
use rotor_aux_bearing::solver::HybridSystem;

use super::*;
use crate::state::STATE_NAMES;

/// The default rotor without static unbalance and with both AMBs off.
fn free_balanced() -> Parameters {
    let mut params = Parameters {
        eccentricity: 0.0,
        ..Parameters::default()
    };
    for amb in &mut params.amb {
        amb.active = false;
    }
    params
}

fn rotor(params: Parameters, drive: SpeedRamp) -> TwoPlaneRotor {
    let inputs = Inputs {
        drive,
        ..Inputs::default()
    };
    TwoPlaneRotor::new(params, inputs).expect("valid parameters")
}

/// MODEL.md 9.1 row 22, its right-hand side without contact (docs/two-planes.md section 5):
/// the symmetric rotor with each AMB at k1/2, d1/2, χ = 0 and no tilt has the planar model's
/// translational accelerations and θ' at the same (x, y, v, θ), with Ω' ≠ 0 and the external
/// force inputs split over the two AMBs; the tilt stays unforced. Tolerance 1e-12 relative (the
/// sums are grouped differently).
#[test]
fn symmetric_rotor_without_tilt_has_the_planar_right_hand_side() {
    let planar_params = planar::Parameters {
        gravity: 9.81,
        ..planar::Parameters::default()
    };
    let (k1, d1) = (planar_params.amb_stiffness, planar_params.amb_damping);
    let mut params = Parameters {
        gravity: 9.81,
        ..Parameters::default()
    };
    for amb in &mut params.amb {
        (amb.stiffness, amb.damping) = (k1 / 2.0, d1 / 2.0);
    }
    let drive = SpeedRamp {
        omega: 900.0,
        slope: 250.0,
        t_ref: 0.01,
    };
    let input = Vector2::new(3.0, -5.0);
    let mut two = rotor(params, drive);
    two.inputs.amb_force = [input / 2.0; 2];

    let planar_inputs = planar::Inputs {
        drive_speed: planar::Ramp {
            value: drive.omega,
            slope: drive.slope,
            t_ref: drive.t_ref,
        },
        amb_force: [
            planar::Ramp::constant(input.x),
            planar::Ramp::constant(input.y),
        ],
        ..planar::Inputs::default()
    };
    let mut ys = [0.0; planar::system::state::COUNT];
    use planar::system::state as ps;
    (ys[ps::X], ys[ps::Y], ys[ps::VX], ys[ps::VY], ys[ps::THETA]) = (4e-5, -7e-5, 0.02, 0.03, 1.3);
    let sys = planar::RotorSystem::new(planar_params, planar_inputs, &ys);
    let t = 0.05;
    let mut dys = [0.0; planar::system::state::COUNT];
    let mut dq = [0.0; planar::system::quadrature::COUNT];
    sys.derivatives(t, &ys, &mut dys, &mut dq);

    let mut y = [0.0; N];
    (y[X], y[Y], y[VX], y[VY], y[THETA]) =
        (ys[ps::X], ys[ps::Y], ys[ps::VX], ys[ps::VY], ys[ps::THETA]);
    let dy = two.derivatives_with(t, &y, []);
    for (mine, theirs, name) in [
        (dy[X], dys[ps::X], STATE_NAMES[X]),
        (dy[Y], dys[ps::Y], STATE_NAMES[Y]),
        (dy[VX], dys[ps::VX], STATE_NAMES[VX]),
        (dy[VY], dys[ps::VY], STATE_NAMES[VY]),
        (dy[THETA], dys[ps::THETA], STATE_NAMES[THETA]),
    ] {
        assert!(
            (mine - theirs).abs() <= 1e-12 * theirs.abs(),
            "der({name}): {mine} against the planar {theirs}"
        );
    }
    for i in [BETA_X, BETA_Y, W_X, W_Y] {
        assert_eq!(dy[i], 0.0, "der({})", STATE_NAMES[i]);
    }
}

/// A force at a station plugs into the sums like an AMB's: a force F at z on the free rotor
/// gives m x'' = F_x and I_t β_y'' = z F_x, I_t β_x'' = −z F_y (docs/two-planes.md section 2).
#[test]
fn an_extra_station_force_moves_and_tilts_the_rotor() {
    let params = free_balanced();
    let r = rotor(params, SpeedRamp::constant(0.0));
    let f = StationForce {
        z: 0.12,
        force: Vector2::new(2.0, -1.0),
    };
    let dy = r.derivatives_with(0.0, &[0.0; N], [f]);
    let (m, it) = (params.mass, params.transverse_inertia);
    assert_eq!([dy[VX], dy[VY]], [2.0 / m, -1.0 / m]);
    assert!((dy[W_Y] - 0.12 * 2.0 / it).abs() < 1e-15);
    assert!((dy[W_X] - 0.12 * 1.0 / it).abs() < 1e-15);
}

/// The gyroscopic coupling with Ω' ≠ 0: at rest in tilt β_y with ω = 0, I_t β_x'' = −I_p Ω'
/// β_y and β_y'' = 0 when nothing else acts; with β_x alone, I_t β_y'' = I_p Ω' β_x.
#[test]
fn gyroscopic_terms_carry_the_spin_acceleration() {
    let params = free_balanced();
    let drive = SpeedRamp {
        omega: 500.0,
        slope: 1e4,
        t_ref: 0.0,
    };
    let r = rotor(params, drive);
    let (ip, it) = (params.polar_inertia, params.transverse_inertia);
    let mut y = [0.0; N];
    y[BETA_Y] = 1e-3;
    let dy = r.derivatives_with(0.0, &y, []);
    assert!(
        (dy[W_X] + ip * 1e4 * 1e-3 / it).abs() < 1e-15,
        "{}",
        dy[W_X]
    );
    assert_eq!(dy[W_Y], 0.0);
    let mut y = [0.0; N];
    y[BETA_X] = 1e-3;
    let dy = r.derivatives_with(0.0, &y, []);
    assert!(
        (dy[W_Y] - ip * 1e4 * 1e-3 / it).abs() < 1e-15,
        "{}",
        dy[W_Y]
    );
}

/// Invalid parameters never make a rotor.
#[test]
fn invalid_parameters_are_refused() {
    let params = Parameters {
        transverse_inertia: 0.0,
        ..Parameters::default()
    };
    let err = TwoPlaneRotor::new(params, Inputs::default()).expect_err("I_t = 0");
    assert_eq!(err.name, "rotor.It");
}
