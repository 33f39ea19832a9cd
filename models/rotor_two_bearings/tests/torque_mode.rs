//! Torque mode (docs/two-planes.md section 2, "Torque mode"): the spin Ω a state, every
//! equation from one Lagrangian with the static and couple unbalance. Checked against the
//! specification's MODEL.md section 9.1: row 27 (energy conservation, and the free spin) and row
//! 28 (the energy balance with everything on). Measured values print with `--nocapture`.

use rotor_aux_bearing::model::{ContactLaw, DriveMode, FrictionModel, Mount, RaceModel};
use rotor_aux_bearing::solver::{Integrator, SolverSettings};
use rotor_two_bearings::contacts::{event, quadrature};
use rotor_two_bearings::parameters::{A, B};
use rotor_two_bearings::state::{State, BEARING_STATES, N, OMEGA, VX, VY, W_X, W_Y, Y};
use rotor_two_bearings::{scenarios, Inputs, Parameters, TwoBearingSystem};

fn settings(rtol: f64) -> SolverSettings {
    SolverSettings {
        rtol,
        ..SolverSettings::default()
    }
}

/// The default rotor in torque mode with both unbalances (χ = 1e-4 rad at φ_χ = 0.7 rad, the
/// static e of Table 1), no dissipation anywhere: AMB dampers d = 0, Hunt–Crossley α = 0,
/// μ = 0.
fn conservative() -> Parameters {
    let mut p = Parameters {
        drive_mode: DriveMode::Torque,
        couple_angle: 1e-4,
        couple_phase: 0.7,
        ..Parameters::default()
    };
    for amb in &mut p.amb {
        amb.damping = 0.0;
    }
    for b in &mut p.bearing {
        b.params.hunt_crossley_alpha = 0.0;
        b.params.friction_coefficient = 0.0;
        assert_eq!(b.params.contact_law, ContactLaw::Hertz);
    }
    p
}

/// Spinning at `omega` (rad/s), moving sideways at `speed` (m/s) and tilting at `tilt_rate`
/// (rad/s) about x and y.
fn launched(omega: f64, speed: f64, tilt_rate: f64) -> State {
    let mut y0 = [0.0; N];
    y0[OMEGA] = omega;
    y0[VX] = speed;
    y0[VY] = 0.3 * speed;
    y0[W_X] = tilt_rate;
    y0[W_Y] = -0.5 * tilt_rate;
    y0
}

/// What a conservative run shows: the largest |E − E0| over the run's grid, E0, the largest
/// |E − ½ I_p Ω² − (E0 − ½ I_p Ω0²)| (the exchange between the spin and the rest), the onsets
/// per bearing and the range of Ω.
struct Run {
    drift: f64,
    energy: f64,
    exchanged: f64,
    onsets: [u64; 2],
    omega_range: [f64; 2],
}

fn run(p: Parameters, y0: State, t_end: f64, rtol: f64) -> Run {
    let mut sys = TwoBearingSystem::new(p, Inputs::default(), &y0).expect("valid");
    let mut solver = sys.integrator(settings(rtol), 0.0, y0);
    let e0 = sys.energy(0.0, &y0);
    let spin = |y: &State| 0.5 * p.polar_inertia * y[OMEGA] * y[OMEGA];
    let rest0 = e0 - spin(&y0);
    let (mut drift, mut exchanged) = (0.0_f64, 0.0_f64);
    let mut omega_range = [y0[OMEGA]; 2];
    let steps = 400;
    for i in 1..=steps {
        let t = t_end * f64::from(i) / f64::from(steps);
        solver.advance_to(&mut sys, t).expect("integrates");
        let y = *solver.state();
        let e = sys.energy(t, &y);
        drift = drift.max((e - e0).abs());
        exchanged = exchanged.max((e - spin(&y) - rest0).abs());
        omega_range = [omega_range[0].min(y[OMEGA]), omega_range[1].max(y[OMEGA])];
    }
    Run {
        drift,
        energy: e0,
        exchanged,
        onsets: sys.bearings.map(|b| b.contact_count),
        omega_range,
    }
}

