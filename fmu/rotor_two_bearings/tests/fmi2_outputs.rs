//! The RotorTwoBearings FMU's whirl and energy outputs through its C ABI (docs/two-planes.md
//! section 8): `bearingA.backward`, `bearingB.backward` against their definition at every
//! communication point of a drop that whirls backward, and at the Model Exchange whirl
//! indicators' sign changes; `bearingA.backwardTime` against the sampled measure;
//! `energy.balanceResidual` over MODEL.md row 28's drop; `energy.mechanical` against the energy
//! of docs/two-planes.md section 2 computed from the state outputs; and the outputs read
//! before initialization after a parameter set.
//!
//! Run with `cargo test --release -p rotor_two_bearings_fmu --test fmi2_outputs -- --nocapture`.

use fmi_harness::fmi2::*;
use fmi_harness::fmi3::{self, fixed_step_importer, Fmu3};
use rotor_aux_bearing::model::{DriveMode, FrictionModel, Mount, RaceModel, BACKWARD_WHIRL_RATIO};
use rotor_two_bearings::contacts::event;
use rotor_two_bearings::interface::vr;

/// The RotorTwoBearings FMU: the cdylib of this package.
const ROTOR: FmuLibrary = FmuLibrary::new("rotor_two_bearings_fmu", rotor_two_bearings::GUID);

/// Both bearings' clearance (the default, m).
const CLEARANCE: f64 = 3e-4;

/// Per bearing: active, whirlRatio, backward, backwardTime.
const WHIRL_ROWS: [(u32, u32, u32, u32); 2] = [
    (
        vr::BEARING_A_ACTIVE,
        vr::BEARING_A_WHIRL_RATIO,
        vr::BEARING_A_BACKWARD,
        vr::BEARING_A_BACKWARD_TIME,
    ),
    (
        vr::BEARING_B_ACTIVE,
        vr::BEARING_B_WHIRL_RATIO,
        vr::BEARING_B_BACKWARD,
        vr::BEARING_B_BACKWARD_TIME,
    ),
];

/// The high-friction drop that whips backward (the planar one of
/// tests/model_touchdown.rs::the_backward_whirl_time_is_the_measure_of_the_backward_samples,
/// docs/touchdown.md section 5, on two bearings): no unbalance, gravity, both AMBs off from
/// the start, Omega = 1.5 omega_n = 1285.3 rad/s, mu = 0.3 in both bearings under the
/// stick-slip law, the axis tilted by beta_y = 1e-3 rad so that the two bearings differ.
const WHIP_REALS: [(u32, f64); 6] = [
    (vr::GRAVITY, 9.81),
    (vr::ROTOR_E, 0.0),
    (vr::DRIVE_OMEGA, 1285.3),
    (vr::BEARING_A_MU, 0.3),
    (vr::BEARING_B_MU, 0.3),
    (vr::ROTOR_BETA_Y, 1e-3),
];

/// The predicate of bearingA.backward (INTERFACE.md: in contact and whirling backward, the
/// planar whirl.backward's threshold).
fn backward_by_definition(active: bool, ratio: f64) -> bool {
    active && ratio < BACKWARD_WHIRL_RATIO
}

