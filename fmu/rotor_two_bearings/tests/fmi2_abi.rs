//! The real RotorTwoBearings FMU through its C ABI: the cdylib that cargo builds next to this
//! test is loaded with `dlopen` (fmi_harness) and called through its `fmi2*` symbols
//! (docs/two-planes.md, "The FMU"). One test is MODEL.md's row 22 through the C ABI: the
//! symmetric two-plane FMU against the planar RotorAuxBearing FMU's library, over a table of
//! cases.
//!
//! Run with `cargo test --release -p rotor_two_bearings_fmu`.

use std::collections::BTreeSet;

mod settings;

use fmi_harness::fmi2::*;
use rotor_two_bearings::interface::vr;

/// The RotorTwoBearings FMU: the cdylib of this package.
const ROTOR: FmuLibrary = FmuLibrary::new("rotor_two_bearings_fmu", rotor_two_bearings::GUID);

/// The planar FMU (fmu/rotor_aux_bearing), loaded from the same target directory.
const PLANAR: FmuLibrary = FmuLibrary::new("rotor_aux_bearing_fmu", rotor_aux_bearing::GUID);

/// Every FMI 2.0 function (common 25, Co-Simulation 9, Model Exchange 10) and every FMI 3.0
/// one, nothing else.
#[test]
fn the_dynamic_symbol_table_exports_only_fmi_functions() {
    let expected: BTreeSet<&str> = [Group::Common, Group::CoSimulation, Group::ModelExchange]
        .into_iter()
        .flat_map(symbols)
        .collect();
    assert_eq!(expected.len(), 44);
    fmi_harness::assert_exports_fmi2_and_all_of_fmi3(&ROTOR.path().unwrap(), expected, 44);
    let api = ROTOR.api();
    assert!(api.set_time.is_some() && api.get_nominals_of_continuous_states.is_some());
}

#[test]
fn instantiate_set_get_and_the_start_values() {
    let fmu = ROTOR.instantiate("rotor", false);
    assert_eq!(fmu.set_real(&[vr::ROTOR_X, vr::GRAVITY], &[1e-5, 9.81]), OK);
    assert_eq!(fmu.setup(None, 0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.real(vr::ROTOR_M), 3.36);
    assert_eq!(fmu.real(vr::BEARING_B_Z), 0.12);
    assert_eq!(fmu.real(vr::DRIVE_OMEGA), 857.0);
    assert_eq!(fmu.real(vr::GRAVITY), 9.81);
    assert!(fmu.boolean(vr::AMB_A_ACTIVE));
    assert_eq!(fmu.real(vr::ROTOR_X), 1e-5);
    // The station offset follows the start state (bearingA.x = x + z beta_y - xs).
    assert_eq!(fmu.real(vr::BEARING_A_X), 1e-5);
    assert_eq!(fmu.exit_init(), OK);
    assert_eq!(fmu.real(vr::ROTOR_X), 1e-5);
    assert_eq!(fmu.integer(vr::BEARING_A_COUNT), 0);
    fmu.free();
}

/// A step with the AMBs on moves the rotor; fmi2Reset returns every variable to its start.
#[test]
fn step_and_reset() {
    let fmu = ROTOR.instantiate("rotor", false);
    fmu.initialize();
    for k in 0..10 {
        assert_eq!(
            fmu.do_step(k as f64 * 1e-4, 1e-4),
            OK,
            "{:#?}",
            fmu.log.take()
        );
    }
    let (status, time) = fmu.real_status(fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!((status, time), (OK, 1e-3));
    assert_ne!(fmu.real(vr::ROTOR_X), 0.0, "the unbalance moves the rotor");
    assert!(fmu.real(vr::ROTOR_THETA) > 0.8);
    assert_eq!(fmu.terminate(), OK);
    assert_eq!(fmu.reset(), OK);
    fmu.initialize();
    assert_eq!(fmu.real(vr::ROTOR_X), 0.0);
    assert_eq!(fmu.real(vr::ROTOR_THETA), 0.0);
    assert_eq!(fmu.do_step(0.0, 1e-4), OK);
}

/// fmi2GetFMUstate / fmi2SetFMUstate continue bit for bit; the serialized state restores
/// the outputs at its point exactly and continues to the integrator's tolerance.
#[test]
fn fmu_state_round_trips() {
    let fmu = ROTOR.instantiate("rotor", false);
    assert_eq!(fmu.set_real(&[vr::GRAVITY], &[9.81]), OK);
    fmu.initialize();
    assert_eq!(
        fmu.set_boolean(&[vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE], &[false, false]),
        OK
    );
    for k in 0..50 {
        assert_eq!(fmu.do_step(k as f64 * 1e-4, 1e-4), OK);
    }
    let outputs = [
        vr::ROTOR_X,
        vr::ROTOR_Y,
        vr::BEARING_A_N,
        vr::BEARING_B_PENETRATION,
    ];
    let read = |fmu: &Fmu| outputs.map(|v| fmu.real(v));
    let mut state = fmu.new_state();
    let bytes = fmu.serialize(state);
    let mut restored = fmu.deserialize(&bytes);
    let run = |fmu: &Fmu| -> Vec<[f64; 4]> {
        (50..300)
            .map(|k| {
                assert_eq!(fmu.do_step(k as f64 * 1e-4, 1e-4), OK);
                read(fmu)
            })
            .collect()
    };
    let at_state = read(&fmu);
    let original = run(&fmu);
    assert!(fmu.integer(vr::BEARING_A_COUNT) >= 1, "the drop touched");
    assert_eq!(fmu.set_state(state), OK);
    assert_eq!(read(&fmu), at_state);
    assert_eq!(run(&fmu), original, "a copy continues bit for bit");
    assert_eq!(fmu.set_state(restored), OK);
    assert_eq!(read(&fmu), at_state, "the serialized state at its point");
    let again = run(&fmu);
    let c = 3e-4;
    let worst = again
        .iter()
        .zip(&original)
        .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()) / c)
        .fold(0.0, f64::max);
    assert!(worst < 1e-3, "restored run differs by {worst:e} c");
    assert_eq!(fmu.free_state(&mut state), OK);
    assert_eq!(fmu.free_state(&mut restored), OK);
}