/// Row 27 (MODEL.md 9.1), the free spin: torque mode, no contact (Ω0 = 600 rad/s, away from
/// both critical speeds, so that the undamped unbalance orbits stay inside the clearance; the
/// AMBs hold the rotor launched at 0.02 m/s and 0.5 rad/s of tilt rate), no damping, both
/// unbalances, 0.2 s at rtol 1e-12: E = T + V of the Lagrangian is constant to 1e-8 relative.
/// E is mostly the spin's ½ I_p Ω², so the drift is also bounded by 1e-6 of the largest
/// exchange between the spin and the rest (through e and χ Ω varies): a check that the
/// equations are those of the Lagrangian whose energy E is.
#[test]
fn row_27_free_spin_keeps_the_energy() {
    let p = conservative();
    let r = run(p, launched(600.0, 0.02, 0.5), 0.2, 1e-12);
    let rel = r.drift / r.energy;
    println!(
        "row 27 free spin: E0 = {:.9} J, max |E − E0| = {:.3e} J (rel {rel:.2e}; {:.2e} of the \
         largest exchange {:.3e} J), Ω in [{:.9}, {:.9}] rad/s, onsets {:?}",
        r.energy,
        r.drift,
        r.drift / r.exchanged,
        r.exchanged,
        r.omega_range[0],
        r.omega_range[1],
        r.onsets
    );
    assert_eq!(r.onsets, [0, 0], "the free spin touched a bearing");
    assert!(r.omega_range[1] > r.omega_range[0], "Ω did not vary");
    assert!(rel <= 1e-8, "E drifts by {rel:e}");
    assert!(r.drift <= 1e-6 * r.exchanged, "E drifts by {:e} J", r.drift);
}

/// Row 27 (MODEL.md 9.1): torque mode, no damping (AMB dampers off, α = 0), no friction
/// (μ = 0), static and couple unbalance, the AMBs' springs on; launched sideways at 0.5 m/s
/// and tilting, the rotor rattles through both bearings, at least 100 impacts in each
/// (0.25 s). E = T + V (the Lagrangian's kinetic energy, the AMB springs, the contacts' elastic
/// energy) is constant to 1e-6 relative (rtol 1e-11), and also to 1e-6 of the largest
/// exchange between the spin and the rest (the stricter scale; see the free spin).
#[test]
fn row_27_energy_conservation_with_impacts_in_both_bearings() {
    let p = conservative();
    let r = run(p, launched(857.0, 0.5, 3.0), 0.25, 1e-11);
    let rel = r.drift / r.energy;
    println!(
        "row 27 impacts: onsets A {}, B {}; E0 = {:.9} J, max |E − E0| = {:.3e} J (rel {rel:.2e}; \
         {:.2e} of the largest exchange {:.3e} J), Ω in [{:.6}, {:.6}] rad/s",
        r.onsets[A],
        r.onsets[B],
        r.energy,
        r.drift,
        r.drift / r.exchanged,
        r.exchanged,
        r.omega_range[0],
        r.omega_range[1],
    );
    assert!(
        r.onsets.iter().all(|n| *n >= 100),
        "fewer than 100 impacts: {:?}",
        r.onsets
    );
    assert!(rel <= 1e-6, "E drifts by {rel:e}");
    assert!(r.drift <= 1e-6 * r.exchanged, "E drifts by {:e} J", r.drift);
}

/// The energy balance E − E0 − (W_drive + W_inputs − Σ dissipations) over a run.
struct Balance {
    /// The largest |residual| / largest term at one point.
    worst_at_a_point: f64,
    /// The largest |residual| (J).
    worst: f64,
    /// The largest term of the balance over the run (J).
    largest: f64,
}

/// Integrates `sys` from the solver's start to `t_end`, the balance checked at 400 points.
fn balance_over(
    sys: &mut TwoBearingSystem,
    solver: &mut Integrator<N, { quadrature::COUNT }, { event::COUNT }>,
    t_end: f64,
) -> Balance {
    let y0 = *solver.state();
    let e0 = sys.energy(solver.t(), &y0);
    let mut b = Balance {
        worst_at_a_point: 0.0,
        worst: 0.0,
        largest: 0.0,
    };
    for i in 1..=400 {
        let t = t_end * f64::from(i) / 400.0;
        solver.advance_to(sys, t).expect("integrates");
        let (residual, scale) = sys.energy_balance(t, solver.state(), solver.quadratures(), e0);
        b.worst_at_a_point = b.worst_at_a_point.max(residual.abs() / scale);
        b.worst = b.worst.max(residual.abs());
        b.largest = b.largest.max(scale);
    }
    b
}

