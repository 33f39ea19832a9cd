//! The AMB-station outputs `ambA.x`, `ambA.y`, `ambB.x`, `ambB.y` of the RotorTwoBearings FMU:
//! the position sensors' reading, collocated with the AMBs (MODEL.md section 9, "Coordinates";
//! docs/two-planes.md section 1), what one decentralised controller per AMB plane reads in the
//! two-plane closed loop (docs/closed-loop.md, "Two planes").

use fmi_core::{CoSimModel, LogCategory, StepResult};
use rotor_two_bearings::interface::vr;
use rotor_two_bearings::RotorTwoBearings;

fn silent() -> impl FnMut(LogCategory, &str) {
    |_, _| {}
}

/// The four outputs as (A x, A y, B x, B y).
fn readings(m: &RotorTwoBearings) -> [f64; 4] {
    [vr::AMB_A_X, vr::AMB_A_Y, vr::AMB_B_X, vr::AMB_B_Y].map(|r| m.get_real(r))
}

/// MODEL.md section 9: u(z) = (x + z β_y, y − z β_x) at z_A and z_B, from the state outputs and
/// the station parameters as the FMU reports them, with the bound of the comparison: both sides
/// are one multiply-add of the same numbers, so they may differ by the rounding of the sum,
/// 2 ulp of |x| + |z β| (a wrong sign or station misses by 2 |z β| or more).
fn expected(m: &RotorTwoBearings) -> ([f64; 4], [f64; 4]) {
    let [x, y, bx, by] =
        [vr::ROTOR_X, vr::ROTOR_Y, vr::ROTOR_BETA_X, vr::ROTOR_BETA_Y].map(|r| m.get_real(r));
    let [za, zb] = [vr::AMB_A_Z, vr::AMB_B_Z].map(|r| m.get_real(r));
    let u = [x + za * by, y - za * bx, x + zb * by, y - zb * bx];
    let scale = [
        x.abs() + (za * by).abs(),
        y.abs() + (za * bx).abs(),
        x.abs() + (zb * by).abs(),
        y.abs() + (zb * bx).abs(),
    ];
    (u, scale.map(|s| 2.0 * f64::EPSILON * s))
}

fn assert_station_outputs(m: &RotorTwoBearings, when: &str) {
    let got = readings(m);
    let (want, bound) = expected(m);
    for (k, name) in ["ambA.x", "ambA.y", "ambB.x", "ambB.y"].iter().enumerate() {
        assert!(
            (got[k] - want[k]).abs() <= bound[k],
            "{when}: {name} = {:e}, x +/- z beta = {:e} (bound {:e})",
            got[k],
            want[k],
            bound[k]
        );
    }
}

/// A tilted, translating and nutating rotor on asymmetric AMB stations (z_A = −0.10, z_B =
/// +0.13 m), gravity on, the AMBs on: the outputs are u(z_A), u(z_B) before initialization
/// (from the start values) and at 200 communication points of 1e-4 s while the axis moves,
/// to the bound of `expected` (the tilt terms z β are checked to matter: ≥ 1e-5 m, 1e5 times
/// the bound).
#[test]
fn the_station_outputs_are_the_axis_at_the_amb_stations() {
    let mut m = RotorTwoBearings::new();
    m.set_real(vr::AMB_B_Z, 0.13).unwrap();
    m.set_real(vr::GRAVITY, 9.81).unwrap();
    let start = [
        (vr::ROTOR_X, 2e-5),
        (vr::ROTOR_Y, -3e-5),
        (vr::ROTOR_VX, 0.01),
        (vr::ROTOR_VY, -0.02),
        (vr::ROTOR_BETA_X, 4e-4),
        (vr::ROTOR_BETA_Y, -3e-4),
        (vr::ROTOR_W_X, 0.5),
        (vr::ROTOR_W_Y, -0.7),
    ];
    for (r, v) in start {
        m.set_real(r, v).unwrap();
    }
    assert_station_outputs(&m, "before initialization");
    m.setup_experiment(0.0, None);
    m.exit_initialization().unwrap();
    assert_station_outputs(&m, "t = 0");
    let h = 1e-4;
    let mut largest_tilt_term = 0.0_f64;
    for i in 0..200 {
        assert_eq!(m.do_step(i as f64 * h, h, &mut silent()), StepResult::Ok);
        assert_station_outputs(&m, &format!("t = {:.4} s", (i + 1) as f64 * h));
        let [bx, by] = [vr::ROTOR_BETA_X, vr::ROTOR_BETA_Y].map(|r| m.get_real(r));
        largest_tilt_term = largest_tilt_term.max((0.10 * bx).abs().min((0.10 * by).abs()));
    }
    assert!(
        largest_tilt_term > 1e-5,
        "the tilt terms matter: {largest_tilt_term:e}"
    );
}

