//! The real RotorTwoBearings library through its FMI 3.0 C ABI (the same cdylib as
//! tests/fmi2_abi.rs): the FMI 3.0 version resolves with Model Exchange, a Co-Simulation drop
//! (without event mode) is the FMI 2.0 one bit for bit, early return stops at every contact
//! switch, and a Model Exchange importer finds the same events and the same motion
//! (docs/two-planes.md section 8).
//!
//! Run with `cargo test --release -p rotor_two_bearings_fmu --test fmi3_abi`.

mod subject;

use fmi_harness::fmi3::{fixed_step_importer, Api, Fmu3, OK};
use rotor_two_bearings::contacts::quadrature;
use rotor_two_bearings::interface::{self, vr};
use rotor_two_bearings::state;
use subject::{CLEARANCE, ROTOR, SUBJECT};

const TOKEN: &str = rotor_two_bearings::GUID;
const H: f64 = 1e-4;
const STEPS: usize = 200;
const OUTPUTS: [u32; 4] = [vr::ROTOR_X, vr::ROTOR_Y, vr::BEARING_A_N, vr::BEARING_B_N];

fn api() -> &'static Api {
    ROTOR.api3()
}

/// The drop of these tests: gravity on, both AMBs off from the start, the axis tilted by
/// beta_y = 1e-3 rad (so bearing A's station starts at x = -1.2e-4 m, B's at +1.2e-4 m, and
/// the two bearings' contacts differ).
const DROP: ([u32; 2], [f64; 2]) = ([vr::GRAVITY, vr::ROTOR_BETA_Y], [9.81, 1e-3]);
const AMBS_OFF: ([u32; 2], [bool; 2]) = ([vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE], [false, false]);

/// An FMI 3.0 instance of the drop, initialized: Co-Simulation (with or without event mode
/// and early return) or Model Exchange (in Continuous-Time Mode).
fn drop3(kind: Kind) -> Fmu3 {
    let f = match kind {
        Kind::Cs { event_mode } => Fmu3::co_simulation(api(), TOKEN, false, event_mode, event_mode),
        Kind::Me => Fmu3::model_exchange(api(), TOKEN, false),
    };
    assert!(!f.c.is_null(), "{:#?}", f.log.take());
    assert_eq!(f.set_float64(&DROP.0, &DROP.1), OK);
    assert_eq!(f.set_boolean(&AMBS_OFF.0, &AMBS_OFF.1), OK);
    assert_eq!(f.enter_initialization_mode(None, 0.0, None), OK);
    assert_eq!(f.exit_initialization_mode(), OK, "{:#?}", f.log.take());
    match kind {
        Kind::Cs { event_mode: false } => {}
        Kind::Cs { event_mode: true } => {
            assert_eq!(f.update_discrete_states().status, OK);
            assert_eq!(f.enter_step_mode(), OK);
        }
        Kind::Me => {
            assert_eq!(f.update_discrete_states().status, OK);
            assert_eq!(f.enter_continuous_time_mode(), OK);
        }
    }
    f
}

#[derive(Clone, Copy)]
enum Kind {
    Cs { event_mode: bool },
    Me,
}

/// The FMI 3.0 side resolves with Model Exchange: its state vector is the physics state and
/// the energies (one per quadrature), its event indicators one per event function of the physics.
#[test]
fn the_version_resolves_with_model_exchange() {
    let version = unsafe { std::ffi::CStr::from_ptr((api().fmi3GetVersion.unwrap())()) };
    assert_eq!(version.to_str(), Ok("3.0"));
    let me = drop3(Kind::Me);
    assert_eq!(
        me.number_of_continuous_states(),
        (OK, state::N + quadrature::COUNT)
    );
    assert_eq!(
        me.number_of_event_indicators(),
        (OK, interface::EVENT_INDICATORS.len())
    );
    let mut x = vec![0.0; state::N + quadrature::COUNT];
    assert_eq!(me.get_continuous_states(&mut x), OK);
    assert_eq!(x[state::BETA_Y], 1e-3);
    // Apart at the start: both gaps negative, the Hunt-Crossley and stick-slip indicators +1.
    let mut z = vec![0.0; interface::EVENT_INDICATORS.len()];
    assert_eq!(me.get_event_indicators(&mut z), OK);
    let gap = (CLEARANCE - 1.2e-4) / CLEARANCE;
    assert!(
        (z[0] + gap).abs() < 1e-12 && (z[1] + gap).abs() < 1e-12,
        "{z:?}"
    );
    assert!(z[2..].iter().all(|&zi| zi == 1.0), "{z:?}");
}

