"""FMI 3.0 Co-Simulation driven by hand (fmpy FMU3Slave, rotor_tools.fmi3.Slave3): early return
at the contact events, the AmbController's power loss as a time event, and an FMU state
serialized in one process and restored in another (docs/fmi3.md)."""

import numpy as np
from fmpy import read_model_description

from rotor_tools.fmi3 import Slave3
from rotor_tools.fmpy_log import LogCapture, simulate
from rotor_tools.nominal import C
from rotor_tools.state_child import continue_in_child, take_and_continue

H = 1e-4
STOP = 0.05
START = {"rotor.x": 0.9 * C}


def test_early_returns_happen_at_the_fmi2_log_event_times(fmu_path, fmu3_dir, md3):
    # FMI 2.0 reference: the logEvents messages (onset/loss at t = ...) of the same experiment
    # in Co-Simulation (rotor_tools.fmpy_log parses them). FMI 3.0: with earlyReturnAllowed the
    # FMU stops each fmi3DoStep at the first located event inside it (earlyReturn,
    # lastSuccessfulTime there). Both come from the same event location of the same
    # integrator on the same trajectory up to the event, so the times agree to the location's
    # precision: 1e-10 s (test_event_location.py locates events to ~1e-12 s).
    capture = LogCapture()
    simulate(fmu_path, capture=capture, stop_time=STOP, output_interval=H, start_values=START,
             output=["contact.count"], fmi_type="CoSimulation")
    expected = [t for kind, t in capture.events() if kind in ("onset", "loss")]
    assert len(expected) >= 20

    slave = Slave3(fmu3_dir, md3, "early", event_mode=True, early_return=True)
    returns = []
    try:
        slave.start(start_values=START)
        k = 1
        while slave.time < STOP - 1e-12:
            target = min(k * H, STOP)
            result = slave.step(target - slave.time)
            if result.early_return:
                assert result.last_successful_time < target
                returns.append(result.last_successful_time)
            if abs(slave.time - target) <= 1e-12:
                k += 1
        count = slave.get(["contact.count"])[0]
    finally:
        slave.close()
    assert len(returns) == len(expected), (returns[:5], expected[:5])
    assert np.max(np.abs(np.array(returns) - np.array(expected))) <= 1e-10
    assert count == len([1 for kind, _ in capture.events() if kind == "onset"])


def test_a_serialized_fmi3_state_continues_bit_for_bit_in_another_process(fmu3_dir, md3,
                                                                         tmp_path):
    # FMI 3.0 canSerializeFMUState (§2.2.6.4): fmi3SerializeFMUState bytes, taken mid-run after
    # contacts, deserialized by a fresh process into a never-initialized instance of the same
    # archive; stepping on must give the outputs of the original instance bit for bit (the
    # state is a value, as test_state_across_processes.py checks for FMI 2.0).
    names = [v.name for v in md3.modelVariables
             if v.causality == "output" and v.type == "Float64"] + ["contact.count"]
    parent = Slave3(fmu3_dir, md3, "parent")
    try:
        parent.start(start_values=START)
        for _ in range(150):
            parent.step(H)
        assert parent.get(["contact.count"])[0] >= 1, "the snapshot is taken after contacts"
        blob, t0, expected = take_and_continue(parent, "3", 100, H, names)
    finally:
        parent.close()
    assert continue_in_child("3", fmu3_dir, blob, t0, 100, H, names, tmp_path) == expected


T_FAIL = 0.0123456  # not on the 5e-5 s communication grid


def test_the_controller_loses_power_exactly_at_tfail_with_early_return(controller3_dir):
    # FMI 2.0 zeroes the forces from the first communication point t >= tFail on (rounded up
    # to the grid); FMI 3.0 with early return makes tFail a time event: the step containing
    # it ends at tFail exactly (lastSuccessfulTime = tFail, bit for bit: the FMU returns the
    # parameter it was given), the force is nonzero just before and zero from there on.
    md = read_model_description(str(controller3_dir), validate=False)
    h = md.defaultExperiment.stepSize and float(md.defaultExperiment.stepSize)
    slave = Slave3(controller3_dir, md, "controller", event_mode=True, early_return=True)
    try:
        slave.start(start_values={"tFail": T_FAIL, "sensor.x": 1e-4})
        forces, returns = [], []
        while slave.time < 0.02:
            before = slave.get(["amb.Fx"])[0]
            t = slave.time
            result = slave.step(h)
            if result.early_return:
                returns.append(result.last_successful_time)
            forces.append((t, before))
        assert returns == [T_FAIL]
        assert all(abs(f) > 0 for t, f in forces if t < T_FAIL)
        assert all(f == 0 for t, f in forces if t >= T_FAIL)
        assert any(t == T_FAIL for t, _ in forces), "a step starts at tFail"
    finally:
        slave.close()
