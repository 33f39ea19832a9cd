//! fmi2GetRealOutputDerivatives for every Real output of the table, against a central finite
//! difference along the trajectory of the current mode: from the current point, the model's
//! own right-hand side is integrated a tiny step forward and backward (classical RK4, mode
//! frozen as in Continuous-Time Mode), and each output is evaluated there through its table
//! accessor. Points in contact and apart, Hertz and linear laws, with Coulomb friction, on a
//! fixed and a compliant mount, with and without a drive-speed ramp.

use super::binding::{self, Binding};
use super::RotorFmu;
use crate::interface::{bearing_mount, contact_law, defaults, vr, VARIABLES};
use crate::model::system::{quadrature, state, Quadratures, RotorSystem, State};
use crate::model::Outputs;
use crate::solver::HybridSystem;
use fmi_core::{CoSimModel, StepResult};
use model_description::{BaseType, Causality};

/// Half the difference interval (s): ω h ≈ 1e-4 for the stiffest contact oscillation
/// (≈ 1e4 rad/s), so the O(h²) truncation is ~1e-8 relative, while rounding stays ~1e-10.
const H: f64 = 1e-8;
/// Relative tolerance of the comparison, on the larger of the two derivatives.
const RTOL: f64 = 1e-6;

/// One RK4 step of the frozen-mode system from (t, y, q) by `h` (negative: backward).
fn rk4(system: &RotorSystem, t: f64, y: &State, q: &Quadratures, h: f64) -> (State, Quadratures) {
    let f = |t: f64, y: &State| {
        let (mut dy, mut dq) = ([0.0; state::COUNT], [0.0; quadrature::COUNT]);
        system.derivatives(t, y, &mut dy, &mut dq);
        (dy, dq)
    };
    let add = |y: &State, k: &State, s: f64| {
        let mut out = *y;
        for i in 0..state::COUNT {
            out[i] += s * k[i];
        }
        out
    };
    let (k1, l1) = f(t, y);
    let (k2, l2) = f(t + h / 2.0, &add(y, &k1, h / 2.0));
    let (k3, l3) = f(t + h / 2.0, &add(y, &k2, h / 2.0));
    let (k4, l4) = f(t + h, &add(y, &k3, h));
    let mut y1 = *y;
    let mut q1 = *q;
    for i in 0..state::COUNT {
        y1[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    for i in 0..quadrature::COUNT {
        q1[i] += h / 6.0 * (l1[i] + 2.0 * l2[i] + 2.0 * l3[i] + l4[i]);
    }
    (y1, q1)
}

/// A Real output's value through its row's accessor (rotor.Omega: the spin).
fn value(vr: u32, y: &State, outputs: &Outputs) -> f64 {
    match binding::of(vr) {
        Some(Binding::State(state::OMEGA)) => outputs.spin,
        Some(Binding::State(i)) => y[i],
        Some(Binding::Output(output)) => output(outputs),
        _ => panic!("vr {vr} is not a Real output"),
    }
}

/// Checks every Real output at the instance's current point; returns whether it is in
/// contact.
fn check_point(fmu: &RotorFmu, label: &str) -> bool {
    let (system, t, y, q) = fmu.current_point();
    let at = |dt: f64| {
        let (y1, q1) = rk4(&system, t, &y, &q, dt);
        (y1, Outputs::of(&system, t + dt, &y1, &q1))
    };
    let now = at(0.0).1;
    let points = [at(H), at(-H), at(2.0 * H), at(-2.0 * H)];
    // Central differences over ±H and ±2H, Richardson-extrapolated: the O(H²) truncation
    // cancels (it matters where an acceleration is a small difference of large forces).
    let central = |f: &dyn Fn(&State, &Outputs) -> f64| {
        let d = |plus: &(State, Outputs), minus: &(State, Outputs), h: f64| {
            (f(&plus.0, &plus.1) - f(&minus.0, &minus.1)) / (2.0 * h)
        };
        let (d1, d2) = (
            d(&points[0], &points[1], H),
            d(&points[2], &points[3], 2.0 * H),
        );
        (4.0 * d1 - d2) / 3.0
    };
    let real_outputs = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && v.base_type == BaseType::Real);
    for v in real_outputs {
        let r = v.value_reference;
        let derivative = fmu
            .get_real_output_derivative(r, 1)
            .unwrap_or_else(|e| panic!("{label} t = {t}: {}: {e}", v.name));
        let mut reference = central(&|y, o| value(r, y, o));
        if r == vr::CONTACT_NMAX {
            // The running maximum moves with N while N is at it and increasing, else it stays.
            let n_rate = central(&|_, o| o.normal_force);
            let at_peak = now.normal_force >= system.peak_normal_force && n_rate > 0.0;
            reference = if at_peak { n_rate } else { 0.0 };
        }
        // Rounding of the difference quotient: ~1e-16 of the value over H; the energy
        // balance's residual is a difference of terms of the size of E, so E sets its scale.
        let scale = if r == vr::ENERGY_BALANCE_RESIDUAL {
            now.mechanical_energy.abs()
        } else {
            value(r, &y, &now).abs()
        };
        let noise = 1e-7 * scale + 1e-300;
        let error = (derivative - reference).abs();
        assert!(
            error <= RTOL * derivative.abs().max(reference.abs()) + noise,
            "{label} t = {t}: {}: derivative {derivative:e}, central difference {reference:e} \
             (value {:e}, in contact: {})",
            v.name,
            value(r, &y, &now),
            system.mode.in_contact
        );
    }
    system.mode.in_contact
}

fn run(label: &str, law: i32, mount: i32, drive_slope: f64) {
    run_configured(label, law, mount, drive_slope, |_| {});
}

/// `run` with further settings before initialization.
fn run_configured(
    label: &str,
    law: i32,
    mount: i32,
    drive_slope: f64,
    configure: impl Fn(&mut RotorFmu),
) {
    let mut fmu = RotorFmu::new();
    fmu.set_integer(vr::CONTACT_LAW, law).unwrap();
    fmu.set_integer(vr::BEARING_MOUNT, mount).unwrap();
    configure(&mut fmu);
    // touching at the start, moving sideways: rub, rebounds and flights follow
    fmu.set_real(vr::ROTOR_X, 1.01 * defaults::CLEARANCE)
        .unwrap();
    fmu.set_real(vr::ROTOR_VY, 0.2).unwrap();
    fmu.setup_experiment(0.0, None);
    fmu.exit_initialization().unwrap();
    if drive_slope != 0.0 {
        fmu.set_real_input_derivative(vr::DRIVE_OMEGA, 1, drive_slope)
            .unwrap();
    }
    let (mut in_contact, mut apart) = (0, 0);
    let h = 2.3e-5;
    for k in 0..400 {
        let status = fmu.do_step(k as f64 * h, h, &mut |_, _| {});
        assert_eq!(status, StepResult::Ok, "{label}");
        if check_point(&fmu, label) {
            in_contact += 1;
        } else {
            apart += 1;
        }
    }
    assert!(
        in_contact >= 5 && apart >= 5,
        "{label}: {in_contact} points in contact, {apart} apart"
    );
}

#[test]
fn output_derivatives_match_central_differences_hertz_fixed_mount() {
    run(
        "Hertz, fixed",
        contact_law::HERTZ,
        bearing_mount::FIXED,
        0.0,
    );
}

#[test]
fn output_derivatives_match_central_differences_linear_fixed_mount_drive_ramp() {
    run(
        "linear, fixed, ramp",
        contact_law::LINEAR,
        bearing_mount::FIXED,
        2.0e3,
    );
}

#[test]
fn output_derivatives_match_central_differences_hertz_compliant_mount_drive_ramp() {
    run(
        "Hertz, compliant, ramp",
        contact_law::HERTZ,
        bearing_mount::COMPLIANT,
        -2.0e3,
    );
}

#[test]
fn output_derivatives_match_central_differences_linear_compliant_mount() {
    run(
        "linear, compliant",
        contact_law::LINEAR,
        bearing_mount::COMPLIANT,
        0.0,
    );
}

/// Torque mode (docs/model.md 8.3): Ω a state driven by a drive-torque ramp and the friction's
/// torque, with the rotating race and the stick–slip law (μ = 0.1); rotor.Omega's rate is Ω'.
#[test]
fn output_derivatives_match_central_differences_hertz_compliant_mount_torque_mode() {
    run_configured(
        "Hertz, compliant, torque mode",
        contact_law::HERTZ,
        bearing_mount::COMPLIANT,
        0.0,
        |fmu| {
            fmu.set_integer(vr::DRIVE_MODE, crate::interface::drive_mode::TORQUE)
                .unwrap();
            fmu.set_integer(vr::RACE_MODEL, crate::interface::race_model::ROTATING)
                .unwrap();
            fmu.set_real(vr::CONTACT_MU, 0.1).unwrap();
            fmu.set_real(vr::ROTOR_IP, 1e-4).unwrap();
            fmu.set_real(vr::DRIVE_TORQUE, 0.2).unwrap();
            fmu.set_real_input_derivative(vr::DRIVE_TORQUE, 1, -20.0)
                .unwrap();
        },
    );
}