/// A non-finite input is refused by the glue with fmi2Error and one message naming the
/// variable; the model never sees it.
#[test]
fn non_finite_inputs_are_errors_naming_the_variable() {
    let initialized = || {
        let fmu = ROTOR.instantiate("rotor", false);
        fmu.initialize();
        fmu
    };
    assert_non_finite_refused(initialized, vr::DRIVE_OMEGA, "'drive.Omega' (vr 1)", 857.0);
    assert_non_finite_refused(initialized, vr::AMB_B_FY, "'ambB.Fy' (vr 7)", 0.0);
}

/// A bad parameter is refused by fmi2ExitInitializationMode with fmi2Error and the physics'
/// validate() message naming the variable.
#[test]
fn a_bad_parameter_is_an_error_naming_it() {
    let fmu = ROTOR.instantiate("rotor", false);
    assert_eq!(fmu.set_real(&[vr::BEARING_A_KH], &[-2.0]), OK);
    assert_eq!(fmu.setup(None, 0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), ERROR);
    fmu.expect_one(
        ERROR,
        &[
            "fmi2ExitInitializationMode",
            "parameter bearingA.kH = -2: must be > 0",
        ],
    );
    let fmu = ROTOR.instantiate("rotor", false);
    assert_eq!(fmu.set_real(&[vr::AMB_B_Z], &[-0.10]), OK);
    assert_eq!(fmu.setup(None, 0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), ERROR);
    fmu.expect_one(ERROR, &["ambB.z = -0.1", "the same station as ambA.z"]);
}

// ----- MODEL.md row 22 through both C ABIs ----------------------------------------------------

use rotor_aux_bearing::model::Parameters as Planar;
use rotor_two_bearings::scenarios::{self, Scenario, Setting, Value};
use rotor_two_bearings::state::{State, N, OMEGA, THETA, VX, VY, X, Y};
use settings::set_all;

/// The planar FMU's settings for the planar parameters `planar`, the start state (the
/// translation, θ and Ω of the two-plane `start`), `amb.active` and `solver.rtol`: every
/// parameter of the planar table through its own accessors
/// (`src/interface.rs::real_parameters`, `src/interface.rs::choice_parameters`).
fn planar_settings(planar: &Planar, start: &State, amb_active: bool, rtol: f64) -> Vec<Setting> {
    use rotor_aux_bearing::interface::{self as table, vr as planar_vr};
    let mut p = *planar;
    let mut settings: Vec<Setting> = table::real_parameters()
        .map(|(row, field)| Setting {
            name: row.name,
            vr: row.value_reference,
            value: Value::Real(*field(&mut p)),
        })
        .chain(table::choice_parameters().map(|(row, choice, _)| Setting {
            name: row.name,
            vr: row.value_reference,
            value: Value::Integer((choice.get)(planar)),
        }))
        .collect();
    let states = [
        ("rotor.x", planar_vr::ROTOR_X, start[X]),
        ("rotor.y", planar_vr::ROTOR_Y, start[Y]),
        ("rotor.vx", planar_vr::ROTOR_VX, start[VX]),
        ("rotor.vy", planar_vr::ROTOR_VY, start[VY]),
        ("rotor.theta", planar_vr::ROTOR_THETA, start[THETA]),
        ("rotor.Omega", planar_vr::ROTOR_OMEGA, start[OMEGA]),
        ("solver.rtol", planar_vr::SOLVER_RTOL, rtol),
    ];
    settings.extend(states.map(|(name, vr, v)| Setting {
        name,
        vr,
        value: Value::Real(v),
    }));
    settings.push(Setting {
        name: "amb.active",
        vr: planar_vr::AMB_ACTIVE,
        value: Value::Boolean(amb_active),
    });
    settings
}