/// bearingA.backward and bearingB.backward equal (active && whirlRatio < -0.01) at every
/// communication point (1e-5 s) of the high-friction drop over 50 ms at solver.rtol 1e-10,
/// except where the ratio is within 1e-6 of the threshold (the switch is located inside the
/// step, not at the grid point; as the planar test); the run whirls backward (each flag
/// flips at least once, both bearings touch); bearingA.backwardTime equals the sampled
/// measure (points x 1e-5 s) to one communication step per switch.
#[test]
fn backward_follows_the_whirl_ratio_at_every_point() {
    let fmu = ROTOR.instantiate("rotor", false);
    assert_eq!(
        fmu.set_integer(
            &[vr::CONTACT_FRICTION_MODEL],
            &[FrictionModel::StickSlip.code()]
        ),
        OK
    );
    for (r, v) in WHIP_REALS {
        assert_eq!(fmu.set_real(&[r], &[v]), OK);
    }
    assert_eq!(fmu.set_real(&[vr::SOLVER_RTOL], &[1e-10]), OK);
    assert_eq!(
        fmu.set_boolean(&[vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE], &[false, false]),
        OK
    );
    fmu.initialize();
    let h = 1e-5;
    let mut flips = [0usize; 2];
    let mut before = [false; 2];
    let mut sampled = [0.0; 2];
    let mut near = 0;
    for i in 0..5000 {
        assert_eq!(fmu.do_step(i as f64 * h, h), OK, "{:#?}", fmu.log.take());
        for (k, (active, ratio, backward, _)) in WHIRL_ROWS.into_iter().enumerate() {
            let (active, ratio, flag) =
                (fmu.boolean(active), fmu.real(ratio), fmu.boolean(backward));
            let predicate = backward_by_definition(active, ratio);
            if active && (ratio - BACKWARD_WHIRL_RATIO).abs() <= 1e-6 {
                near += 1;
            } else {
                assert_eq!(
                    flag,
                    predicate,
                    "bearing {k} at t = {}: ratio {ratio}",
                    (i + 1) as f64 * h
                );
            }
            flips[k] += usize::from(flag != before[k]);
            before[k] = flag;
            if flag {
                sampled[k] += h;
            }
        }
    }
    let times = WHIRL_ROWS.map(|(_, _, _, time)| fmu.real(time));
    let counts = [vr::BEARING_A_COUNT, vr::BEARING_B_COUNT].map(|r| fmu.integer(r));
    println!(
        "high-friction drop, 50 ms: onsets {counts:?}, backward flips {flips:?}, \
         backwardTime {times:?} s (sampled {sampled:?} s), {near} points within 1e-6 of the threshold"
    );
    for k in 0..2 {
        assert!(counts[k] >= 1, "bearing {k} touched");
        assert!(flips[k] >= 1, "bearing {k} whirled backward");
        assert!(
            (times[k] - sampled[k]).abs() <= h * flips[k] as f64,
            "bearing {k}: backwardTime {} against {}",
            times[k],
            sampled[k]
        );
    }
}

