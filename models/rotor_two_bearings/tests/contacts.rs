//! The two auxiliary bearings' contacts (docs/two-planes.md section 6), checked against the
//! specification's MODEL.md section 9.1: row 26 (the static load split), row 22 in part (the
//! symmetric reduction against the planar `Simulation` over a drop), and an asymmetric drop
//! whose onsets are located on the gap. Measured values print with `--nocapture`.

use nalgebra::Vector2;
use rotor_aux_bearing::model::contact::slip_acceleration;
use rotor_aux_bearing::model::system::{quadrature as planar_quadrature, state as planar_state};
use rotor_aux_bearing::model::{
    BearingParameters, ContactLaw, DriveMode, FrictionModel, Inputs as PlanarInputs, Mount,
    Parameters as Planar, RaceModel, Ramp, RotorSystem,
};
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::{HybridSystem, Integrator, SolverSettings};
use rotor_two_bearings::contacts::{
    bearing_kinematics, event, quadrature, race_surface, relative_acceleration,
};
use rotor_two_bearings::parameters::{A, B};
use rotor_two_bearings::scenarios::symmetric_reduction;
use rotor_two_bearings::state::{
    station, State, BEARING_STATES, BETA_X, BETA_Y, N, OMEGA, THETA, VX, VY, W_X, X, Y,
};
use rotor_two_bearings::{Inputs, Parameters, SpeedRamp, TwoBearingSystem};

type TwoPlaneIntegrator = Integrator<N, { quadrature::COUNT }, { event::COUNT }>;

const G: f64 = 9.81;

fn settings(rtol: f64) -> SolverSettings {
    SolverSettings {
        rtol,
        ..SolverSettings::default()
    }
}

/// Gravity on, both AMBs off, no couple unbalance; the bearings of the planar defaults.
fn dropped(mut p: Parameters) -> Parameters {
    p.gravity = G;
    p.couple_angle = 0.0;
    for amb in &mut p.amb {
        amb.active = false;
    }
    p
}

fn spinning(omega: f64) -> Inputs {
    Inputs {
        drive: SpeedRamp::constant(omega),
        ..Inputs::default()
    }
}

/// Row 26 (MODEL.md 9.1): static load split. Gravity, AMBs off, e = χ = 0, Ω = 0, bearings at
/// z_1 = −0.08, z_2 = +0.16 m, Hertz (kH = 2.4e9 each, α = 5 s/m). Released 10 µm above the
/// touching position, the rotor bounces and settles on both bearings through the contact
/// damping (1.5 s, about 60 decay times of the slowest mode). At rest the lever rule gives
/// N_1 = m g z_2/(z_2 − z_1) = 21.9744 N, N_2 = m g (−z_1)/(z_2 − z_1) = 10.9872 N and
/// δ_k = (N_k/kH)^{2/3} = 4.37660, 2.75709 µm; 1e-6 relative to MODEL.md's values (which are
/// printed to 6 digits, each within 1e-6 of the formula).
#[test]
fn row_26_static_load_split() {
    let mut p = dropped(Parameters::default());
    p.eccentricity = 0.0;
    p.bearing[A].z = -0.08;
    p.bearing[B].z = 0.16;
    for b in &mut p.bearing {
        assert_eq!(b.params.contact_law, ContactLaw::Hertz);
    }
    let c = p.bearing[A].params.clearance;
    let mut y0 = [0.0; N];
    y0[Y] = -(c - 1e-5);
    let mut sys = TwoBearingSystem::new(p, spinning(0.0), &y0).expect("valid");
    let mut solver = sys.integrator(settings(1e-10), 0.0, y0);
    solver.advance_to(&mut sys, 1.5).expect("integrates");
    let y = *solver.state();
    let t = solver.t();
    let expected = [(21.9744, 4.37660e-6), (10.9872, 2.75709e-6)];
    for (k, (n_expected, delta_expected)) in expected.into_iter().enumerate() {
        let n = sys.normal_force(k, t, &y).expect("bearing A or B");
        let delta = bearing_kinematics(&p.bearing[k], k, &y).penetration;
        let kh = p.bearing[k].params.hertz_stiffness;
        let formula = (n_expected / kh).powf(2.0 / 3.0);
        let (en, ed) = (
            (n - n_expected).abs() / n_expected,
            (delta - delta_expected).abs() / delta_expected,
        );
        println!(
            "row 26 bearing {k}: N = {n:.9} N (rel {en:.2e}), δ = {:.9} µm (rel {ed:.2e} to \
             MODEL.md, {:.2e} to the formula), contacts {}",
            delta * 1e6,
            (delta - formula).abs() / formula,
            sys.bearings[k].contact_count
        );
        assert!(
            (formula - delta_expected).abs() <= 1e-6 * delta_expected,
            "{formula}"
        );
        assert!(en <= 1e-6, "N_{k} = {n}");
        assert!(ed <= 1e-6, "δ_{k} = {delta}");
        assert!(sys.bearings[k].mode.in_contact);
    }
    // At rest: the lever rule holds only for a rotor that has stopped moving; both stations'
    // speeds below 1e-9 of c ω_n (ω_n the planar 856.87 rad/s).
    for b in &p.bearing {
        let speed = station(&y, b.z).velocity.norm() / (c * 856.87);
        assert!(speed <= 1e-9, "still moving: {speed:e}");
    }
    // The heat went into the contact damping and the friction: positive, finite.
    let q = solver.quadratures();
    assert!(q.iter().all(|v| v.is_finite() && *v >= 0.0), "{q:?}");
    assert!(q[quadrature::CONTACT_DAMPING + A] > 0.0 && q[quadrature::CONTACT_DAMPING + B] > 0.0);
}

