"""Parameters set by name before initialization reach the model (FMI 2.0 §4.2.4: a parameter,
initial "exact" by default, may be set in Instantiated and in Initialization Mode)."""

import pytest
from fmpy import simulate_fmu

from rotor_tools.slave import Slave


@pytest.mark.parametrize("name, value", [
    ("rotor.e", 0.0), ("clearance", 5e-3), ("gravity", 9.81), ("contact.mu", 0.1),
    ("contact.law", 1), ("solver.maxStep", 1e-4)])
def test_parameter_settable_before_initialization(fmu_dir, model_description, name, value):
    """FMI 2.0 §4.2.4: a parameter (initial "exact" by default) may be set in the Instantiated
    state and in Initialization Mode. The value must then reach the model."""
    slave = Slave(fmu_dir, model_description, "param", logging_on=True)
    try:
        slave.set_value(name, value)                 # Instantiated
        slave.fmu.setupExperiment(startTime=0.0)
        slave.fmu.enterInitializationMode()
        slave.set_value(name, value)                 # Initialization Mode
        slave.fmu.exitInitializationMode()
        assert slave.get([name])[0] == pytest.approx(value, rel=1e-15)
        assert not [r for r in slave.logger.records if r[0] >= 3], slave.logger.records
    finally:
        slave.free()


def test_simulate_fmu_with_parameter_start_values(fmu_dir, model_description):
    """What a user types first: simulate_fmu(start_values={parameter: value})."""
    res = simulate_fmu(str(fmu_dir), model_description=model_description, validate=False,
                       stop_time=1e-3, start_values={"rotor.e": 0.0, "rotor.x": 1e-4})
    assert res["rotor.y"][-1] == 0.0
