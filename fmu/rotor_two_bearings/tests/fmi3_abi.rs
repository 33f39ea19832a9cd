//! The real RotorTwoBearings library through its FMI 3.0 C ABI (the same cdylib as
//! tests/fmi2_abi.rs): the FMI 3.0 version resolves, Model Exchange is refused, and a
//! Co-Simulation drop (without event mode) is the FMI 2.0 one, bit for bit.
//!
//! Run with `cargo test --release -p rotor_two_bearings_fmu --test fmi3_abi`.

use fmi_harness::fmi3::{Api, Fmu3, OK};
use fmi_harness::FmuLibrary;
use rotor_two_bearings::interface::vr;

const ROTOR: FmuLibrary = FmuLibrary::new("rotor_two_bearings_fmu", rotor_two_bearings::GUID);
const TOKEN: &str = rotor_two_bearings::GUID;
const H: f64 = 1e-4;
const STEPS: usize = 200;
const OUTPUTS: [u32; 4] = [vr::ROTOR_X, vr::ROTOR_Y, vr::BEARING_A_N, vr::BEARING_B_N];

fn api() -> &'static Api {
    static API: std::sync::OnceLock<Api> = std::sync::OnceLock::new();
    API.get_or_init(|| Api::load(&ROTOR.path().unwrap()).unwrap_or_else(|e| panic!("{e}")))
}

#[test]
fn the_version_resolves_and_model_exchange_is_refused() {
    Fmu3::assert_co_simulation_only(api(), TOKEN);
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