/// What row 22 compares of one bearing at a communication point.
#[derive(Clone, Copy, Debug, PartialEq)]
struct BearingSample {
    count: i32,
    active: bool,
    sticking: bool,
    /// The first onset's time (s), 0 before it.
    impact_time: f64,
    /// The race's spin (rad/s).
    race: f64,
    /// The mount's displacement (m).
    mount: [f64; 2],
    /// The largest normal force so far (N).
    peak: f64,
}

/// What row 22 compares at a communication point: the rotor's axis (x, y) and tilts, each
/// bearing, the spin and the energies (friction, contact damping, mount damping, race drag,
/// AMB damping, AMB input, drive; the two-plane FMU's totals over both bearings).
#[derive(Clone, Debug)]
struct Sample {
    xy: [f64; 2],
    beta: [f64; 2],
    bearings: Vec<BearingSample>,
    spin: f64,
    energies: [f64; 7],
    /// The planar touchdown.rollingTime (the first stick, located; 0 before it).
    rolling_time: f64,
}

fn planar_sample(fmu: &Fmu) -> Sample {
    use rotor_aux_bearing::interface::vr as p;
    Sample {
        xy: [fmu.real(p::ROTOR_X), fmu.real(p::ROTOR_Y)],
        beta: [0.0; 2],
        bearings: vec![BearingSample {
            count: fmu.integer(p::CONTACT_COUNT),
            active: fmu.boolean(p::CONTACT_ACTIVE),
            sticking: fmu.boolean(p::CONTACT_STICKING),
            impact_time: fmu.real(p::TOUCHDOWN_IMPACT_TIME),
            race: fmu.real(p::RACE_OMEGA),
            mount: [fmu.real(p::BEARING_X), fmu.real(p::BEARING_Y)],
            peak: fmu.real(p::CONTACT_NMAX),
        }],
        spin: fmu.real(p::ROTOR_OMEGA),
        energies: [
            p::ENERGY_FRICTION,
            p::ENERGY_CONTACT_DAMPING,
            p::ENERGY_MOUNT_DAMPING,
            p::ENERGY_RACE_DRAG,
            p::ENERGY_AMB_DAMPING,
            p::ENERGY_AMB_INPUT,
            p::ENERGY_DRIVE,
        ]
        .map(|r| fmu.real(r)),
        rolling_time: fmu.real(p::TOUCHDOWN_ROLLING_TIME),
    }
}

fn two_plane_sample(fmu: &Fmu) -> Sample {
    let bearing = |[count, active, sticking, impact, race, mx, my, peak]: [u32; 8]| BearingSample {
        count: fmu.integer(count),
        active: fmu.boolean(active),
        sticking: fmu.boolean(sticking),
        impact_time: fmu.real(impact),
        race: fmu.real(race),
        mount: [fmu.real(mx), fmu.real(my)],
        peak: fmu.real(peak),
    };
    Sample {
        xy: [fmu.real(vr::ROTOR_X), fmu.real(vr::ROTOR_Y)],
        beta: [fmu.real(vr::ROTOR_BETA_X), fmu.real(vr::ROTOR_BETA_Y)],
        bearings: vec![
            bearing([
                vr::BEARING_A_COUNT,
                vr::BEARING_A_ACTIVE,
                vr::BEARING_A_STICKING,
                vr::BEARING_A_IMPACT_TIME,
                vr::BEARING_A_RACE_OMEGA,
                vr::BEARING_A_MOUNT_X,
                vr::BEARING_A_MOUNT_Y,
                vr::BEARING_A_NMAX,
            ]),
            bearing([
                vr::BEARING_B_COUNT,
                vr::BEARING_B_ACTIVE,
                vr::BEARING_B_STICKING,
                vr::BEARING_B_IMPACT_TIME,
                vr::BEARING_B_RACE_OMEGA,
                vr::BEARING_B_MOUNT_X,
                vr::BEARING_B_MOUNT_Y,
                vr::BEARING_B_NMAX,
            ]),
        ],
        spin: fmu.real(vr::ROTOR_OMEGA),
        energies: [
            vr::ENERGY_FRICTION,
            vr::ENERGY_CONTACT_DAMPING,
            vr::ENERGY_MOUNT_DAMPING,
            vr::ENERGY_RACE_DRAG,
            vr::ENERGY_AMB_DAMPING,
            vr::ENERGY_AMB_INPUT,
            vr::ENERGY_DRIVE,
        ]
        .map(|r| fmu.real(r)),
        rolling_time: 0.0,
    }
}

/// The event outputs of every bearing: (count, active, sticking).
fn events(s: &Sample) -> Vec<(i32, bool, bool)> {
    s.bearings
        .iter()
        .map(|b| (b.count, b.active, b.sticking))
        .collect()
}

