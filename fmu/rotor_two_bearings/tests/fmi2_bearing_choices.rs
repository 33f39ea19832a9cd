//! The bearings' mounts, races, friction law and the drive mode chosen through the FMU's C ABI
//! (fmi2SetInteger of `bearingA.mount`, `bearingB.mount`, `race.motion`,
//! `contact.frictionModel`, `drive.mode`; fmi2SetReal of their parameters and `drive.torque`):
//! the FMU runs the physics of docs/two-planes.md sections 2 and 6 with those choices.
//!
//! Run with `cargo test --release -p rotor_two_bearings_fmu --test fmi2_bearing_choices -- --nocapture`.

mod settings;

use fmi_harness::fmi2::*;
use rotor_aux_bearing::model::{FrictionModel, Mount, RaceModel};
use rotor_aux_bearing::solver::SolverSettings;
use rotor_two_bearings::contacts::quadrature;
use rotor_two_bearings::interface::{vr, VARIABLES};
use rotor_two_bearings::parameters::{A, B};
use rotor_two_bearings::scenarios::{self, Value};
use rotor_two_bearings::state::{State, N, OMEGA, STATE_NAMES};
use rotor_two_bearings::{Inputs, Parameters, TwoBearingSystem};
use settings::set_all;

/// The RotorTwoBearings FMU: the cdylib of this package.
const ROTOR: FmuLibrary = FmuLibrary::new("rotor_two_bearings_fmu", rotor_two_bearings::GUID);

/// The value references of the physics states, in state order (crate::state).
fn state_vrs() -> [u32; N] {
    STATE_NAMES.map(|name| {
        VARIABLES
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name} is a row"))
            .value_reference
    })
}

/// The FMU's state vector now.
fn fmu_state(fmu: &Fmu) -> State {
    let (status, y) = fmu.get_real(&state_vrs());
    assert_eq!(status, OK);
    y.try_into().expect("N states")
}

/// The FMU's energies now, in the order of the quadratures (crate::contacts::quadrature).
fn fmu_energies(fmu: &Fmu) -> [f64; quadrature::COUNT] {
    use quadrature::*;
    let mut q = [f64::NAN; COUNT];
    let rows = [
        (FRICTION_HEAT + A, vr::BEARING_A_ENERGY_FRICTION),
        (FRICTION_HEAT + B, vr::BEARING_B_ENERGY_FRICTION),
        (CONTACT_DAMPING + A, vr::BEARING_A_ENERGY_CONTACT_DAMPING),
        (CONTACT_DAMPING + B, vr::BEARING_B_ENERGY_CONTACT_DAMPING),
        (MOUNT_DAMPING + A, vr::BEARING_A_ENERGY_MOUNT_DAMPING),
        (MOUNT_DAMPING + B, vr::BEARING_B_ENERGY_MOUNT_DAMPING),
        (RACE_DRAG + A, vr::BEARING_A_ENERGY_RACE_DRAG),
        (RACE_DRAG + B, vr::BEARING_B_ENERGY_RACE_DRAG),
        (AMB_DAMPING, vr::ENERGY_AMB_DAMPING),
        (EXTERNAL_WORK, vr::ENERGY_AMB_INPUT),
        (DRIVE_WORK, vr::ENERGY_DRIVE),
    ];
    for (i, r) in rows {
        q[i] = fmu.real(r);
    }
    assert!(q.iter().all(|v| v.is_finite()));
    q
}