/// What a run records: the time of each contact onset or loss and the rotor's (x, y) at the
/// output grid.
#[derive(Debug, Default)]
struct Record {
    /// (time, the mode's (in contact, N clamped, sticking) after the switch): onsets, losses,
    /// the Hunt–Crossley clamp's releases and restorations, sticks and slips.
    switches: Vec<(f64, (bool, bool, bool))>,
    grid: Vec<[f64; 2]>,
    /// The bearing's mount displacement (x_b, y_b) and its race's spin ω_r at the output grid.
    bearing_grid: Vec<[f64; 3]>,
    /// The rotor's spin Ω at the output grid (a state in torque mode).
    spin: Vec<f64>,
    /// The largest normal force at the end (N).
    peak: f64,
    /// The friction heat, the contact damping, the mount damping and the race drag at the end
    /// (J).
    energies: [f64; 4],
}

const GRID: f64 = 5e-4;

/// The planar drop: each output point of the grid and each event up to `t_end`.
fn planar_drop(p: Planar, inputs: PlanarInputs, y0: &State, t_end: f64, rtol: f64) -> Record {
    let mut y = [0.0; planar_state::COUNT];
    (y[planar_state::X], y[planar_state::Y]) = (y0[X], y0[Y]);
    (y[planar_state::VX], y[planar_state::VY]) = (y0[VX], y0[VY]);
    y[planar_state::THETA] = y0[THETA];
    y[planar_state::OMEGA] = y0[OMEGA];
    let mut sim = Simulation::new(p, inputs, settings(rtol), 0.0, y).expect("valid");
    let mut record = Record::default();
    let steps = (t_end / GRID).round() as usize;
    for i in 1..=steps {
        let t = GRID * i as f64;
        loop {
            let mode = |sim: &Simulation| {
                let m = sim.system().mode;
                (m.in_contact, m.damping_clamped, m.sticking)
            };
            let before = mode(&sim);
            let (_, event) = sim.advance_to_first_event(t).expect("integrates");
            match event {
                Some(te) => {
                    let after = mode(&sim);
                    if after != before {
                        record.switches.push((te, after));
                    }
                }
                None => break,
            }
        }
        let y = sim.state();
        record.grid.push([y[planar_state::X], y[planar_state::Y]]);
        record.bearing_grid.push([
            y[planar_state::XB],
            y[planar_state::YB],
            y[planar_state::OMEGA_R],
        ]);
        record.spin.push(y[planar_state::OMEGA]);
    }
    record.peak = sim.system().peak_normal_force;
    let q = sim.quadratures();
    record.energies = [
        q[planar_quadrature::FRICTION_HEAT],
        q[planar_quadrature::CONTACT_DAMPING],
        q[planar_quadrature::MOUNT_DAMPING],
        q[planar_quadrature::RACE_DRAG],
    ];
    record
}

/// The two-plane drop, recorded as [`planar_drop`], bearing by bearing; the largest |β| seen.
fn two_plane_drop(
    sys: &mut TwoBearingSystem,
    solver: &mut TwoPlaneIntegrator,
    t_end: f64,
) -> ([Record; 2], f64) {
    let mut records = [Record::default(), Record::default()];
    let mut beta = 0.0_f64;
    let steps = (t_end / GRID).round() as usize;
    for i in 1..=steps {
        let t = GRID * i as f64;
        loop {
            let before = sys
                .bearings
                .map(|b| (b.mode.in_contact, b.mode.damping_clamped, b.mode.sticking));
            let (_, event) = solver.advance_to_first_event(sys, t).expect("integrates");
            let y = solver.state();
            beta = beta.max(y[BETA_X].abs()).max(y[BETA_Y].abs());
            match event {
                Some(te) => {
                    for k in 0..2 {
                        let m = sys.bearings[k].mode;
                        let after = (m.in_contact, m.damping_clamped, m.sticking);
                        if after != before[k] {
                            records[k].switches.push((te, after));
                        }
                    }
                }
                None => break,
            }
        }
        let y = solver.state();
        for (record, s) in records.iter_mut().zip(BEARING_STATES) {
            record.grid.push([y[X], y[Y]]);
            record.bearing_grid.push([y[s.xb], y[s.yb], y[s.omega_r]]);
            record.spin.push(y[OMEGA]);
        }
    }
    let q = solver.quadratures();
    for (k, (record, bearing)) in records.iter_mut().zip(&sys.bearings).enumerate() {
        record.peak = bearing.peak_normal_force;
        record.energies = [
            q[quadrature::FRICTION_HEAT + k],
            q[quadrature::CONTACT_DAMPING + k],
            q[quadrature::MOUNT_DAMPING + k],
            q[quadrature::RACE_DRAG + k],
        ];
    }
    (records, beta)
}

