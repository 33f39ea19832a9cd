"""The two masters of the closed loop: the Python controller-in-the-loop (the rotor FMU stepped
by fmpy, the law of controller.py in Python) and the FMU container simulated by fmpy."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..fmi import by_type, model_defaults, set_value
from ..fmpy_log import LogCapture, simulate
from ..paths import CONTAINER_FMU, CONTROLLER_FMU, ROTOR_FMU
from .controller import PythonController
from .system import RECORDED, rotor_start_values

SCHEMES = ("gauss-seidel", "jacobi")


def run_python_loop(
    h: float,
    t_stop: float,
    scheme: str = "gauss-seidel",
    controller: dict | None = None,
    rotor: dict | None = None,
    rotor_fmu: Path = ROTOR_FMU,
    controller_fmu: Path = CONTROLLER_FMU,
    progress=None,
) -> np.ndarray:
    """Steps the rotor FMU at the fixed communication step h with the control law in Python.

    scheme "gauss-seidel": at t_k read rotor.x, rotor.y, compute F_k (from the measurement at
    t_k) and hold it over [t_k, t_k + h] - what a controls engineer writes first.
    scheme "jacobi": the rotor gets the controller's output of the previous communication
    point, computed from the measurement one step older (the controller stepped with its input
    held): what a parallel co-simulation master such as the FMU container does.
    Returns the recorded rotor outputs at every communication point (t_0 included).
    """
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    if scheme not in SCHEMES:
        raise ValueError(f"scheme {scheme!r}: gauss-seidel or jacobi")
    params = model_defaults(controller_fmu)
    params.update(controller or {})
    rotor_values = rotor_start_values(model_defaults(rotor_fmu), **(rotor or {}))
    ctrl = PythonController(params)

    md = read_model_description(str(rotor_fmu), validate=False)
    variables = {v.name: v for v in md.modelVariables}
    unzipdir = extract(str(rotor_fmu))
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="rotor",
    )
    fmu.instantiate()
    n = int(round(t_stop / h))
    reals, integers, booleans = by_type([variables[name] for name in RECORDED])
    real_out = [v.valueReference for v in reals]
    int_out = [v.valueReference for v in integers]
    bool_out = [v.valueReference for v in booleans]
    names = [v.name for v in reals + integers + booleans]
    rows = np.zeros((n + 1, 1 + len(names)))
    fx, fy = variables["amb.Fx"].valueReference, variables["amb.Fy"].valueReference
    omega_vr = variables["drive.Omega"].valueReference
    x_vr, y_vr = variables["rotor.x"].valueReference, variables["rotor.y"].valueReference
    try:
        fmu.setupExperiment(startTime=0.0, stopTime=n * h)
        for name, value in rotor_values.items():
            set_value(fmu, variables[name].type, variables[name].valueReference, value)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()

        def record(k, t):
            rows[k, 0] = t
            r = fmu.getReal(real_out) if real_out else []
            i = fmu.getInteger(int_out) if int_out else []
            b = fmu.getBoolean(bool_out) if bool_out else []
            rows[k, 1:] = list(r) + list(i) + [float(v) for v in b]

        measured = fmu.getReal([x_vr, y_vr])
        # Jacobi: the output the controller published at the previous point. At t_0 it is the
        # output for the rotor's initial position: the container propagates the outputs to the
        # connected inputs when it leaves initialization.
        published = ctrl.forces(measured) if scheme == "jacobi" else None
        for k in range(n):
            t = k * h
            if scheme == "gauss-seidel":
                force = ctrl.forces(measured)
            else:
                force = published
            # Recorded as a master records: the rotor's outputs at t_k before the inputs for
            # the next step are set (amb.forceX/Y: the force of the step that ended at t_k),
            # except at t_0, where the inputs set in initialization are shown.
            if k > 0:
                record(k, t)
            fmu.setReal([fx, fy, omega_vr], [force[0], force[1], ctrl.omega(t)])
            if k == 0:
                record(k, t)
            ctrl.advance(measured, h)
            if scheme == "jacobi":
                published = ctrl.forces(measured)
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            measured = fmu.getReal([x_vr, y_vr])
            if progress and k % max(1, n // 10) == 0:
                progress(k, n)
        record(n, n * h)
        fmu.terminate()
    finally:
        fmu.freeInstance()
    dtype = [("time", float)] + [(name, float) for name in names]
    return np.rec.fromarrays(rows.T, dtype=dtype)


# Messages of the tools, not of our FMUs, that a run shows, by their start, and what they mean.
# All three come from the container runtime of fmu-manipulation-toolbox
# (resources/linux64/container.so) on every instantiation; "Solver configure...." is a trace its
# solver_new() logs with status Error before it sets up its Model Exchange solver (not used
# here: both FMUs are Co-Simulation); the run goes on with status OK.
KNOWN_TOOL_MESSAGES = {
    "FMUContainer ": "the container runtime's version banner",
    "Container use PARALLEL mode with MONO thread": "the container's scheduling as built: both FMUs "
                                                    "stepped from the previous outputs (jacobi), in one thread",
    "Solver configure....": "a trace the container runtime logs at error level on every "
                            "instantiation (its Model Exchange solver set-up, unused here); not a failure",
}
STATUS = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")


def tool_messages(records) -> list[str]:
    """The lines to show for the log records [(status, category, message)] of a tool: a known
    message once, with what it means; any other message as it is."""
    lines, explained = [], set()
    for status, _, message in records:
        text = message.strip()
        label = STATUS[status] if 0 <= status < len(STATUS) else str(status)
        known = next((k for k in KNOWN_TOOL_MESSAGES if text.startswith(k)), None)
        if known is None:
            lines.append(f"[{label}] {text}")
        elif known not in explained:
            explained.add(known)
            lines.append(f'"[{label}] {text}": {KNOWN_TOOL_MESSAGES[known]}')
    return lines


def run_container(h: float, t_stop: float, container_fmu: Path = CONTAINER_FMU, log=None,
                  output=None) -> np.ndarray:
    """Simulates the FMU container with fmpy at its own step (output every communication point).

    log: a fmpy_log.LogCapture that receives the container's log messages; without one they
    are printed through tool_messages(). output: the names to record (default RECORDED)."""
    capture = LogCapture() if log is None else log
    result = simulate(
        container_fmu,
        capture=capture,
        debug_logging=False,
        start_time=0.0,
        stop_time=t_stop,
        step_size=h,
        output_interval=h,
        output=RECORDED if output is None else output,
        fmi_type="CoSimulation",
    )
    if log is None:
        for line in tool_messages(capture.records):
            print(f"[closed-loop] container log: {line}")
    return result


def max_difference(a: np.ndarray, b: np.ndarray, name: str, t0=-np.inf, t1=np.inf) -> float:
    """Largest |a - b| of a variable over the common communication points in [t0, t1)."""
    n = min(len(a), len(b))
    t = a["time"][:n]
    assert np.allclose(t, b["time"][:n], rtol=0, atol=1e-9), "different time grids"
    window = (t >= t0) & (t < t1)
    return float(np.max(np.abs(a[name][:n][window] - b[name][:n][window])))