/// Row 28 (MODEL.md 9.1): the energy balance with everything on: torque mode with a drive
/// torque of 0.05 N m, rotating races (drag b, T_c of the planar defaults), compliant mounts
/// (m_b, k2, d2 of the planar defaults), Hertz with α = 5 s/m, the regularised friction
/// μ = 0.015, both unbalances, gravity, both AMBs with their dampers and external force inputs
/// (3 N and −2 N), launched sideways at 0.4 m/s and tilting, 0.1 s. The residual
/// E − E0 − (W_drive + W_inputs − Σ dissipations) stays below 1e-6 of the balance's largest
/// term at every point of the grid (rtol 1e-11).
#[test]
fn row_28_energy_balance_with_everything_on() {
    let mut p = Parameters {
        drive_mode: DriveMode::Torque,
        couple_angle: 1e-4,
        couple_phase: 0.7,
        gravity: 9.81,
        ..Parameters::default()
    };
    for b in &mut p.bearing {
        b.params.mount = Mount::Compliant;
        b.params.race_model = RaceModel::Rotating;
        assert_eq!(b.params.friction_model, FrictionModel::Regularised);
        assert!(b.params.friction_coefficient > 0.0 && b.params.hunt_crossley_alpha > 0.0);
    }
    let mut inputs = Inputs {
        drive_torque: 0.05,
        ..Inputs::default()
    };
    inputs.amb_force[A].x = 3.0;
    inputs.amb_force[B].y = -2.0;
    let y0 = launched(857.0, 0.4, 2.0);
    let mut sys = TwoBearingSystem::new(p, inputs, &y0).expect("valid");
    let mut solver = sys.integrator(settings(1e-11), 0.0, y0);
    let balance = balance_over(&mut sys, &mut solver, 0.1);
    let (worst, largest) = (balance.worst_at_a_point, balance.largest);
    let q = solver.quadratures();
    let y = solver.state();
    let terms = [
        ("drive", q[quadrature::DRIVE_WORK]),
        ("inputs", q[quadrature::EXTERNAL_WORK]),
        ("AMB damping", q[quadrature::AMB_DAMPING]),
        ("friction A", q[quadrature::FRICTION_HEAT + A]),
        ("friction B", q[quadrature::FRICTION_HEAT + B]),
        ("contact damping A", q[quadrature::CONTACT_DAMPING + A]),
        ("contact damping B", q[quadrature::CONTACT_DAMPING + B]),
        ("mount damping A", q[quadrature::MOUNT_DAMPING + A]),
        ("mount damping B", q[quadrature::MOUNT_DAMPING + B]),
        ("race drag A", q[quadrature::RACE_DRAG + A]),
        ("race drag B", q[quadrature::RACE_DRAG + B]),
    ];
    println!(
        "row 28: largest |residual| / largest term = {worst:.2e} (largest term {largest:.4e} J); \
         onsets {:?}; ω_r = {:.3}, {:.3} rad/s, Ω = {:.6} rad/s at the end; {terms:?}",
        sys.bearings.map(|b| b.contact_count),
        y[BEARING_STATES[A].omega_r],
        y[BEARING_STATES[B].omega_r],
        y[OMEGA],
    );
    // Every term of the balance is exercised.
    for (name, value) in terms {
        assert!(value.abs() > 0.0, "{name} is zero");
    }
    assert!(sys.bearings.iter().all(|b| b.contact_count > 0));
    assert!(worst <= 1e-6, "residual {worst:e} of the largest term");
}