/// How row 22's runs start: from the centre moving sideways at the speed (m/s), or at rest on
/// the race (row 18's spin-up).
#[derive(Clone, Copy, Debug)]
enum Start {
    Sideways(f64),
    Resting,
}

/// Row 22 (MODEL.md 9.1), in part: the symmetric reduction without the FMU. The default
/// two-plane rotor is symmetric (z_A = −z_B, z_1 = −z_2, χ = 0); each bearing gets kH/2
/// (Hertz) or kc/2 (linear) of the planar model and its c, α, μ, R; each AMB k1/2, d1/2. Drops
/// with gravity, the fixed race and the regularised friction at Ω = 857 rad/s, released from
/// the centre moving sideways, 40 ms, against the planar `Simulation` at the same solver
/// settings (DOP853, rtol 1e-13): both laws with the AMBs off (0.05 m/s: rubbing bounces), and
/// the Hertz law with the AMBs on (0.3 m/s: the AMB pulls the rotor off the race faster than
/// 1/(1.5 α) = 0.133 m/s, so N is clamped at 0 before the loss: the damping-clamped mode and
/// its events). Checked: x and y on a 0.5 ms grid to 1e-9 c; each onset, loss, release and
/// restoration of N (both bearings together) to 1e-9 s; |β| ≤ 1e-15; and each bearing's
/// running peak N_k, doubled, against the planar peak N to 1e-9 relative (both located as
/// maxima between step ends: A's is monitored, and B's is observed at the same points); the
/// friction heat and the contact damping of both bearings together against the planar ones to
/// 1e-9 of their sum.
///
/// β stays exactly 0: with β = 0 both stations see the same u, u' bit for bit, so the two
/// contact forces are equal, as are the two AMB forces, and their moments −z F + z F cancel
/// exactly; χ = 0. The two integrations agree to their truncation error, not bit for bit:
/// the error norms differ (9 states and 4 quadratures against the planar 5 and 7), so the step
/// sequences do. Measured: Hertz 1.5e-10 c and 1.1e-12 s, linear 5.3e-12 c and 1.7e-14 s, the
/// clamping run 3.5e-12 c and 3.2e-14 s; peaks 2.8e-11, 1.0e-12, 1.3e-12; energies 2.3e-11, 9.3e-13, 1.1e-12; at rtol 1e-12 the first Hertz drop misses the position
/// bound (4.8e-9 c; δ^{3/2} is not smooth at the onsets).
///
/// The stick–slip law: the drops above with it (their slips stay away from 0 for 40 ms, so
/// they check its slipping force ±μ N and direction), and row 18's race spin-up (e = 0, the
/// rotor at rest on the rotating races at the lean atan μ, Ω = 857 rad/s, until 20 ms after
/// the race has caught up): both bearings stick at the instant the planar contact does (the
/// 2×2 system of two sticking contacts, docs/two-planes.md section 6), which is row 18's t*
/// to 1e-3 rel, and the motion while sticking (the rotor's swing, the races rolling with it)
/// stays the planar one: x, y, ω_r to 1e-9, the stick time to 1e-9 s. Measured: stick at
/// 0.3776860 s (t* = 0.377688 s), |Δt| 8.1e-14 s, 4.5e-12 c, ω_r 7.0e-12, energies 3.8e-13.
#[test]
fn row_22_symmetric_reduction_against_the_planar_drop() {
    let rtol = 1e-13;
    let mut failures = Vec::new();
    use Start::{Resting, Sideways};
    let fixed = (Mount::Fixed, RaceModel::Fixed);
    let free = (Mount::Compliant, RaceModel::Rotating);
    use ContactLaw::{Hertz, PiecewiseLinear as Linear};
    use DriveMode::{Speed, Torque};
    use FrictionModel::{Regularised, StickSlip};
    let (drop, pull_off) = (Sideways(0.05), Sideways(0.3));
    let spinning_race = (Mount::Fixed, RaceModel::Rotating);
    for (law, start, amb_active, (mount, race), drive, friction) in [
        (Hertz, drop, false, fixed, Speed, Regularised),
        (Linear, drop, false, fixed, Speed, Regularised),
        (Hertz, pull_off, true, fixed, Speed, Regularised),
        (Hertz, drop, false, free, Speed, Regularised),
        (Linear, drop, false, free, Speed, Regularised),
        (Hertz, drop, false, free, Torque, Regularised),
        (Hertz, drop, false, free, Speed, StickSlip),
        (Hertz, drop, false, free, Torque, StickSlip),
        (Hertz, drop, false, spinning_race, Speed, StickSlip),
        // Row 18's race spin-up, the race catching up and sticking (both bearings at once).
        (Hertz, Resting, false, spinning_race, Speed, StickSlip),
    ] {
        let planar = Planar {
            gravity: G,
            drive_mode: drive,
            // Row 18's spin-up has no unbalance (e = 0), the drops the default's.
            eccentricity: match start {
                Resting => 0.0,
                Sideways(_) => Planar::default().eccentricity,
            },
            bearing: BearingParameters {
                contact_law: law,
                friction_model: friction,
                mount,
                race_model: race,
                ..Planar::default().bearing
            },
            ..Planar::default()
        };
        let planar_inputs = PlanarInputs {
            amb_active,
            drive_speed: Ramp::constant(857.0),
            ..PlanarInputs::default()
        };
        let p = symmetric_reduction(&planar, amb_active);
        let mut y0 = [0.0; N];
        let mut t_end = 0.04;
        let mut t_star = None;
        match start {
            Sideways(speed) => y0[VX] = speed,
            Resting => {
                // At rest on the race at the lean atan μ (N = m g/√(1 + μ²) carried by N and
                // μ N), the Hertz penetration of N (N/2 on kH/2 per bearing: the same δ); the
                // race catches up at row 18's t* = −(J/b) ln(1 − b ω*/A), A = μ N R_r − T_c,
                // ω* = R Ω/R_r.
                let mu = planar.friction_coefficient;
                let n = planar.mass * G / (1.0 + mu * mu).sqrt();
                let delta = (n / planar.hertz_stiffness).powf(2.0 / 3.0);
                let r = planar.clearance + delta;
                (y0[X], y0[Y]) = (
                    -r * mu / (1.0 + mu * mu).sqrt(),
                    -r / (1.0 + mu * mu).sqrt(),
                );
                let rr = planar.race_radius();
                let drive = mu * n * rr - planar.race_drag_coulomb;
                let omega_star = planar.contact_radius * 857.0 / rr;
                let (j, b) = (planar.race_inertia, planar.race_drag_viscous);
                let t = -(j / b) * (1.0 - b * omega_star / drive).ln();
                t_star = Some(t);
                t_end = GRID * ((t + 0.02) / GRID).ceil();
            }
        }
        if drive == Torque {
            // The spin's start; the drive torque is 0 (both models' default input).
            y0[OMEGA] = 857.0;
        }
        let reference = planar_drop(planar, planar_inputs, &y0, t_end, rtol);
        let mut sys = TwoBearingSystem::new(p, spinning(857.0), &y0).expect("valid");
        let mut solver = sys.integrator(settings(rtol), 0.0, y0);
        let (records, beta) = two_plane_drop(&mut sys, &mut solver, t_end);
        let c = planar.clearance;
        let position = records[A]
            .grid
            .iter()
            .zip(&reference.grid)
            .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
            .fold(0.0, f64::max);
        // Each bearing's mount and race move as the planar bearing's: x_b, y_b to 1e-9 c, ω_r
        // to 1e-9 of c ω_n / R_r (the race speed whose surface moves at the positions' scale).
        let omega_scale = c * planar.natural_frequency() / planar.race_radius();
        let mut bearing_motion = [0.0_f64; 2];
        for record in &records {
            for (a, b) in record.bearing_grid.iter().zip(&reference.bearing_grid) {
                let d = (a[0] - b[0]).abs().max((a[1] - b[1]).abs()) / c;
                bearing_motion[0] = bearing_motion[0].max(d);
                bearing_motion[1] = bearing_motion[1].max((a[2] - b[2]).abs() / omega_scale);
            }
        }
        let race_end = reference.bearing_grid.last().map_or(0.0, |b| b[2]);
        // Torque mode: Ω as the planar Ω to 1e-9 of c ω_n / R (the spin whose journal surface
        // moves at the positions' scale).
        let spin_scale = c * planar.natural_frequency() / planar.contact_radius;
        let spin = records[A]
            .spin
            .iter()
            .zip(&reference.spin)
            .map(|(a, b)| (a - b).abs() / spin_scale)
            .fold(0.0, f64::max);
        let spin_change = reference.spin.last().map_or(0.0, |w| w - y0[OMEGA]);
        if spin > 1e-9 {
            failures.push(format!("{law:?} {drive:?}: Ω {spin:e}"));
        }
        if drive == Torque && spin_change >= 0.0 {
            failures.push(format!("{law:?}: the friction did not brake the spin"));
        }
        let mut switch_time = 0.0_f64;
        for record in &records {
            assert_eq!(record.switches.len(), reference.switches.len(), "{law:?}");
            for (a, b) in record.switches.iter().zip(&reference.switches) {
                assert_eq!(a.1, b.1, "{law:?}: switches of different kinds");
                switch_time = switch_time.max((a.0 - b.0).abs());
            }
        }
        // Each bearing carries half the planar load: N_k = N / 2.
        let peak = records
            .iter()
            .map(|r| (2.0 * r.peak - reference.peak).abs() / reference.peak)
            .fold(0.0, f64::max);
        // The energies of both bearings add up to the planar ones.
        let scale = reference.energies.iter().sum::<f64>();
        let energy = (0..4)
            .map(|i| {
                let sum = records[A].energies[i] + records[B].energies[i];
                (sum - reference.energies[i]).abs() / scale
            })
            .fold(0.0, f64::max);
        let clamps = reference.switches.iter().filter(|s| s.1 .1).count();
        // The drops' slips never reach 0 within 40 ms: these runs check the slipping law of
        // the stick–slip model (±μN with its direction); the sticks are row 22's spin-up run.
        let sticks = reference.switches.iter().filter(|s| s.1 .2).count();
        println!(
            "row 22 {law:?} {start:?}, AMBs on {amb_active}, {mount:?} mount, {race:?} race, {friction:?}: {} onsets, losses, clamps and sticks ({clamps} clamps, {sticks} sticks), largest |Δt| = {switch_time:.2e} s, \
             largest |Δx|, |Δy| = {:.2e} c, |β| ≤ {beta:e}, peak N {:.6} N (2 N_k rel {peak:.1e}), energies {:.6e} J (rel {energy:.1e}), \
             mount |Δx_b| {:.1e} c, race |Δω_r| {:.1e} of c ω_n/R_r (ω_r at the end {race_end:.3} rad/s), \
             {drive:?} mode: |ΔΩ| {spin:.1e} of c ω_n/R (Ω changed by {spin_change:.4} rad/s)",
            reference.switches.len(),
            position / c,
            reference.peak,
            scale,
            bearing_motion[0],
            bearing_motion[1],
        );
        if bearing_motion.iter().any(|d| *d > 1e-9) {
            failures.push(format!(
                "{law:?} {mount:?} {race:?}: mount, race {bearing_motion:?}"
            ));
        }
        if race == RaceModel::Rotating && race_end <= 0.0 {
            failures.push(format!("{law:?}: the race did not spin up ({race_end})"));
        }
        if energy > 1e-9 {
            failures.push(format!("{law:?}: energies {energy:e}"));
        }
        if peak > 1e-9 {
            failures.push(format!("{law:?}: peak N {peak:e}"));
        }
        if amb_active && clamps == 0 {
            failures.push(format!("{law:?} with the AMBs: no clamp"));
        }
        if let Some(t_star) = t_star {
            // The spin-up: the race catches up once and the contacts stick (both at once),
            // at row 18's t* (1e-3 rel, row 18's tolerance; the drag's sgn ramp makes it
            // earlier by about 6e-6 rel).
            let stick = reference.switches.iter().find(|s| s.1 .2).map(|s| s.0);
            println!("row 22 spin-up: stick at {stick:?} s, row 18's t* = {t_star:.6} s");
            match stick {
                Some(t) if (t - t_star).abs() <= 1e-3 * t_star => {}
                _ => failures.push(format!("spin-up: stick {stick:?}, t* {t_star}")),
            }
            if reference.switches.last().is_none_or(|s| !s.1 .2) {
                failures.push(format!("spin-up: {:?}", reference.switches));
            }
        } else if reference.switches.len() < 4 {
            failures.push(format!("{law:?}: {:?}", reference.switches));
        }
        if position > 1e-9 * c {
            failures.push(format!("{law:?}: |Δx| {:e} c", position / c));
        }
        if switch_time > 1e-9 {
            failures.push(format!("{law:?}: |Δt| {switch_time:e} s"));
        }
        if beta > 1e-15 {
            failures.push(format!("{law:?}: β = {beta:e}"));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

/// An asymmetric drop: bearings at z_1 = −0.08, z_2 = +0.16 m, gravity, AMBs off, Ω = 857
/// rad/s with the static unbalance, released centred, translating sideways and tilting (ω_x ≠
/// 0, so bearing B's end falls faster), 30 ms. Both bearings touch, at different times; at
/// each located onset the bearing's gap δ_k is 0 to 1e-12 c (the integrator's location of the
/// zero of the gap event function, docs/architecture.md, to its `event_time_tolerance`, here
/// 1e-15 s: |δ| ≤ δ' · 1e-15 s ≈ 1e-16 m = 3e-13 c at these impact speeds; measured 4e-15 c),
/// and the peak N and first impact are recorded per bearing.
#[test]
fn asymmetric_drop_locates_the_onsets_of_both_bearings() {
    let mut p = dropped(Parameters::default());
    p.bearing[A].z = -0.08;
    p.bearing[B].z = 0.16;
    let c = p.bearing[A].params.clearance;
    let mut y0 = [0.0; N];
    (y0[VX], y0[W_X]) = (0.03, 0.2);
    let mut sys = TwoBearingSystem::new(p, spinning(857.0), &y0).expect("valid");
    let mut solver = sys.integrator(
        SolverSettings {
            event_time_tolerance: 1e-15,
            ..settings(1e-10)
        },
        0.0,
        y0,
    );
    let mut worst = [0.0_f64; 2];
    let mut first_onset = [None; 2];
    while solver.t() < 0.03 {
        let before = sys.bearings.map(|b| b.contact_count);
        let (_, event) = solver
            .advance_to_first_event(&mut sys, 0.03)
            .expect("integrates");
        if let Some(t) = event {
            for k in 0..2 {
                if sys.bearings[k].contact_count > before[k] {
                    let gap = bearing_kinematics(&p.bearing[k], k, solver.state()).penetration;
                    worst[k] = worst[k].max(gap.abs() / c);
                    first_onset[k].get_or_insert(t);
                }
            }
        }
    }
    for k in 0..2 {
        let record = sys.bearings[k];
        println!(
            "bearing {k}: {} onsets, first at {:?} (impact {:?}), peak N {:.3} N, \
             largest |δ| at an onset {:.2e} c",
            record.contact_count,
            first_onset[k],
            record.first_impact,
            record.peak_normal_force,
            worst[k]
        );
        assert!(record.contact_count >= 1, "bearing {k} never touched");
        let (t, rate) = record.first_impact.expect("an impact");
        assert_eq!(Some(t), first_onset[k]);
        assert!(rate > 0.0, "an impact moves into the race: δ' = {rate}");
        assert!(record.peak_normal_force > 0.0);
        assert!(
            worst[k] <= 1e-12,
            "bearing {k}: gap {:e} c at an onset",
            worst[k]
        );
    }
    assert_ne!(first_onset[A], first_onset[B]);
    let q = solver.quadratures();
    assert!(q[quadrature::FRICTION_HEAT + A] > 0.0 && q[quadrature::FRICTION_HEAT + B] > 0.0);
}

/// The contact forces act at their stations consistently with the stations' motion (docs/
/// two-planes.md section 6: F_k at z_k, moment z_k × F_k): without any dissipation (α = 0,
/// μ = 0), unbalance, gravity or AMB, and at constant Ω (the gyroscopic moment does no work),
/// the energy ½ m |v|² + ½ I_t (ω_x² + ω_y²) + Σ_k E_el,k is constant over 0.1 s of impacts
/// in both bearings (at least 5 each); 1e-8 relative (rtol 1e-12), both contact laws.
/// Measured: Hertz 6.3e-10, linear 1.9e-10; the drift is the integrator's (Hertz: 3e-8 at
/// rtol 1e-10, 2.4e-11 at 1e-13). A wrong sign or arm of a
/// contact's moment would feed the tilt energy it does not take from the translation.
#[test]
fn conservative_contacts_keep_the_energy() {
    for law in [ContactLaw::Hertz, ContactLaw::PiecewiseLinear] {
        let mut p = dropped(Parameters::default());
        (p.gravity, p.eccentricity) = (0.0, 0.0);
        p.bearing[A].z = -0.08;
        p.bearing[B].z = 0.16;
        for b in &mut p.bearing {
            b.params.contact_law = law;
            b.params.hunt_crossley_alpha = 0.0;
            b.params.friction_coefficient = 0.0;
        }
        let mut y0 = [0.0; N];
        (y0[VX], y0[VY], y0[W_X]) = (0.05, -0.03, 0.4);
        let mut sys = TwoBearingSystem::new(p, spinning(857.0), &y0).expect("valid");
        let energy = |sys: &TwoBearingSystem, t: f64, y: &State| {
            sys.rotor().free_invariants(t, y).0 + sys.contact_energy(y)
        };
        let e0 = energy(&sys, 0.0, &y0);
        let mut solver = sys.integrator(settings(1e-12), 0.0, y0);
        let mut drift = 0.0_f64;
        for i in 1..=500 {
            let t = 2e-4 * i as f64;
            solver.advance_to(&mut sys, t).expect("integrates");
            drift = drift.max((energy(&sys, t, solver.state()) - e0).abs() / e0);
        }
        let counts = sys.bearings.map(|b| b.contact_count);
        println!("conservative contacts, {law:?}: {counts:?} onsets, energy drift {drift:.2e}");
        assert!(counts.iter().all(|&n| n >= 5), "{counts:?}");
        assert!(drift <= 1e-8, "{law:?}: drift {drift:e}");
    }
}

/// v_s,k' of bearing k at (t, y) in the system's modes: the right-hand side's station
/// acceleration relative to the mount, the spin's and the race's rates, through the planar
/// `slip_acceleration` (docs/two-planes.md section 6).
fn slip_rate(sys: &TwoBearingSystem, k: usize, t: f64, y: &State) -> f64 {
    let mut dydt = [0.0; N];
    let mut dqdt = [0.0; quadrature::COUNT];
    sys.derivatives(t, y, &mut dydt, &mut dqdt);
    let p = sys.params();
    let b = &p.bearing[k];
    let spin_acceleration = match p.drive_mode {
        DriveMode::Speed => 0.0,
        DriveMode::Torque => dydt[OMEGA],
    };
    slip_acceleration(
        &b.params,
        &bearing_kinematics(b, k, y),
        relative_acceleration(b, k, &dydt),
        spin_acceleration,
        race_surface(b, k, y, Some(&dydt)),
    )
}

/// The rotor at rest leaning by `lean` (rad) from the bottom of the race, its axis
/// `penetration` (m) into the race of clearance `c` (no tilt, Ω = 0, races and mounts at rest,
/// so v_s = 0 exactly), phase θ = 0.7 rad.
fn leaning(c: f64, lean: f64, penetration: f64) -> State {
    let mut y = [0.0; N];
    let r = c + penetration;
    (y[X], y[Y]) = (r * lean.sin(), -r * lean.cos());
    y[THETA] = 0.7;
    y
}

/// MODEL.md section 9, stick–slip with two contacts, and row 22: the symmetric rotor with both
/// contacts sticking. Its 2×2 system W f = −a splits the planar stick force f* exactly in two:
/// f_A = f_B = f*/2, with f* the planar `RotorSystem::stick_force` (docs/model.md 8.2) of the
/// same state. At rest on the race, leaning by 0.4 rad (gravity pulls along t), 20 µm deep
/// (N = 215 N, μ = 0.3; compliant mounts displaced by (20, 10) µm), both drive modes (torque mode: the spin's R²/I_p and the m e terms
/// with θ = 0.7), fixed or compliant mounts, fixed or rotating races. Tolerance 1e-9 of |f*|:
/// the columns of W are differences of right-hand sides at 0 and 1 N (rounding about 1e-13
/// relative). And each v_s,k' is 0 to 1e-9 g (the sticking forces hold the slip).
#[test]
fn both_sticking_share_the_planar_stick_force() {
    for drive in [DriveMode::Speed, DriveMode::Torque] {
        for (mount, race) in [
            (Mount::Fixed, RaceModel::Fixed),
            (Mount::Compliant, RaceModel::Rotating),
            (Mount::Fixed, RaceModel::Rotating),
        ] {
            let planar = Planar {
                gravity: G,
                drive_mode: drive,
                bearing: BearingParameters {
                    friction_model: FrictionModel::StickSlip,
                    friction_coefficient: 0.3,
                    mount,
                    race_model: race,
                    ..Planar::default().bearing
                },
                ..Planar::default()
            };
            let mut y0 = leaning(planar.clearance, 0.4, 2e-5);
            let mut yp = [0.0; planar_state::COUNT];
            if mount == Mount::Compliant {
                // The mounts displaced (with the rotor, so the contact's geometry stays): their
                // springs load the contact, which gravity alone would not (bearing and rotor
                // fall together).
                let d = [2e-5, 1e-5];
                (y0[X], y0[Y]) = (y0[X] + d[0], y0[Y] + d[1]);
                for s in BEARING_STATES {
                    (y0[s.xb], y0[s.yb]) = (d[0], d[1]);
                }
                (yp[planar_state::XB], yp[planar_state::YB]) = (d[0], d[1]);
            }
            (yp[planar_state::X], yp[planar_state::Y]) = (y0[X], y0[Y]);
            yp[planar_state::THETA] = y0[THETA];
            let inputs = PlanarInputs {
                amb_active: false,
                drive_speed: Ramp::constant(0.0),
                ..PlanarInputs::default()
            };
            let reference = RotorSystem::new(planar, inputs, &yp);
            assert!(reference.mode.sticking, "{drive:?} {mount:?} {race:?}");
            let f_star = reference.stick_force(0.0, &yp);
            let sys =
                TwoBearingSystem::new(symmetric_reduction(&planar, false), spinning(0.0), &y0)
                    .expect("valid");
            for k in [A, B] {
                assert!(
                    sys.bearings[k].mode.sticking,
                    "{drive:?} {mount:?} {race:?}"
                );
                let f = sys.contact(k, 0.0, &y0).expect("A or B").force.friction;
                let error = (f - 0.5 * f_star).abs() / f_star.abs();
                let rate = slip_rate(&sys, k, 0.0, &y0);
                println!(
                    "both sticking, {drive:?} {mount:?} mount {race:?} race: f* = {f_star:.9} N, \
                     f_{k} = {f:.9} N (rel {error:.1e} to f*/2), v_s' = {rate:.1e} m/s²"
                );
                assert!(error <= 1e-9, "{drive:?} {mount:?} {race:?}: f_{k} = {f}");
                assert!(rate.abs() <= 1e-9 * G, "v_s' = {rate:e}");
            }
            assert!(f_star.abs() > 1e-3, "a real stick force: {f_star}");
        }
    }
}

/// MODEL.md section 9, the LCP of size 2: an asymmetric rotor (bearings at z_1 = −0.08,
/// z_2 = +0.16 m, fixed mounts and races, speed mode at Ω = 0) at rest leaning by 0.3 rad,
/// both stations 10 µm deep (no tilt: N_1 = N_2 = 75.9 N), μ_1 = 0.5, μ_2 = 0.02. Both sticking
/// would need (statics: f_1 + f_2 = −m g·t, z_1 f_1 + z_2 f_2 = 0) |f_2| = m g sin 0.3 z_1 /
/// (z_2 − z_1) = 3.25 N > μ_2 N_2 = 1.52 N, so the 2×2 solution is infeasible and the LCP must
/// let bearing 2 slip. Checked, the complementarity conditions that define the LCP's unique
/// solution: bearing 1 sticks with |f_1| ≤ μ_1 N_1 and v_s,1' = 0 (1e-9 g); bearing 2 slips
/// with |f_2| = μ_2 N_2 (1e-12 rel) and its slip grows in its direction (d v_s,2' > 0).
#[test]
fn lcp_of_two_contacts_lets_the_weaker_slip() {
    let mut p = dropped(Parameters::default());
    p.bearing[A].z = -0.08;
    p.bearing[B].z = 0.16;
    for (b, mu) in p.bearing.iter_mut().zip([0.5, 0.02]) {
        b.params.friction_model = FrictionModel::StickSlip;
        b.params.friction_coefficient = mu;
    }
    let c = p.bearing[A].params.clearance;
    let lean = 0.3_f64;
    let y0 = leaning(c, lean, 1e-5);
    let sys = TwoBearingSystem::new(p, spinning(0.0), &y0).expect("valid");
    let contacts = [A, B].map(|k| sys.contact(k, 0.0, &y0).expect("A or B"));
    let limits =
        [A, B].map(|k| p.bearing[k].params.friction_coefficient * contacts[k].force.normal);
    // The statics of both sticking: the weight's part along t, shared by the lever rule.
    let load = p.mass * Vector2::new(0.0, -G).dot(&contacts[A].kinematics.tangent);
    let (z1, z2) = (p.bearing[A].z, p.bearing[B].z);
    let both = [-load * z2 / (z2 - z1), load * z1 / (z2 - z1)];
    let rates = [A, B].map(|k| slip_rate(&sys, k, 0.0, &y0));
    let modes = sys.bearings.map(|b| b.mode);
    let f = contacts.map(|c| c.force.friction);
    println!(
        "LCP: N = {:.4}, {:.4} N, both sticking would need {both:.4?} N against μN = \
         {limits:.4?} N; modes {modes:?}; f = {f:.6?} N; v_s' = {rates:.3?} m/s²",
        contacts[A].force.normal, contacts[B].force.normal
    );
    assert!(both[A].abs() <= limits[A] && both[B].abs() > limits[B]);
    assert!(modes[A].sticking && !modes[B].sticking, "{modes:?}");
    assert!(f[A].abs() <= limits[A], "f_1 = {}", f[A]);
    assert!(rates[A].abs() <= 1e-9 * G, "v_s,1' = {:e}", rates[A]);
    assert!(
        (f[B].abs() - limits[B]).abs() <= 1e-12 * limits[B],
        "f_2 = {}",
        f[B]
    );
    let d = if modes[B].slip_backward { -1.0 } else { 1.0 };
    assert!(
        d * rates[B] > 0.0,
        "slip against its direction: {}",
        rates[B]
    );
    // The friction opposes the slip: f_2 = −μ N d.
    assert!(d * f[B] < 0.0);
}
