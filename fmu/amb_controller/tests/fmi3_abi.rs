//! The real AmbController library through its FMI 3.0 C ABI (the same cdylib as
//! tests/fmi2_abi.rs): every `fmi3*` symbol resolves, Model Exchange is refused, and the
//! power loss at tFail is a time event: reported as nextEventTime, and with event mode and
//! early return the step stops exactly there; without early return the controller is its
//! FMI 2.0 self, bit for bit.
//!
//! Run with `cargo test --release -p amb_controller_fmu --test fmi3_abi`.

use amb_controller::interface::vr;
use fmi_harness::fmi3::{Api, Fmu3, ERROR, NAMES, OK};
use fmi_harness::FmuLibrary;
use model_description::fmi3::TIME_VALUE_REFERENCE;

const CONTROLLER: FmuLibrary = FmuLibrary::new("amb_controller_fmu", amb_controller::GUID);
const TOKEN: &str = amb_controller::GUID;
/// Communication step, and a failure time off its grid (between the 12th and 13th point).
const H: f64 = 1e-3;
const T_FAIL: f64 = 0.01234;
const STEPS: usize = 20;

fn api() -> &'static Api {
    static API: std::sync::OnceLock<Api> = std::sync::OnceLock::new();
    API.get_or_init(|| Api::load(&CONTROLLER.path().unwrap()).unwrap_or_else(|e| panic!("{e}")))
}

/// A sensor signal that keeps the loops busy: x(t), y(t), Ω(t).
fn sensors(t: f64) -> [f64; 3] {
    [
        2e-5 * (300.0 * t).sin(),
        -1e-5 * (170.0 * t).cos(),
        50.0 * t,
    ]
}

const SENSORS: [u32; 3] = [vr::SENSOR_X, vr::SENSOR_Y, vr::SENSOR_OMEGA];
const OUTPUTS: [u32; 3] = [vr::AMB_FX, vr::AMB_FY, vr::DRIVE_TORQUE];

fn initialized(event_mode: bool, early_return: bool) -> Fmu3 {
    let f = Fmu3::co_simulation(api(), TOKEN, false, event_mode, early_return);
    assert!(!f.c.is_null(), "{:#?}", f.log.take());
    assert_eq!(f.set_float64(&[vr::T_FAIL], &[T_FAIL]), OK);
    assert_eq!(f.enter_initialization_mode(None, 0.0, None), OK);
    assert_eq!(f.exit_initialization_mode(), OK, "{:#?}", f.log.take());
    f
}

#[test]
fn every_fmi3_function_resolves_and_model_exchange_is_refused() {
    assert_eq!(NAMES.len(), 75);
    Fmu3::assert_co_simulation_only(api(), TOKEN);
    // A Model Exchange function on a Co-Simulation instance in Event Mode (a state where the
    // function exists): refused as belonging to the other interface type.
    let f = initialized(true, true);
    assert_eq!(f.set_time(0.0), ERROR);
    let records = f.log.take();
    assert_eq!(records.len(), 1, "{records:#?}");
    assert!(
        records[0].message.starts_with("fmi3SetTime")
            && records[0].message.contains("other interface type"),
        "{records:#?}"
    );
    assert_eq!(f.reset(), OK);
}