/// The friction torque acts on the spin: a rotor resting on a slipping contact in torque mode
/// with no drive slows down (Ω falls), as R f < 0 on it. Checked as a sign: Ω at the end below
/// Ω0 by more than 1e-9 relative; and the energies: the loss of ½ I_p Ω² is covered by the
/// heat (the row-28 balance, 1e-6).
#[test]
fn friction_brakes_the_spin_in_torque_mode() {
    let mut p = Parameters {
        drive_mode: DriveMode::Torque,
        gravity: 9.81,
        eccentricity: 0.0,
        ..Parameters::default()
    };
    for amb in &mut p.amb {
        amb.active = false;
    }
    let c = p.bearing[A].params.clearance;
    let mut y0 = [0.0; N];
    y0[OMEGA] = 857.0;
    y0[Y] = -(c - 1e-6);
    let mut sys = TwoBearingSystem::new(p, Inputs::default(), &y0).expect("valid");
    let mut solver = sys.integrator(settings(1e-10), 0.0, y0);
    let e0 = sys.energy(0.0, &y0);
    solver.advance_to(&mut sys, 0.05).expect("integrates");
    let y = *solver.state();
    let (residual, scale) = sys.energy_balance(0.05, &y, solver.quadratures(), e0);
    println!(
        "friction brake: Ω {:.6} → {:.6} rad/s, residual {:.2e} of {scale:.3e} J",
        y0[OMEGA],
        y[OMEGA],
        residual.abs() / scale
    );
    assert!(y[OMEGA] < y0[OMEGA] * (1.0 - 1e-9), "Ω = {}", y[OMEGA]);
    assert!(residual.abs() <= 1e-6 * scale);
}

/// Row 28 (MODEL.md 9.1) with the stick–slip law (docs/two-planes.md section 6), the set-up
/// `models/rotor_two_bearings/src/scenarios.rs::row_28_stick_slip`: torque mode
/// (Ω0 = 300 rad/s, no drive torque), rotating races with a light ring (J = 2e-7 kg m², so
/// that they catch up within the run), bearings at z_1 = −0.08, z_2 = +0.16 m (they carry
/// 2/3 and 1/3 of the weight, so their races catch up at different times), Hertz with α = 5
/// s/m, gravity, AMBs off, e = χ = 0; released 1 µm above the race, 0.08 s. The friction
/// spins the races up and brakes the spin until each contact sticks: while sticking the
/// friction does no heat, its work on the rotor and the race balances exactly. The residual
/// E − E0 − (W_drive − Σ dissipations) stays below 1e-6 of the run's largest term at every
/// point of the grid (rtol 1e-11), and both bearings stick. Measured: 7.2e-12; the sticks at
/// 0.0212 and 0.0510 s (a settled rotor's spin-up, not a chaotic drop).
#[test]
fn row_28_energy_balance_with_stick_slip() {
    let s = scenarios::row_28_stick_slip();
    let y0 = s.start;
    let mut sys = TwoBearingSystem::new(s.params, s.inputs, &y0).expect("valid");
    let mut solver = sys.integrator(s.settings(), 0.0, y0);
    let balance = balance_over(&mut sys, &mut solver, s.duration);
    // Against the largest term of the whole run: the first points, the rotor still in
    // flight, have no terms to speak of.
    let (worst, largest) = (balance.worst / balance.largest, balance.largest);
    let q = solver.quadratures();
    let y = solver.state();
    println!(
        "row 28 stick–slip: largest |residual| / largest term = {worst:.2e} (largest term \
         {largest:.4e} J); sticks {:?}, first at {:?} s; modes sticking {:?}; heat {:.4e}, {:.4e} J; \
         ω_r = {:.3}, {:.3} rad/s, Ω = {:.4} rad/s at the end",
        sys.bearings.map(|b| b.stick_count),
        sys.bearings.map(|b| b.first_stick),
        sys.bearings.map(|b| b.mode.sticking),
        q[quadrature::FRICTION_HEAT + A],
        q[quadrature::FRICTION_HEAT + B],
        y[BEARING_STATES[A].omega_r],
        y[BEARING_STATES[B].omega_r],
        y[OMEGA],
    );
    assert!(sys.bearings.iter().all(|b| b.stick_count > 0), "both stick");
    assert!(q[quadrature::FRICTION_HEAT + A] > 0.0 && q[quadrature::FRICTION_HEAT + B] > 0.0);
    assert!(worst <= 1e-6, "residual {worst:e} of the largest term");
}