/// Both auxiliary bearings compliant (the planar defaults m_b, k2, d2, with bearing B's mass
/// set to 0.05 kg through the table so that the two differ), both races rotating, the
/// stick-slip law, gravity, both AMBs off from the start (their inputs), Omega = 857 rad/s
/// prescribed, released from the centre at solver.rtol 1e-10: a 30 ms drop through the C
/// ABI equals the in-process TwoBearingSystem with the same parameters, integrated by the same
/// Integrator on the same communication grid (1e-4 s). Same code, same arithmetic: every state
/// agrees to 1e-12 of its nominal (crate::contacts::TwoBearingSystem::nominals) at every
/// point, and the contact counts and the stick modes (bearingA.sticking, bearingB.sticking
/// against the records' modes) are equal at every point.
#[test]
fn compliant_rotating_stick_slip_drop_equals_the_physics() {
    let rtol = 1e-10;
    let fmu = ROTOR.instantiate("rotor", false);
    let choices = [
        (vr::BEARING_A_MOUNT, Mount::Compliant.code()),
        (vr::BEARING_B_MOUNT, Mount::Compliant.code()),
        (vr::RACE_MOTION, RaceModel::Rotating.code()),
        (vr::CONTACT_FRICTION_MODEL, FrictionModel::StickSlip.code()),
    ];
    for (r, code) in choices {
        assert_eq!(fmu.set_integer(&[r], &[code]), OK);
    }
    assert_eq!(
        fmu.set_real(
            &[vr::GRAVITY, vr::SOLVER_RTOL, vr::BEARING_B_M],
            &[9.81, rtol, 0.05]
        ),
        OK
    );
    assert_eq!(
        fmu.set_boolean(&[vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE], &[false, false]),
        OK
    );
    fmu.initialize();

    // The same physics in-process.
    let mut p = Parameters {
        gravity: 9.81,
        ..Parameters::default()
    };
    for amb in &mut p.amb {
        amb.active = false;
    }
    for b in &mut p.bearing {
        b.params.mount = Mount::Compliant;
        b.params.race_model = RaceModel::Rotating;
        b.params.friction_model = FrictionModel::StickSlip;
    }
    p.bearing[B].params.bearing_mass = 0.05;
    let y0 = fmu_state(&fmu);
    let mut sys = TwoBearingSystem::new(p, Inputs::default(), &y0).expect("valid");
    let settings = SolverSettings {
        rtol,
        ..SolverSettings::default()
    };
    let mut solver = sys.integrator(settings, 0.0, y0);
    let nominals = sys.nominals();

    let h = 1e-4;
    let mut worst = 0.0_f64;
    for k in 0..300 {
        let t = k as f64 * h;
        assert_eq!(fmu.do_step(t, h), OK, "{:#?}", fmu.log.take());
        solver.advance_to(&mut sys, t + h).expect("integrates");
        let (got, want) = (fmu_state(&fmu), *solver.state());
        for i in 0..N {
            worst = worst.max((got[i] - want[i]).abs() / nominals[i]);
        }
        let counts = [vr::BEARING_A_COUNT, vr::BEARING_B_COUNT].map(|r| fmu.integer(r));
        let sticking = [vr::BEARING_A_STICKING, vr::BEARING_B_STICKING].map(|r| fmu.boolean(r));
        for j in [A, B] {
            assert_eq!(counts[j] as u64, sys.bearings[j].contact_count, "t = {t}");
            assert_eq!(sticking[j], sys.bearings[j].mode.sticking, "t = {t}");
        }
    }
    let y = *solver.state();
    println!(
        "compliant, rotating, stick-slip drop through the C ABI: largest |dy| / nominal = \
         {worst:.2e}; onsets {:?}, sticks {:?}; race spins {:.3}, {:.3} rad/s at 30 ms",
        sys.bearings.map(|b| b.contact_count),
        sys.bearings.map(|b| b.stick_count),
        y[rotor_two_bearings::state::BEARING_STATES[A].omega_r],
        y[rotor_two_bearings::state::BEARING_STATES[B].omega_r],
    );
    // The choices took effect: the mounts moved, the races spun up, the rotor touched both.
    for j in [A, B] {
        let s = rotor_two_bearings::state::BEARING_STATES[j];
        assert!(y[s.xb] != 0.0 || y[s.yb] != 0.0, "mount {j} moved");
        assert!(y[s.omega_r].abs() > 0.0, "race {j} spun");
        assert!(sys.bearings[j].contact_count >= 1, "bearing {j} touched");
    }
    assert!(worst <= 1e-12, "|dy| / nominal = {worst:e}");
    fmu.free();
}