/// Without early return (and without or with event mode) every output after every step is
/// the FMI 2.0 one, bit for bit: the same model call (the power loss at the first
/// communication point t >= tFail, as FMI 2.0 documents it).
#[test]
fn without_early_return_the_controller_is_its_fmi2_self() {
    let f2 = CONTROLLER.instantiate("fmi2", false);
    assert_eq!(f2.set_real(&[vr::T_FAIL], &[T_FAIL]), fmi_harness::fmi2::OK);
    f2.initialize();
    let mut reference = Vec::new();
    let mut t = 0.0;
    for _ in 0..STEPS {
        assert_eq!(f2.set_real(&SENSORS, &sensors(t)), fmi_harness::fmi2::OK);
        assert_eq!(f2.do_step(t, H), fmi_harness::fmi2::OK);
        t += H;
        reference.push(f2.get_real(&OUTPUTS).1);
    }
    for event_mode in [false, true] {
        let f = initialized(event_mode, false);
        if event_mode {
            assert_eq!(f.update_discrete_states().next_event_time, Some(T_FAIL));
            assert_eq!(f.enter_step_mode(), OK);
        }
        let mut t = 0.0;
        for expected in &reference {
            assert_eq!(f.set_float64(&SENSORS, &sensors(t)), OK);
            let step = f.do_step(t, H);
            assert_eq!(step.status, OK);
            assert!(!step.early_return && !step.event_handling_needed);
            t += H;
            let (_, values) = f.get_float64(&OUTPUTS);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&values),
                bits(expected),
                "t = {t}, event mode {event_mode}"
            );
        }
    }
}

/// With event mode and early return: fmi3UpdateDiscreteStates after initialization reports
/// nextEventTime = tFail; the step over tFail returns early with lastSuccessfulTime = tFail
/// exactly (bit for bit) and eventHandlingNeeded; the controller is powered at the grid point
/// before and unpowered from tFail on (forces and torque 0), the time variable reads tFail,
/// and no further time event is reported. An FMI 2.0 run whose grid contains tFail gives the
/// same outputs at every point: the switch is exact, not rounded to the grid.
#[test]
fn early_return_stops_exactly_at_t_fail() {
    let f = initialized(true, true);
    let d = f.update_discrete_states();
    assert_eq!(d.status, OK);
    assert!(!d.discrete_states_need_update);
    assert_eq!(d.next_event_time, Some(T_FAIL));
    assert_eq!(f.enter_step_mode(), OK);
    let mut t = 0.0;
    let mut points = Vec::new();
    let mut grid = 0.0;
    let mut early = 0;
    for _ in 0..STEPS {
        grid += H;
        while t < grid {
            assert_eq!(f.set_float64(&SENSORS, &sensors(t)), OK);
            let step = f.do_step(t, grid - t);
            assert_eq!(step.status, OK, "{:#?}", f.log.take());
            let (_, powered) = f.get_boolean(&[vr::POWERED]);
            if step.event_handling_needed {
                early += 1;
                assert!(step.early_return);
                assert_eq!(step.last_successful_time.to_bits(), T_FAIL.to_bits());
                assert_eq!(f.float64(TIME_VALUE_REFERENCE), T_FAIL);
                assert!(!powered[0]);
                assert_eq!(f.get_float64(&OUTPUTS).1, vec![0.0; 3]);
                assert_eq!(f.enter_event_mode(), OK);
                let d = f.update_discrete_states();
                assert_eq!(d.status, OK);
                assert_eq!(d.next_event_time, None);
                assert_eq!(f.enter_step_mode(), OK);
            } else {
                assert_eq!(powered[0], step.last_successful_time < T_FAIL);
            }
            t = step.last_successful_time;
            points.push((t, f.get_float64(&OUTPUTS).1));
        }
    }
    assert_eq!(early, 1);
    // FMI 2.0 with tFail on the grid.
    let f2 = CONTROLLER.instantiate("fmi2", false);
    assert_eq!(f2.set_real(&[vr::T_FAIL], &[T_FAIL]), fmi_harness::fmi2::OK);
    f2.initialize();
    let mut t = 0.0;
    for (end, expected) in &points {
        assert_eq!(f2.set_real(&SENSORS, &sensors(t)), fmi_harness::fmi2::OK);
        assert_eq!(
            f2.do_step(t, end - t),
            fmi_harness::fmi2::OK,
            "{:#?}",
            f2.log.take()
        );
        t = *end;
        assert_eq!(&f2.get_real(&OUTPUTS).1, expected, "t = {t}");
    }
}
