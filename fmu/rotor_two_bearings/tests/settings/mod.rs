//! Setting a scenario's variables on an FMU through its C ABI (`rotor_two_bearings::scenarios`,
//! docs/two-planes.md section 8): shared by the tests that run one.

use fmi_harness::fmi2::{Fmu, OK};
use rotor_two_bearings::scenarios::{Setting, Value};

/// Sets each of `settings` (before initialization) through fmi2SetReal, fmi2SetInteger or
/// fmi2SetBoolean; each must be accepted.
pub fn set_all(fmu: &Fmu, settings: &[Setting]) {
    for s in settings {
        let status = match s.value {
            Value::Real(v) => fmu.set_real(&[s.vr], &[v]),
            Value::Integer(v) => fmu.set_integer(&[s.vr], &[v]),
            Value::Boolean(v) => fmu.set_boolean(&[s.vr], &[v]),
        };
        assert_eq!(status, OK, "{} = {:?}", s.name, s.value);
    }
}