/// With event mode and early return, a master in the manner of fmpy (step to the next grid
/// point; after an early return continue from lastSuccessfulTime, after Event Mode): it
/// returns once per contact onset and loss of each bearing (onsets + losses = 2 onsets - the
/// contacts still on at the end, per bearing; the Hunt-Crossley clamp switches and the whirl
/// switches of `bearingA.backward` return too, without changing `bearingX.active`), each time with that bearing's penetration at its
/// root (|delta| <= 1e-12 m: the integrator's event location, whose time tolerance is far
/// below 1e-12 s at |delta'| < 1 m/s); the counts at every grid point and every output at the
/// end are FMI 2.0's to 1e-12 relative (the integrator continues from each event exactly as
/// inside one FMI 2.0 step; docs/architecture.md).
#[test]
fn early_return_stops_at_every_contact_switch() {
    let n = 300;
    let f2 = ROTOR.instantiate("fmi2", false);
    assert_eq!(f2.set_real(&DROP.0, &DROP.1), fmi_harness::fmi2::OK);
    assert_eq!(
        f2.set_boolean(&AMBS_OFF.0, &AMBS_OFF.1),
        fmi_harness::fmi2::OK
    );
    f2.initialize();
    let f = drop3(Kind::Cs { event_mode: true });
    let counts = [vr::BEARING_A_COUNT, vr::BEARING_B_COUNT];
    let active = [vr::BEARING_A_ACTIVE, vr::BEARING_B_ACTIVE];
    let penetration = [vr::BEARING_A_PENETRATION, vr::BEARING_B_PENETRATION];
    let (mut t, mut grid) = (0.0, 0.0);
    let mut switches = [0usize; 2];
    let mut returns = 0;
    for _ in 0..n {
        assert_eq!(f2.do_step(grid, H), fmi_harness::fmi2::OK);
        grid += H;
        loop {
            let before = f.get_boolean(&active).1;
            let step = f.do_step(t, grid - t);
            assert_eq!(step.status, OK, "{:#?}", f.log.take());
            if step.event_handling_needed {
                returns += 1;
                let after = f.get_boolean(&active).1;
                for k in 0..2 {
                    if after[k] != before[k] {
                        switches[k] += 1;
                        let delta = f.float64(penetration[k]);
                        assert!(delta.abs() <= 1e-12, "bearing {k}: delta = {delta:e} m");
                    }
                }
                let d = f.handle_event();
                assert!(!d.discrete_states_need_update && !d.values_changed);
            }
            t = step.last_successful_time;
            if !step.early_return {
                assert_eq!(t, grid);
                break;
            }
            assert!(t < grid);
        }
        assert_eq!(
            f.get_int32(&counts).1,
            f2.get_integer(&counts).1,
            "t = {grid}"
        );
    }
    let onsets = f.get_int32(&counts).1;
    let on_now = f.get_boolean(&active).1;
    for k in 0..2 {
        assert!(onsets[k] >= 1, "bearing {k} was touched: {onsets:?}");
        let expected = 2 * onsets[k] as usize - usize::from(on_now[k]);
        assert_eq!(switches[k], expected, "bearing {k}");
    }
    assert!(returns >= switches[0] + switches[1]);
    let outputs = real_outputs();
    let (_, end) = f.get_float64(&outputs);
    let (_, end2) = f2.get_real(&outputs);
    for (i, (v, w)) in end.iter().zip(&end2).enumerate() {
        assert!(
            (v - w).abs() <= 1e-12 * w.abs() || v == w,
            "{}: {v} vs FMI 2.0 {w}",
            interface::VARIABLES
                .iter()
                .find(|r| r.value_reference == outputs[i])
                .unwrap()
                .name
        );
    }
    eprintln!("early return: {returns} returns, gap switches {switches:?}, onsets {onsets:?}");
}

/// The Real outputs of the table.
fn real_outputs() -> Vec<u32> {
    use fmi_harness::suite::Kind as Type;
    SUBJECT.value_references(model_description::Causality::Output, Type::Real)
}