/// Model Exchange (FMI 3.0, fmi_harness::fmi3::fixed_step_importer with RK4 at h = 1 us and
/// the crossings bisected to 1e-10 s, one importer call per step so that the flags are read
/// after each) over the first 30 ms of the high-friction drop: after every step the flags are
/// (active && the whirl indicator < 0), eventIndicator.bearingA.whirl being whirlRatio + 0.01
/// (so the flag flips exactly at the indicator's sign changes, at an event the importer
/// located there, and nowhere else); every flip comes with a located event in its step; each
/// flag flips at least once.
#[test]
fn model_exchange_flips_backward_at_the_whirl_indicator() {
    let api = fmi3::Api::load(&ROTOR.path().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    let api: &'static fmi3::Api = Box::leak(Box::new(api));
    let me = Fmu3::model_exchange(api, rotor_two_bearings::GUID, false);
    assert!(!me.c.is_null(), "{:#?}", me.log.take());
    assert_eq!(
        me.set_int64(
            &[vr::CONTACT_FRICTION_MODEL],
            &[i64::from(FrictionModel::StickSlip.code())]
        ),
        fmi3::OK
    );
    for (r, v) in WHIP_REALS {
        assert_eq!(me.set_float64(&[r], &[v]), fmi3::OK);
    }
    assert_eq!(
        me.set_boolean(&[vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE], &[false, false]),
        fmi3::OK
    );
    assert_eq!(me.enter_initialization_mode(None, 0.0, None), fmi3::OK);
    assert_eq!(me.exit_initialization_mode(), fmi3::OK);
    assert_eq!(me.update_discrete_states().status, fmi3::OK);
    assert_eq!(me.enter_continuous_time_mode(), fmi3::OK);
    let (_, nz) = me.number_of_event_indicators();
    assert_eq!(nz, event::COUNT);
    let h = 1e-6;
    let mut z = vec![0.0; nz];
    let mut before = [false; 2];
    let mut flips = [0usize; 2];
    let mut events = 0;
    for i in 0..30_000 {
        let t = i as f64 * h;
        let run = fixed_step_importer(&me, t, t + h, h, 0..nz);
        events += run.events.len();
        assert_eq!(me.get_event_indicators(&mut z), fmi3::OK);
        for (k, (active, _, backward, _)) in WHIRL_ROWS.into_iter().enumerate() {
            let active = me.get_boolean(&[active]).1[0];
            let flag = me.get_boolean(&[backward]).1[0];
            let indicator = z[event::WHIRL + k];
            assert!(
                !active
                    || indicator == me.get_float64(&[WHIRL_ROWS[k].1]).1[0] - BACKWARD_WHIRL_RATIO,
                "the indicator is whirlRatio + 0.01 in contact"
            );
            assert_eq!(
                flag,
                active && indicator < 0.0,
                "bearing {k} at t = {}: indicator {indicator}",
                t + h
            );
            if flag != before[k] {
                flips[k] += 1;
                assert!(
                    !run.events.is_empty(),
                    "bearing {k}'s flip at t = {} without an event",
                    t + h
                );
            }
            before[k] = flag;
        }
    }
    println!("model exchange, 30 ms: {events} located events, backward flips {flips:?}");
    assert!(
        flips.iter().all(|&n| n >= 1),
        "both bearings whirl backward: {flips:?}"
    );
}

/// The drop of MODEL.md row 28 ("everything on"): torque mode (drive.torque = 0.01 N m from
/// rotor.Omega = 857 rad/s), both mounts compliant, both races rotating, Hertz, the stick-slip
/// law with mu = 0.1, the static unbalance (Table 1) and a couple unbalance chi = 2e-5 rad,
/// gravity, the axis tilted by beta_y = 1e-3 rad; AMB A soft (k = 5e4 N/m, d = 5 N s/m, too
/// weak to hold the rotor) with an external force ambA.Fx = 0.5 N, AMB B on until it fails
/// at 2 ms (a jump of E: its spring's energy leaves the reference); 40 ms at solver.rtol
/// 1e-10 on a 1e-4 s grid (`ROW_28_STEP`; the test steps it and switches AMB B).
fn row_28_drop() -> Fmu {
    let fmu = ROTOR.instantiate("rotor", false);
    let choices = [
        vr::DRIVE_MODE,
        vr::BEARING_A_MOUNT,
        vr::BEARING_B_MOUNT,
        vr::RACE_MOTION,
        vr::CONTACT_FRICTION_MODEL,
    ];
    let codes = [
        DriveMode::Torque.code(),
        Mount::Compliant.code(),
        Mount::Compliant.code(),
        RaceModel::Rotating.code(),
        FrictionModel::StickSlip.code(),
    ];
    assert_eq!(fmu.set_integer(&choices, &codes), OK);
    let reals = [
        (vr::GRAVITY, 9.81),
        (vr::ROTOR_CHI, 2e-5),
        (vr::ROTOR_OMEGA, 857.0),
        (vr::DRIVE_TORQUE, 0.01),
        (vr::BEARING_A_MU, 0.1),
        (vr::BEARING_B_MU, 0.1),
        (vr::ROTOR_BETA_Y, 1e-3),
        (vr::SOLVER_RTOL, 1e-10),
        (vr::AMB_A_K, 5e4),
        (vr::AMB_A_D, 5.0),
        (vr::AMB_A_FX, 0.5),
    ];
    for (r, v) in reals {
        assert_eq!(fmu.set_real(&[r], &[v]), OK, "vr {r}");
    }
    fmu.initialize();
    fmu
}

/// The row 28 drop's communication step (s).
const ROW_28_STEP: f64 = 1e-4;

/// Step `i` of the row 28 drop: AMB B fails at its start when i = 20 (t = 2 ms).
fn row_28_step(fmu: &Fmu, i: usize) {
    if i == 20 {
        assert_eq!(fmu.set_boolean(&[vr::AMB_B_ACTIVE], &[false]), OK);
    }
    let status = fmu.do_step(i as f64 * ROW_28_STEP, ROW_28_STEP);
    assert_eq!(status, OK, "{:#?}", fmu.log.take());
}

/// The energies of the balance: the drive's and the inputs' work, then the dissipations.
const WORKS: [u32; 2] = [vr::ENERGY_DRIVE, vr::ENERGY_AMB_INPUT];
const DISSIPATIONS: [u32; 5] = [
    vr::ENERGY_FRICTION,
    vr::ENERGY_CONTACT_DAMPING,
    vr::ENERGY_MOUNT_DAMPING,
    vr::ENERGY_RACE_DRAG,
    vr::ENERGY_AMB_DAMPING,
];

/// MODEL.md row 28 through the outputs: energy.balanceResidual over the drop stays below
/// 1e4 rtol of the run's largest term of the balance (|E - E0|, each work, each dissipation):
/// the integrator keeps each step's local error below rtol of the states' scales, the
/// residual is E's error, linear in the states' errors with the largest term as its scale,
/// and the drop's ~1e3 steps (its events, 40 ms at steps of tens of microseconds) add up to
/// at most 1e4 local errors; at rtol 1e-10 that is row 28's 1e-6. The output is also the
/// balance recomputed from the other outputs, E - E0 - (works - dissipations) with E
/// energy.mechanical and E0 its start value plus its jump where AMB B fails (energy.mechanical
/// just before and after ambB.active is set false), to 1e-12 of the largest term. Both bearings
/// touch, the mounts move and the races spin (the terms are live).
#[test]
fn the_energy_balance_residual_stays_within_the_tolerance() {
    let rtol = 1e-10;
    let fmu = row_28_drop();
    let e0 = fmu.real(vr::ENERGY_MECHANICAL);
    assert_eq!(fmu.real(vr::ENERGY_BALANCE_RESIDUAL), 0.0, "at the start");
    let (mut worst, mut largest, mut definition) = (0.0_f64, 0.0_f64, 0.0_f64);
    // E0 moves by the energy of AMB B's spring when it fails.
    let mut e0 = e0;
    for i in 0..400 {
        if i == 20 {
            let before = fmu.real(vr::ENERGY_MECHANICAL);
            assert_eq!(fmu.set_boolean(&[vr::AMB_B_ACTIVE], &[false]), OK);
            e0 += fmu.real(vr::ENERGY_MECHANICAL) - before;
        }
        row_28_step(&fmu, i);
        let e = fmu.real(vr::ENERGY_MECHANICAL);
        let works: f64 = WORKS.iter().map(|&r| fmu.real(r)).sum();
        let dissipated: f64 = DISSIPATIONS.iter().map(|&r| fmu.real(r)).sum();
        let residual = fmu.real(vr::ENERGY_BALANCE_RESIDUAL);
        let terms = WORKS
            .iter()
            .chain(&DISSIPATIONS)
            .map(|&r| fmu.real(r).abs())
            .fold((e - e0).abs(), f64::max);
        largest = largest.max(terms);
        worst = worst.max(residual.abs());
        definition = definition.max((residual - (e - e0 - (works - dissipated))).abs());
    }
    let counts = [vr::BEARING_A_COUNT, vr::BEARING_B_COUNT].map(|r| fmu.integer(r));
    println!(
        "row 28 drop, 40 ms at rtol {rtol:e}: |energy.balanceResidual| <= {:.2e} of the largest \
         term {largest:.4e} J (bound {:.0e}); against its definition {:.1e}; onsets {counts:?}",
        worst / largest,
        1e4 * rtol,
        definition / largest
    );
    assert!(
        counts.iter().all(|&n| n >= 1),
        "both bearings touch: {counts:?}"
    );
    assert!(fmu.real(vr::BEARING_A_RACE_OMEGA).abs() > 0.0);
    assert!(fmu.real(vr::ENERGY_MOUNT_DAMPING) > 0.0);
    assert!(fmu.real(vr::ENERGY_DRIVE) > 0.0);
    assert!(
        worst <= 1e4 * rtol * largest,
        "residual {worst:e} J of {largest:e} J"
    );
    assert!(definition <= 1e-12 * largest, "{definition:e} J");
}

/// energy.mechanical at a communication point in contact (the row 28 drop after 20 ms)
/// equals the energy of docs/two-planes.md section 2 computed here from the state outputs and
/// the parameters, to 1e-12 relative: the kinetic energy of the Lagrangian,
/// 1/2 m |v_G|^2 + 1/2 It |P'|^2 + 1/2 Ip Omega^2 + 1/2 Ip Omega Im(P P'*), with the mass
/// centre's velocity v_G = (vx - e Omega sin theta, vy + e Omega cos theta) and the principal
/// axis's tilt P = (beta_y - i beta_x) + chi e^{i(theta + phi_chi)}; gravity m g (y + e sin
/// theta); the active AMB's spring 1/2 k |u(z_A)|^2; each contact's 2/5 kH delta^{5/2} (from
/// bearingA.penetration); each mount's 1/2 m_b |v_b|^2 + 1/2 k2 |x_b|^2 + m_b g y_b; each race's
/// 1/2 J omega_r^2.
#[test]
fn energy_mechanical_is_the_energy_of_the_state_outputs() {
    let fmu = row_28_drop();
    let h = ROW_28_STEP;
    let mut i = 0;
    // The first grid point after 20 ms with both bearings in contact.
    loop {
        row_28_step(&fmu, i);
        i += 1;
        let both = [vr::BEARING_A_ACTIVE, vr::BEARING_B_ACTIVE].map(|r| fmu.boolean(r));
        if i >= 200 && both == [true, true] {
            break;
        }
        assert!(i < 2000, "both bearings in contact at some point");
    }
    let r = |vr: u32| fmu.real(vr);
    let (m, e, ip, it) = (
        r(vr::ROTOR_M),
        r(vr::ROTOR_E),
        r(vr::ROTOR_IP),
        r(vr::ROTOR_IT),
    );
    let (chi, phi, g) = (r(vr::ROTOR_CHI), r(vr::ROTOR_PHI_CHI), r(vr::GRAVITY));
    let (x, y, vx, vy) = (
        r(vr::ROTOR_X),
        r(vr::ROTOR_Y),
        r(vr::ROTOR_VX),
        r(vr::ROTOR_VY),
    );
    let (bx, by, wx, wy) = (
        r(vr::ROTOR_BETA_X),
        r(vr::ROTOR_BETA_Y),
        r(vr::ROTOR_W_X),
        r(vr::ROTOR_W_Y),
    );
    let (theta, omega) = (r(vr::ROTOR_THETA), r(vr::ROTOR_OMEGA));
    let vg = (vx - e * omega * theta.sin(), vy + e * omega * theta.cos());
    let psi = theta + phi;
    let tilt = (by + chi * psi.cos(), -bx + chi * psi.sin());
    let rate = (wy - chi * omega * psi.sin(), -wx + chi * omega * psi.cos());
    let im_p_conj_rate = tilt.1 * rate.0 - tilt.0 * rate.1;
    let kinetic = 0.5 * m * (vg.0 * vg.0 + vg.1 * vg.1)
        + 0.5 * it * (rate.0 * rate.0 + rate.1 * rate.1)
        + 0.5 * ip * omega * omega
        + 0.5 * ip * omega * im_p_conj_rate;
    let z_a = r(vr::AMB_A_Z);
    let u_a = (x + z_a * by, y - z_a * bx);
    let spring = 0.5 * r(vr::AMB_A_K) * (u_a.0 * u_a.0 + u_a.1 * u_a.1);
    let gravity = m * g * (y + e * theta.sin());
    let bearings = [
        (
            vr::BEARING_A_PENETRATION,
            vr::BEARING_A_KH,
            [
                vr::BEARING_A_MOUNT_X,
                vr::BEARING_A_MOUNT_Y,
                vr::BEARING_A_MOUNT_VX,
                vr::BEARING_A_MOUNT_VY,
            ],
            [
                vr::BEARING_A_M,
                vr::BEARING_A_K,
                vr::BEARING_A_RACE_J,
                vr::BEARING_A_RACE_OMEGA,
            ],
        ),
        (
            vr::BEARING_B_PENETRATION,
            vr::BEARING_B_KH,
            [
                vr::BEARING_B_MOUNT_X,
                vr::BEARING_B_MOUNT_Y,
                vr::BEARING_B_MOUNT_VX,
                vr::BEARING_B_MOUNT_VY,
            ],
            [
                vr::BEARING_B_M,
                vr::BEARING_B_K,
                vr::BEARING_B_RACE_J,
                vr::BEARING_B_RACE_OMEGA,
            ],
        ),
    ];
    let own: f64 = bearings
        .iter()
        .map(|&(delta, kh, [mx, my, mvx, mvy], [mb, k2, j, wr])| {
            let delta = r(delta);
            assert!(delta > 0.0);
            let contact = 0.4 * r(kh) * delta.powf(2.5);
            let mount = 0.5 * r(mb) * (r(mvx).powi(2) + r(mvy).powi(2))
                + 0.5 * r(k2) * (r(mx).powi(2) + r(my).powi(2))
                + r(mb) * g * r(my);
            contact + mount + 0.5 * r(j) * r(wr).powi(2)
        })
        .sum();
    let expected = kinetic + spring + gravity + own;
    let got = r(vr::ENERGY_MECHANICAL);
    let relative = (got - expected).abs() / expected.abs();
    println!(
        "energy.mechanical at t = {:.4} s: {got:.15e} J, the formula {expected:.15e} J, \
         relative difference {relative:.1e}",
        i as f64 * h
    );
    assert!(relative <= 1e-12, "{relative:e}");
}

/// Before initialization the outputs see every parameter and start value set (the system the
/// FMU builds for them is rebuilt when one changes, docs/two-planes.md section 8): bearingA.x
/// follows rotor.x, bearingA.xs and, with a compliant mount, bearingA.mount.x; bearingA.N
/// follows bearingA.kH (N = kH delta^1.5 at delta' = 0: doubling kH doubles it, exactly).
#[test]
fn outputs_before_initialization_follow_the_parameters() {
    let fmu = ROTOR.instantiate("rotor", false);
    assert_eq!(fmu.setup(None, 0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.set_real(&[vr::ROTOR_X], &[1e-5]), OK);
    assert_eq!(fmu.real(vr::BEARING_A_X), 1e-5);
    assert_eq!(fmu.set_real(&[vr::BEARING_A_XS], &[4e-6]), OK);
    assert_eq!(fmu.real(vr::BEARING_A_X), 1e-5 - 4e-6);
    assert_eq!(fmu.set_real(&[vr::BEARING_A_MOUNT_X], &[2e-6]), OK);
    assert_eq!(
        fmu.real(vr::BEARING_A_X),
        1e-5 - 4e-6,
        "a fixed mount does not move"
    );
    assert_eq!(
        fmu.set_integer(&[vr::BEARING_A_MOUNT], &[Mount::Compliant.code()]),
        OK
    );
    assert_eq!(fmu.real(vr::BEARING_A_X), 1e-5 - 4e-6 - 2e-6);
    assert_eq!(fmu.set_real(&[vr::ROTOR_Y], &[-(CLEARANCE + 1e-6)]), OK);
    let n = fmu.real(vr::BEARING_B_N);
    assert!(n > 0.0, "in contact: N = {n}");
    assert_eq!(fmu.set_real(&[vr::BEARING_B_KH], &[4.8e9]), OK);
    assert_eq!(fmu.real(vr::BEARING_B_N), 2.0 * n);
    fmu.free();
}
