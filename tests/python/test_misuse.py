"""A smoke test of misuse through fmpy's ctypes functions (docs/fmi-conformance.md, state machine and logging):
each call returns fmi2Error and logs exactly one message that names the function. The
exhaustive C-ABI misuse suite is in Rust. Plus fmpy.simulate_fmu(validate=True) on the
DefaultExperiment."""

import math

import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error, fmi2Real, fmi2True, fmi2ValueReference

from rotor_tools.slave import Slave


def _initialized(slave):
    slave.start(tolerance=1e-8, stop_time=1.0)
    slave.logger.clear()
    return slave


def _do_step_before_init(slave):
    slave.fmu.fmi2DoStep(slave.fmu.component, 0.0, 1e-3, fmi2True)


def _get_unknown_vr(slave):
    _initialized(slave)
    vr = (fmi2ValueReference * 1)(987654)
    value = (fmi2Real * 1)()
    slave.fmu.fmi2GetReal(slave.fmu.component, vr, 1, value)


def _set_fixed_parameter_after_init(slave):
    _initialized(slave)
    vr = (fmi2ValueReference * 1)(slave.vr("clearance"))
    slave.fmu.fmi2SetReal(slave.fmu.component, vr, 1, (fmi2Real * 1)(5e-3))


def _set_nan_input(slave):
    _initialized(slave)
    vr = (fmi2ValueReference * 1)(slave.vr("amb.Fx"))
    slave.fmu.fmi2SetReal(slave.fmu.component, vr, 1, (fmi2Real * 1)(math.nan))


@pytest.mark.parametrize("misuse, function, words", [
    (_do_step_before_init, "fmi2DoStep", ["illegal call sequence"]),
    (_get_unknown_vr, "fmi2GetReal", ["987654"]),
    (_set_fixed_parameter_after_init, "fmi2SetReal", ["clearance"]),
    (_set_nan_input, "fmi2SetReal", ["amb.Fx", "NaN"]),
])
def test_misuse_returns_error_and_logs_one_message(fmu_dir, model_description, misuse, function,
                                                   words):
    slave = Slave(fmu_dir, model_description, f"misuse-{function}", logging_on=True)
    try:
        slave.logger.clear()
        with pytest.raises(FMICallException) as info:
            misuse(slave)
        assert info.value.function == function
        assert info.value.status == fmi2Error
        records = slave.logger.records
        assert len(records) == 1, records
        status, category, message = records[0]
        assert status == fmi2Error and category == "logStatusError", records[0]
        assert function in message, message
        for word in words:
            assert word.lower() in message.lower(), (word, message)
    finally:
        slave.free()


def test_simulate_default_experiment_with_validation(fmu_path):
    """fmpy validates modelDescription.xml and the start values, then runs the DefaultExperiment
    (0 .. 0.5 s, step 1e-4 s, tolerance 1e-8): the default case touches down and rubs."""
    res = simulate_fmu(str(fmu_path), validate=True)
    assert res["time"][0] == 0.0 and res["time"][-1] == pytest.approx(0.5, abs=1e-12)
    assert len(res) > 100  # fmpy picks its own output interval when none is given
    assert res["contact.count"][-1] >= 1
    assert res["contact.Nmax"][-1] >= res["contact.N"].max() > 0