/// Model Exchange with a fixed-step RK4 importer (h = 1 µs) and event location by bisection
/// (fmi_harness::fmi3::fixed_step_importer) over the first 20 ms of the drop: the times at
/// which an event indicator changes sign are the events (contact and whirl switches)
/// fmi3DoStep's early return reports, to 2e-9 s (RK4's local error at h = 1 µs, O(h^5), is about 1e-16 m in the gap
/// against |delta'| of order 1e-2 m/s: 1e-14 s; the bisection stops at 1e-10 s; measured
/// 7.1e-10 s); and the state at the end is Co-Simulation's to 1e-6 of the clearance
/// (positions) and of the clearance over the bearing arm 0.12 m (tilts). Measured: 2.9e-7 at
/// solver.rtol 1e-8, the Co-Simulation tolerance's share; at solver.rtol 1e-12 it is 1.9e-9,
/// falling as h^2.5 with the importer's step (1.0e-8 at 2 µs, 3.0e-10 at 0.5 µs: the Hertz
/// force's delta^1.5 limits RK4's order in the steps after each onset).
#[test]
fn model_exchange_finds_the_early_return_events_and_the_same_motion() {
    let t_end = 0.02;
    let f = drop3(Kind::Cs { event_mode: true });
    let cs_events = f.early_return_events(0.0, t_end);
    assert!(cs_events.len() >= 2, "{cs_events:?}");
    let me = drop3(Kind::Me);
    // Every indicator: the contact switches and the whirl switches (bearingA.backward), at
    // which early return stops too.
    let run = fixed_step_importer(&me, 0.0, t_end, 1e-6, 0..interface::EVENT_INDICATORS.len());
    let cs_events: Vec<f64> = cs_events
        .into_iter()
        .filter(|&e| e < t_end - 1e-9)
        .collect();
    assert_eq!(
        run.events.len(),
        cs_events.len(),
        "{:?} vs {cs_events:?}",
        run.events
    );
    let worst = run
        .events
        .iter()
        .zip(&cs_events)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let states = [vr::ROTOR_X, vr::ROTOR_Y, vr::ROTOR_BETA_X, vr::ROTOR_BETA_Y];
    let (_, cs) = f.get_float64(&states);
    let index = [state::X, state::Y, state::BETA_X, state::BETA_Y];
    let arm = 0.12;
    let scale = [CLEARANCE, CLEARANCE, CLEARANCE / arm, CLEARANCE / arm];
    let differences: Vec<f64> = (0..4)
        .map(|i| (run.x[index[i]] - cs[i]).abs() / scale[i])
        .collect();
    eprintln!(
        "model exchange: {} events, worst |t_ME - t_CS| = {worst:e} s, state differences {differences:?} (of c, c/arm)",
        run.events.len()
    );
    assert!(worst <= 2e-9, "worst event time difference {worst:e} s");
    for (i, d) in differences.iter().enumerate() {
        assert!(*d <= 1e-6, "state {i}: {d:e}");
    }
    let onsets = me.get_int32(&[vr::BEARING_A_COUNT, vr::BEARING_B_COUNT]).1;
    let cs_onsets = f.get_int32(&[vr::BEARING_A_COUNT, vr::BEARING_B_COUNT]).1;
    assert_eq!(onsets, cs_onsets);
}

/// Gravity on, the AMBs switched off after 5 ms: every output after every step equals the
/// FMI 2.0 instance's, bit for bit (the same model calls).
#[test]
fn a_co_simulation_drop_is_the_fmi2_one_bit_for_bit() {
    let f2 = ROTOR.instantiate("fmi2", false);
    assert_eq!(f2.set_real(&[vr::GRAVITY], &[9.81]), fmi_harness::fmi2::OK);
    f2.initialize();
    let f3 = Fmu3::co_simulation(api(), TOKEN, false, false, false);
    assert!(!f3.c.is_null(), "{:#?}", f3.log.take());
    assert_eq!(f3.set_float64(&[vr::GRAVITY], &[9.81]), OK);
    assert_eq!(f3.enter_initialization_mode(None, 0.0, None), OK);
    assert_eq!(f3.exit_initialization_mode(), OK, "{:#?}", f3.log.take());
    let switches = [vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE];
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let mut touched = false;
    for k in 0..STEPS {
        let t = k as f64 * H;
        if k == 50 {
            assert_eq!(
                f2.set_boolean(&switches, &[false, false]),
                fmi_harness::fmi2::OK
            );
            assert_eq!(f3.set_boolean(&switches, &[false, false]), OK);
        }
        assert_eq!(f2.do_step(t, H), fmi_harness::fmi2::OK);
        let step = f3.do_step(t, H);
        assert_eq!(step.status, OK);
        let (_, values) = f3.get_float64(&OUTPUTS);
        let expected = f2.get_real(&OUTPUTS).1;
        assert_eq!(bits(&values), bits(&expected), "t = {}", t + H);
        touched |= values[2] > 0.0;
    }
    assert!(touched, "the drop reached bearing A");
}