/// What a run records: the samples after each step, and where the event outputs changed
/// within a step, the time of that change, located by bisection of the step on copies of the
/// FMU state (fmi2GetFMUstate, fmi2SetFMUstate, which continue bit for bit): the smallest
/// step from the communication point after which the outputs differ, to 2^-34 of the step
/// (6e-15 s at 1e-4 s). One time per step (the first switch, where a step holds several).
struct Run {
    samples: Vec<Sample>,
    /// (the step's index, the located time).
    switches: Vec<(usize, f64)>,
}

/// Steps `fmu` (initialized) `steps` times by `h`, the AMBs switched off through the
/// Boolean inputs `switches` before the step from `off_at` (s), sampled after each step.
fn series(
    fmu: &Fmu,
    h: f64,
    steps: usize,
    off_at: Option<f64>,
    switches: &[u32],
    sample: fn(&Fmu) -> Sample,
) -> Run {
    let off_step = off_at.map(|t| (t / h).round() as usize);
    let mut run = Run {
        samples: Vec::with_capacity(steps),
        switches: Vec::new(),
    };
    let mut before = events(&sample(fmu));
    for k in 0..steps {
        let t = k as f64 * h;
        if Some(k) == off_step {
            assert_eq!(fmu.set_boolean(switches, &vec![false; switches.len()]), OK);
        }
        let mut start = fmu.new_state();
        assert_eq!(fmu.do_step(t, h), OK, "{:#?}", fmu.log.take());
        let after = sample(fmu);
        if events(&after) != before {
            let mut end = fmu.new_state();
            let (mut lo, mut hi) = (0.0, h);
            for _ in 0..34 {
                let mid = 0.5 * (lo + hi);
                assert_eq!(fmu.set_state(start), OK);
                assert_eq!(fmu.do_step(t, mid), OK);
                if events(&sample(fmu)) != before {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            run.switches.push((k, t + hi));
            assert_eq!(fmu.set_state(end), OK);
            assert_eq!(fmu.free_state(&mut end), OK);
        }
        assert_eq!(fmu.free_state(&mut start), OK);
        before = events(&after);
        run.samples.push(after);
    }
    run
}

/// One case of row 22: the planar parameters and start, the AMBs on at the start and when
/// they fail, the run's length and communication step.
struct Case {
    name: &'static str,
    planar: Planar,
    start: State,
    amb_active: bool,
    amb_off_at: Option<f64>,
    duration: f64,
    h: f64,
    /// The two-plane scenario is `scenarios::stick_slip_spin_up` of the reduction.
    spin_up: bool,
}

/// The largest differences of one case (each in the unit of its bound) and what happened.
#[derive(Debug, Default)]
struct Differences {
    position: f64,
    beta: f64,
    impact_time: f64,
    /// The located switches of the event outputs.
    switch_time: f64,
    /// The first stick (s).
    stick_time: f64,
    /// The bisection's located times against the FMUs' own (s).
    bisection: f64,
    race: f64,
    mount: f64,
    spin: f64,
    peak: f64,
    energy: f64,
    mismatches: Vec<String>,
}

/// MODEL.md 9.1 row 22 through both C ABIs: the symmetric two-plane FMU (the defaults'
/// stations z_A = −z_B, z_1 = −z_2 and AMBs k1/2, d1/2, χ = 0; each bearing kH/2, kc/2, m_b/2,
/// k2/2, d2/2, J/2, b/2, T_c/2 of the planar, `scenarios::symmetric_reduction`, set by name,
/// `Scenario::fmu_settings`) against the planar RotorAuxBearing FMU's library with the planar
/// parameters (every one set through its table), both at solver.rtol 1e-13, on one
/// communication grid. The cases:
///
/// - the drop with the fixed race and the regularised friction (gravity, the AMBs switched off
///   through `ambA.active`, `ambB.active` and `amb.active` at t = 0.01 s, 40 ms, h = 1e-4 s);
/// - the row's drop: the same with the rotating race and the stick–slip law (fixed mount);
/// - the same with compliant mounts (m_b/2, k2/2, d2/2 per bearing);
/// - a drop that sticks: `scenarios::stick_slip_spin_up` (row 28's set-up; torque mode,
///   Ω0 = 300 rad/s, gravity, AMBs off, e = 0, rotating races, stick–slip, released 1 µm above
///   the race) of the symmetric rotor, the planar race J = 4e-7 kg m² (2e-7 per bearing), 80 ms,
///   h = 1e-4 s: both bearings' races catch up and stick;
/// - the planar FMU's default experiment (its start values: AMB on, no gravity, the stick–slip
///   law, fixed race and mount, Ω = 857 rad/s, from rest at the centre; 0.5 s, h = 1e-4 s: the
///   unbalance orbit grows into the bearing and rubs).
///
/// At every communication point: rotor.x, rotor.y equal the planar to 1e-9 c; |rotor.betaX|,
/// |rotor.betaY| ≤ 1e-15 rad; each bearing's count, active and sticking outputs equal the
/// planar contact.count, contact.active, contact.sticking (so every onset, loss, stick and slip
/// falls in the same communication step), each bearing's impactTime equals
/// touchdown.impactTime to 1e-9 s, and the step where the bearings first stick holds the planar
/// touchdown.rollingTime; bearingA.race.omega, bearingB.race.omega equal race.omega to 1e-9 of
/// c ω_n / R_r (the race speed whose surface moves at the positions' scale), the mounts
/// bearing.x, bearing.y to 1e-9 c, rotor.Omega (torque mode) the planar to 1e-9 of c ω_n / R;
/// 2 bearingA.Nmax and 2 bearingB.Nmax equal contact.Nmax to 1e-9 relative; the two-plane
/// energy totals (energy.friction, energy.contactDamping, energy.mountDamping,
/// energy.raceDrag, energy.ambDamping, energy.ambInput) equal the planar to 1e-9 of the run's
/// largest planar sum; energy.drive in torque mode too (in speed mode the planar one is the
/// work of the torque that holds Ω, the two-plane FMU's is 0 by definition: not compared).
/// The two integrations agree to their truncation error, not bit for bit
/// (models/rotor_two_bearings/tests/contacts.rs), hence rtol 1e-13 rather than the default
/// experiment's 1e-8: at 1e-8 the same comparison gives the integrators' error, x, y up to
/// 1.3e-6 c, switch times up to 2.7e-8 s, the same switches in the same steps and β = 0.
/// Measured at 1e-13: x, y ≤ 1.1e-10 c, switches ≤ 7.2e-13 s, first stick 1.4e-13 s, race
/// ≤ 2.4e-10, energies ≤ 3.0e-11; they print with `--nocapture`.
#[test]
fn row_22_symmetric_rotor_equals_the_planar_fmu() {
    use rotor_aux_bearing::model::{DriveMode, FrictionModel, Mount, RaceModel};
    if let Err(why) = PLANAR.path() {
        panic!("row 22 needs the planar FMU's library: {why}");
    }
    let rtol = 1e-13;
    let planar_default = Planar::default();
    let dropped = |friction, mount, race| {
        let mut p = Planar {
            gravity: 9.81,
            ..Planar::default()
        };
        p.bearing.friction_model = friction;
        p.bearing.mount = mount;
        p.bearing.race_model = race;
        p
    };
    let spin_up = {
        let mut p = Planar {
            drive_mode: DriveMode::Torque,
            gravity: 9.81,
            eccentricity: 0.0,
            ..Planar::default()
        };
        p.bearing.friction_model = FrictionModel::StickSlip;
        p.bearing.race_model = RaceModel::Rotating;
        p.bearing.race_inertia = 4e-7;
        p
    };
    let experiment = rotor_aux_bearing::interface::model_info().default_experiment;
    let at_rest = [0.0; N];
    let drop = |name, planar| Case {
        name,
        planar,
        start: at_rest,
        amb_active: true,
        amb_off_at: Some(0.01),
        duration: 0.04,
        h: 1e-4,
        spin_up: false,
    };
    use FrictionModel::{Regularised, StickSlip};
    use Mount::{Compliant, Fixed};
    use RaceModel::Rotating;
    let cases = [
        drop(
            "drop, fixed race, regularised",
            dropped(Regularised, Fixed, RaceModel::Fixed),
        ),
        drop(
            "drop, rotating race, stick-slip",
            dropped(StickSlip, Fixed, Rotating),
        ),
        drop(
            "drop, compliant mount, rotating race, stick-slip",
            dropped(StickSlip, Compliant, Rotating),
        ),
        Case {
            name: "stick-slip spin-up (row 28's set-up, symmetric)",
            planar: spin_up,
            start: scenarios::stick_slip_spin_up(scenarios::symmetric_reduction(&spin_up, false))
                .start,
            amb_active: false,
            amb_off_at: None,
            duration: 0.08,
            h: 1e-4,
            spin_up: true,
        },
        Case {
            name: "the planar default experiment",
            planar: planar_default,
            start: at_rest,
            amb_active: true,
            amb_off_at: None,
            duration: experiment.stop_time - experiment.start_time,
            h: experiment.step_size,
            spin_up: false,
        },
    ];
    let mut failures = Vec::new();
    for case in &cases {
        let d = compare(case, rtol);
        println!(
            "row 22 through the C ABIs, {}: largest |dx|, |dy| {:.2e} c; |beta| {:.1e} rad; \
             |d impactTime| {:.1e} s; switches {:.1e} s; first stick {:.1e} s (bisection against \
             the FMUs' own times {:.1e} s); race {:.1e} of c w_n/R_r; mount {:.1e} c; spin {:.1e} \
             of c w_n/R; 2 Nmax {:.1e} rel; energies {:.1e} of the largest sum",
            case.name,
            d.position,
            d.beta,
            d.impact_time,
            d.switch_time,
            d.stick_time,
            d.bisection,
            d.race,
            d.mount,
            d.spin,
            d.peak,
            d.energy
        );
        for m in &d.mismatches {
            println!("    {m}");
        }
        let bounds = [
            ("x, y (c)", d.position, 1e-9),
            ("beta (rad)", d.beta, 1e-15),
            ("impact time (s)", d.impact_time, 1e-9),
            ("switch times (s)", d.switch_time, 1e-9),
            ("first stick (s)", d.stick_time, 1e-9),
            ("bisection (s)", d.bisection, 1e-12),
            ("race omega", d.race, 1e-9),
            ("mount (c)", d.mount, 1e-9),
            ("spin", d.spin, 1e-9),
            ("2 Nmax (rel)", d.peak, 1e-9),
            ("energies", d.energy, 1e-9),
        ];
        for (what, value, bound) in bounds {
            if value.is_nan() || value > bound {
                failures.push(format!("{}: {what} {value:e} > {bound:e}", case.name));
            }
        }
        if !d.mismatches.is_empty() {
            failures.push(format!("{}: {} mismatches", case.name, d.mismatches.len()));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Runs one case through both FMUs and compares them (see the row-22 test).
fn compare(case: &Case, rtol: f64) -> Differences {
    use rotor_aux_bearing::interface::vr as planar_vr;
    use rotor_aux_bearing::model::{DriveMode, RaceModel};
    let reduced = scenarios::symmetric_reduction(&case.planar, case.amb_active);
    let mut scenario = if case.spin_up {
        let s = scenarios::stick_slip_spin_up(reduced);
        // The spin-up's parameters are the planar case's: the reduction is the row's.
        assert_eq!(s.params, reduced, "{}", case.name);
        s
    } else {
        Scenario {
            params: reduced,
            inputs: rotor_two_bearings::Inputs::default(),
            start: case.start,
            rtol,
            duration: case.duration,
        }
    };
    scenario.rtol = rtol;
    assert_eq!(scenario.start, case.start);
    let steps = (case.duration / case.h).round() as usize;

    let reference = PLANAR.instantiate("planar", false);
    set_all(
        &reference,
        &planar_settings(&case.planar, &case.start, case.amb_active, rtol),
    );
    reference.initialize();
    let planar_run = series(
        &reference,
        case.h,
        steps,
        case.amb_off_at,
        &[planar_vr::AMB_ACTIVE],
        planar_sample,
    );
    reference.free();

    let rotor = ROTOR.instantiate("rotor", false);
    set_all(
        &rotor,
        &scenario.fmu_settings().expect("the table holds it"),
    );
    rotor.initialize();
    let two_plane_run = series(
        &rotor,
        case.h,
        steps,
        case.amb_off_at,
        &[vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE],
        two_plane_sample,
    );
    rotor.free();
    let (got, expected) = (&two_plane_run.samples, &planar_run.samples);

    let p = &case.planar;
    let c = p.clearance;
    let race_scale = c * p.natural_frequency() / p.race_radius();
    let spin_scale = c * p.natural_frequency() / p.contact_radius;
    let torque = p.drive_mode == DriveMode::Torque;
    // energy.drive is compared in torque mode only (see the test).
    let compared = if torque { 7 } else { 6 };
    let energy_scale = expected
        .iter()
        .map(|s| s.energies[..compared].iter().map(|e| e.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut d = Differences::default();
    let mut first_stick = None;
    for (k, (a, b)) in got.iter().zip(expected).enumerate() {
        let t = (k + 1) as f64 * case.h;
        d.position = d
            .position
            .max((a.xy[0] - b.xy[0]).abs().max((a.xy[1] - b.xy[1]).abs()) / c);
        d.beta = d.beta.max(a.beta[0].abs()).max(a.beta[1].abs());
        let planar = b.bearings[0];
        for (j, bearing) in a.bearings.iter().enumerate() {
            let events = |s: &BearingSample| (s.count, s.active, s.sticking);
            if events(bearing) != events(&planar) && d.mismatches.len() < 10 {
                d.mismatches.push(format!(
                    "t = {t:.4} s, bearing {j}: (count, active, sticking) {:?}, planar {:?}",
                    events(bearing),
                    events(&planar)
                ));
            }
            d.impact_time = d
                .impact_time
                .max((bearing.impact_time - planar.impact_time).abs());
            d.race = d.race.max((bearing.race - planar.race).abs() / race_scale);
            let mount = (bearing.mount[0] - planar.mount[0])
                .abs()
                .max((bearing.mount[1] - planar.mount[1]).abs());
            d.mount = d.mount.max(mount / c);
            if planar.peak > 0.0 {
                d.peak = d
                    .peak
                    .max((2.0 * bearing.peak - planar.peak).abs() / planar.peak);
            }
        }
        if torque {
            d.spin = d.spin.max((a.spin - b.spin).abs() / spin_scale);
        }
        for i in 0..compared {
            d.energy = d
                .energy
                .max((a.energies[i] - b.energies[i]).abs() / energy_scale);
        }
        if first_stick.is_none() && a.bearings[0].sticking {
            first_stick = Some(k);
        }
    }
    // Every switch of the event outputs at the planar one's time, in the same step.
    if two_plane_run.switches.len() != planar_run.switches.len() {
        d.mismatches.push(format!(
            "{} switches located, planar {}",
            two_plane_run.switches.len(),
            planar_run.switches.len()
        ));
    }
    for (a, b) in two_plane_run.switches.iter().zip(&planar_run.switches) {
        if a.0 != b.0 {
            d.mismatches
                .push(format!("switches in steps {} and {} (planar)", a.0, b.0));
        }
        d.switch_time = d.switch_time.max((a.1 - b.1).abs());
    }
    // The located switches against the times the FMUs locate themselves: the first onset
    // (impactTime) and, for the planar, the first stick (touchdown.rollingTime): the bisection
    // finds the event the integrator located.
    let located = |run: &Run, k: usize| run.switches.iter().find(|s| s.0 == k).map(|s| s.1);
    let first_onset = got.iter().position(|s| s.bearings[0].count > 0);
    if let Some(k) = first_onset {
        let t = located(&two_plane_run, k).unwrap_or(f64::NAN);
        d.bisection = d.bisection.max((t - got[k].bearings[0].impact_time).abs());
    }
    // The first stick: the two-plane bearings' located switch against the planar
    // touchdown.rollingTime (the row's stick time), and the planar's own located one.
    let rolling = expected.last().map_or(0.0, |s| s.rolling_time);
    match first_stick {
        Some(k) => {
            let t = located(&two_plane_run, k).unwrap_or(f64::NAN);
            d.stick_time = (t - rolling).abs();
            let planar = located(&planar_run, k).unwrap_or(f64::NAN);
            d.bisection = d.bisection.max((planar - rolling).abs());
        }
        None if rolling > 0.0 => d.mismatches.push(format!(
            "the planar contact sticks at {rolling} s, the bearings never"
        )),
        None => {}
    }
    let last = (got.last().unwrap(), expected.last().unwrap());
    let onsets = last.1.bearings[0].count;
    println!(
        "  {}: {} switches located: {:?}",
        case.name,
        planar_run.switches.len(),
        planar_run.switches.iter().map(|s| s.1).collect::<Vec<_>>()
    );
    let sticks = first_stick.map(|k| (k + 1) as f64 * case.h);
    println!(
        "  {}: {onsets} onsets; first stick {sticks:?} (planar rollingTime {rolling}); impact at \
         {} s; race at the end {:.4} rad/s; Omega {:.4} rad/s; energies {:?} J (planar {:?})",
        case.name,
        last.1.bearings[0].impact_time,
        last.1.bearings[0].race,
        last.1.spin,
        last.0.energies,
        last.1.energies,
    );
    // The case does what it is there for: contacts in every case; the races spin with a
    // rotating race; the spin-up sticks.
    if onsets < 1 && last.1.bearings[0].impact_time == 0.0 {
        d.mismatches.push("no contact".into());
    }
    if p.race_model == RaceModel::Rotating && last.1.bearings[0].race <= 0.0 {
        d.mismatches.push("the race did not spin".into());
    }
    if case.spin_up && first_stick.is_none() {
        d.mismatches.push("the spin-up did not stick".into());
    }
    d
}

// ----- input interpolation and output derivatives -------------------------------------------

/// The tilted drop of tests/fmi3_abi.rs (gravity, both AMBs off, beta_y = 1e-3 rad) at
/// solver.rtol `rtol`, initialized.
fn tilted_drop(rtol: f64) -> Fmu {
    let fmu = ROTOR.instantiate("rotor", false);
    let reals = [vr::GRAVITY, vr::ROTOR_BETA_Y, vr::SOLVER_RTOL];
    assert_eq!(fmu.set_real(&reals, &[9.81, 1e-3, rtol]), OK);
    let switches = [vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE];
    assert_eq!(fmu.set_boolean(&switches, &[false, false]), OK);
    fmu.initialize();
    fmu
}

/// The Real outputs of the table with their names.
fn real_outputs() -> Vec<(u32, &'static str)> {
    use model_description::{BaseType, Causality};
    rotor_two_bearings::interface::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && v.base_type == BaseType::Real)
        .map(|v| (v.value_reference, v.name))
        .collect()
}

/// fmi2GetRealOutputDerivatives (order 1) of every Real output, in contact with bearing A,
/// against the central difference (y(t + d) - y(t - d)) / 2d of the trajectory the FMU itself
/// integrates (d = 1e-7 s, solver.rtol 1e-12, no event in [t - d, t + d]): they agree to
/// 1e-6 of the larger of the rate and the output's scale over 1 ms (|y| / 1e-3 s), the sum of
/// the difference's truncation (omega d)^2 / 6 = 2e-7 at the contact's omega ~ 1e4 rad/s
/// and the trajectory's error over 2d. Nmax (a running maximum, recorded at steps and events)
/// is not a function of the point: its derivative is 0 by definition (docs/two-planes.md
/// section 8) and not compared.
#[test]
fn output_derivatives_are_the_central_differences_of_the_motion() {
    let fmu = tilted_drop(1e-12);
    let h = 1e-4;
    let mut t = 0.0;
    while fmu.real(vr::BEARING_A_N) < 10.0 {
        assert_eq!(fmu.do_step(t, h), OK);
        t += h;
        assert!(t < 0.03, "bearing A carries in the first 30 ms");
    }
    let outputs = real_outputs();
    let vrs: Vec<u32> = outputs.iter().map(|o| o.0).collect();
    let modes = |f: &Fmu| {
        let counts = [vr::BEARING_A_COUNT, vr::BEARING_B_COUNT];
        let flags = [vr::BEARING_A_ACTIVE, vr::BEARING_B_ACTIVE];
        (f.get_integer(&counts).1, f.get_boolean(&flags).1)
    };
    let d = 1e-7;
    let before = fmu.get_real(&vrs).1;
    let mode = modes(&fmu);
    assert_eq!(fmu.do_step(t, d), OK);
    let rates: Vec<f64> = vrs
        .iter()
        .map(|&v| {
            let (status, rate) = fmu.get_real_output_derivatives(v, 1);
            assert_eq!(status, OK, "{v}");
            rate
        })
        .collect();
    assert_eq!(fmu.do_step(t + d, d), OK);
    let after = fmu.get_real(&vrs).1;
    assert_eq!(modes(&fmu), mode, "no event inside [t - d, t + d]");
    let mut worst = (0.0, "");
    for (i, &(_, name)) in outputs.iter().enumerate() {
        if name.ends_with(".Nmax") {
            assert_eq!(rates[i], 0.0, "{name}");
            continue;
        }
        let central = (after[i] - before[i]) / (2.0 * d);
        let scale = central.abs().max(before[i].abs() / 1e-3);
        let error = (rates[i] - central).abs() / scale.max(f64::MIN_POSITIVE);
        if error > worst.0 {
            worst = (error, name);
        }
        assert!(
            error <= 1e-6,
            "{name}: {} vs central difference {central} ({error:e})",
            rates[i]
        );
    }
    eprintln!(
        "output derivatives: worst relative error {:e} ({})",
        worst.0, worst.1
    );
    // Order 2 is refused, naming the variable.
    assert_eq!(fmu.get_real_output_derivatives(vr::ROTOR_X, 2).0, ERROR);
}

/// A first derivative of drive.Omega (canInterpolateInputs) makes it the ramp
/// Omega(t) = Omega0 + Omega' (t - t_c) over the following steps: drive.Omega reads it to
/// 1e-12 relative and rotor.theta, theta' = Omega, follows Omega0 t + Omega' t^2 / 2 to
/// 1e-10 rad (DOP853 integrates a quadratic exactly: rounding only); fmi2SetReal makes it
/// constant again. The AMB force inputs are held (the physics has no force ramp): their
/// derivative is refused with fmi2Error and one message naming the variable, as is order 2.
#[test]
fn a_drive_omega_derivative_ramps_the_speed() {
    let fmu = ROTOR.instantiate("rotor", false);
    fmu.initialize();
    let (omega0, slope, h) = (857.0, 2.0e4, 1e-4);
    assert_eq!(
        fmu.set_real_input_derivatives(vr::DRIVE_OMEGA, 1, slope),
        OK
    );
    for k in 1..=20 {
        assert_eq!(fmu.do_step((k - 1) as f64 * h, h), OK);
        let t = k as f64 * h;
        let omega = fmu.real(vr::DRIVE_OMEGA);
        assert!(
            (omega - (omega0 + slope * t)).abs() <= 1e-12 * omega,
            "{omega} at {t}"
        );
        let theta = fmu.real(vr::ROTOR_THETA);
        let expected = omega0 * t + 0.5 * slope * t * t;
        assert!(
            (theta - expected).abs() <= 1e-10,
            "theta {theta} vs {expected}"
        );
    }
    let t1 = 20.0 * h;
    let theta1 = fmu.real(vr::ROTOR_THETA);
    assert_eq!(fmu.set_real(&[vr::DRIVE_OMEGA], &[900.0]), OK);
    assert_eq!(fmu.do_step(t1, h), OK);
    assert_eq!(fmu.real(vr::DRIVE_OMEGA), 900.0);
    assert!((fmu.real(vr::ROTOR_THETA) - theta1 - 900.0 * h).abs() <= 1e-10);
    assert_eq!(
        fmu.set_real_input_derivatives(vr::DRIVE_OMEGA, 2, 1.0),
        ERROR
    );
    fmu.expect_one(
        ERROR,
        &[
            "fmi2SetRealInputDerivatives",
            "drive.Omega",
            "first derivatives",
        ],
    );
    let fresh = ROTOR.instantiate("rotor", false);
    fresh.initialize();
    assert_eq!(
        fresh.set_real_input_derivatives(vr::AMB_A_FX, 1, 5.0),
        ERROR
    );
    fresh.expect_one(ERROR, &["fmi2SetRealInputDerivatives", "ambA.Fx", "held"]);
}