/// An independent path to the same point: auxiliary bearing A moved to AMB A's station (no
/// misalignment, fixed mount) reports the axis there relative to its centre through the
/// contact kinematics (`bearingA.x`, `bearingA.y`), which must be `ambA.x`, `ambA.y`; bearing B
/// likewise at AMB B's. Tolerance: the same 2 ulp bound.
#[test]
fn a_bearing_at_an_amb_station_sees_what_the_sensor_reads() {
    let mut m = RotorTwoBearings::new();
    m.set_real(vr::AMB_B_Z, 0.13).unwrap();
    m.set_real(vr::BEARING_A_Z, -0.10).unwrap();
    m.set_real(vr::BEARING_B_Z, 0.13).unwrap();
    m.set_real(vr::ROTOR_X, 1e-5).unwrap();
    m.set_real(vr::ROTOR_VY, 0.05).unwrap();
    m.set_real(vr::ROTOR_BETA_X, -2e-4).unwrap();
    m.set_real(vr::ROTOR_W_Y, 0.9).unwrap();
    m.setup_experiment(0.0, None);
    m.exit_initialization().unwrap();
    let h = 1e-4;
    for i in 0..100 {
        assert_eq!(m.do_step(i as f64 * h, h, &mut silent()), StepResult::Ok);
        let sensors = readings(&m);
        let bearings = [
            vr::BEARING_A_X,
            vr::BEARING_A_Y,
            vr::BEARING_B_X,
            vr::BEARING_B_Y,
        ]
        .map(|r| m.get_real(r));
        let (_, bound) = expected(&m);
        for k in 0..4 {
            assert!(
                (sensors[k] - bearings[k]).abs() <= bound[k],
                "step {i}, output {k}: sensor {:e}, bearing {:e}",
                sensors[k],
                bearings[k]
            );
        }
    }
}

/// The sign convention the controller relies on: each AMB's spring–damper acts on what its
/// sensor reads, F_j = −k_j u(z_j) − d_j u'(z_j) + its external force (MODEL.md section 9). At
/// rest under constant external forces (ambA.Fx = 100 N, ambB.Fy = −50 N; no gravity, unbalance
/// or spin) the two stations' force balances and the moment balance leave each station's net
/// force zero for any z_A ≠ z_B, so the sensors read ambA = (100 N / k, 0), ambB = (0, −50 N / k)
/// (8.1e-5 m, 4.1e-5 m). With d = 2000 N s/m per AMB (damping ratios 0.7 and 0.97) the motion
/// settles within 0.1 s to e^(−60); tolerance 1e-6 of 100 N / k for the integration (rtol 1e-8).
#[test]
fn at_rest_under_an_external_force_each_sensor_reads_its_amb_force_over_k() {
    let mut m = RotorTwoBearings::new();
    m.set_real(vr::AMB_B_Z, 0.13).unwrap();
    m.set_real(vr::ROTOR_E, 0.0).unwrap();
    m.set_real(vr::DRIVE_OMEGA, 0.0).unwrap();
    for r in [vr::AMB_A_D, vr::AMB_B_D] {
        m.set_real(r, 2000.0).unwrap();
    }
    m.set_real(vr::AMB_A_FX, 100.0).unwrap();
    m.set_real(vr::AMB_B_FY, -50.0).unwrap();
    m.setup_experiment(0.0, None);
    m.exit_initialization().unwrap();
    let h = 1e-3;
    for i in 0..100 {
        assert_eq!(m.do_step(i as f64 * h, h, &mut silent()), StepResult::Ok);
    }
    let [ka, kb] = [vr::AMB_A_K, vr::AMB_B_K].map(|r| m.get_real(r));
    let want = [100.0 / ka, 0.0, 0.0, -50.0 / kb];
    let got = readings(&m);
    let tolerance = 1e-6 * 100.0 / ka;
    println!("AMB stations at rest: {got:?} (expected {want:?})");
    for k in 0..4 {
        assert!(
            (got[k] - want[k]).abs() < tolerance,
            "output {k}: {:e}, expected {:e}",
            got[k],
            want[k]
        );
    }
}