/// MODEL.md 9.1 row 28 through the C ABI (the stick-slip case of
/// models/rotor_two_bearings/tests/torque_mode.rs, `scenarios::row_28_stick_slip`, every
/// value it changes set by name through the table, `Scenario::fmu_settings`):
/// drive.mode = torque with drive.torque = 0, rotor.Omega = 300 rad/s at the start, rotating
/// races with J = 2e-7 kg m2, the stick-slip law, bearings at z = -0.08 and +0.16 m, e = 0,
/// gravity, AMBs off, released 1 um above the race, 0.08 s at rtol 1e-11. The energy balance
/// E - E0 - (W_drive + W_inputs - sum of the dissipations), with E the physics' energy
/// function (TwoBearingSystem::energy) of the FMU's states and the FMU's energy outputs, stays
/// below 1e-6 of the run's largest term at every communication point (2e-4 s); the friction
/// torque brakes the spin (rotor.Omega falls, no drive work); both bearings report sticking
/// (bearingA.sticking, bearingB.sticking) at some point: the settled spin-up, not a chaotic drop.
#[test]
fn torque_mode_without_drive_keeps_the_energy_balance() {
    let scenario = scenarios::row_28_stick_slip();
    let settings = scenario
        .fmu_settings()
        .expect("the table holds row 28's set-up");
    let fmu = ROTOR.instantiate("rotor", false);
    set_all(&fmu, &settings);
    fmu.initialize();
    let p = scenario.params;
    let y0 = fmu_state(&fmu);
    assert_eq!(y0[OMEGA], 300.0);
    // E at a point: the system built at the FMU's state, its modes those the state implies.
    let energy_at = |y: &State| TwoBearingSystem::new(p, scenario.inputs, y).expect("valid");
    let e0 = energy_at(&y0).energy(0.0, &y0);

    let h = 2e-4;
    let steps = (scenario.duration / h).round() as usize;
    let (mut worst, mut largest) = (0.0_f64, 0.0_f64);
    let mut sticking_seen = [false; 2];
    for k in 0..steps {
        let t = k as f64 * h;
        assert_eq!(fmu.do_step(t, h), OK, "{:#?}", fmu.log.take());
        let y = fmu_state(&fmu);
        let (residual, scale) = energy_at(&y).energy_balance(t + h, &y, &fmu_energies(&fmu), e0);
        worst = worst.max(residual.abs());
        largest = largest.max(scale);
        for (seen, r) in sticking_seen
            .iter_mut()
            .zip([vr::BEARING_A_STICKING, vr::BEARING_B_STICKING])
        {
            *seen |= fmu.boolean(r);
        }
    }
    let worst = worst / largest;
    let y = fmu_state(&fmu);
    let q = fmu_energies(&fmu);
    println!(
        "torque mode, drive.torque = 0, through the C ABI: largest |residual| / largest term = \
         {worst:.2e} (largest term {largest:.4e} J); Omega 300 -> {:.4} rad/s; heat {:.4e}, \
         {:.4e} J; sticking seen {sticking_seen:?}",
        y[OMEGA],
        q[quadrature::FRICTION_HEAT + A],
        q[quadrature::FRICTION_HEAT + B],
    );
    assert_eq!(
        q[quadrature::DRIVE_WORK],
        0.0,
        "no drive torque, no drive work"
    );
    assert!(y[OMEGA] < 300.0 * (1.0 - 1e-6), "Omega = {}", y[OMEGA]);
    assert!(q[quadrature::FRICTION_HEAT + A] > 0.0 && q[quadrature::FRICTION_HEAT + B] > 0.0);
    assert_eq!(sticking_seen, [true, true], "both bearings stick");
    assert!(worst <= 1e-6, "residual {worst:e} of the largest term");

    // The serialized FMU state (version 3) keeps the choices and the stick modes: restored at
    // its point, the choices, drive.torque and both bearings' sticking outputs are as they were.
    let sticking =
        |fmu: &Fmu| [vr::BEARING_A_STICKING, vr::BEARING_B_STICKING].map(|r| fmu.boolean(r));
    let at_state = sticking(&fmu);
    assert!(
        at_state.contains(&true),
        "a bearing sticks at the saved point"
    );
    let mut state = fmu.new_state();
    let bytes = fmu.serialize(state);
    let mut restored = fmu.deserialize(&bytes);
    assert_eq!(fmu.do_step(scenario.duration, h), OK);
    assert_eq!(fmu.set_real(&[vr::DRIVE_TORQUE], &[0.5]), OK);
    assert_eq!(fmu.set_state(restored), OK);
    assert_eq!(sticking(&fmu), at_state, "the stick modes restored");
    assert_eq!(fmu.real(vr::DRIVE_TORQUE), 0.0);
    assert_eq!(fmu.real(vr::ROTOR_OMEGA), y[OMEGA]);
    for s in &settings {
        if let Value::Integer(code) = s.value {
            assert_eq!(fmu.integer(s.vr), code, "{}", s.name);
        }
    }
    assert_eq!(fmu.free_state(&mut state), OK);
    assert_eq!(fmu.free_state(&mut restored), OK);
    fmu.free();
}
