"""The masters of the closed loops: the Python controller-in-the-loop (the plant FMU stepped
by fmpy, the law of controller.py in Python, one controller per plane) and the FMU container
simulated by fmpy."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from ..fmi import by_type, model_defaults, set_value
from ..fmpy_log import LogCapture, simulate
from ..paths import CONTAINER_FMU, CONTROLLER_FMU, ROTOR_FMU
from .controller import PythonController
from .system import PLANAR, RECORDED, Loop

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
    """Steps the rotor FMU at the fixed communication step h with the control law in Python:
    run_loop for the planar system (PLANAR)."""
    loop = replace(PLANAR, plant_fmu=Path(rotor_fmu), controller_fmu=Path(controller_fmu))
    return run_loop(loop, h, t_stop, scheme=scheme, controller=controller, rotor=rotor,
                    progress=progress)


def run_loop(
    loop: Loop,
    h: float,
    t_stop: float,
    scheme: str = "gauss-seidel",
    controller: dict | None = None,
    rotor: dict | None = None,
    zero_start: bool = False,
    progress=None,
) -> np.ndarray:
    """Steps the plant FMU of `loop` at the fixed communication step h with one Python
    AmbController (controller.py) per plane of the loop.

    scheme "gauss-seidel": at t_k read the sensors, compute F_k (from the measurement at
    t_k) and hold it over [t_k, t_k + h] - what a controls engineer writes first.
    scheme "jacobi": the plant gets the controllers' output of the previous communication
    point, computed from the measurement one step older (the controllers stepped with their
    inputs held): what a parallel co-simulation master such as the FMU container does.
    zero_start (jacobi only): every coupling is 0 over the first step (the controllers measure 0,
    the plant gets no force and no speed), as fmpy's SSP master (fmpy.ssp.simulation) starts;
    otherwise the first step's couplings are the initial outputs, as the container's.
    controller: overrides of every controller's parameters (after the loop's own); rotor:
    overrides of the plant's start values.
    The controllers output what loop.command says (forces, or control currents: controller.py's
    commands); with loop.power the plant's Boolean input of that name follows the drive
    controller's controller.powered, published and held like the commands.
    Returns the recorded plant outputs at every communication point (t_0 included).
    """
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    if scheme not in SCHEMES:
        raise ValueError(f"scheme {scheme!r}: gauss-seidel or jacobi")
    if zero_start and scheme != "jacobi":
        raise ValueError("zero_start is a start of the jacobi scheme")
    params = model_defaults(loop.controller_fmu)
    params.update(loop.controller_starts(params))
    params.update(controller or {})
    rotor_values = loop.plant_starts(model_defaults(loop.plant_fmu), **(rotor or {}))
    ctrls = [PythonController(params) for _ in loop.planes]
    drive = loop.controllers.index(loop.drive)

    md = read_model_description(str(loop.plant_fmu), validate=False)
    variables = {v.name: v for v in md.modelVariables}
    unzipdir = extract(str(loop.plant_fmu))
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="rotor",
    )
    fmu.instantiate()
    n = int(round(t_stop / h))
    reals, integers, booleans = by_type([variables[name] for name in loop.recorded])
    real_out = [v.valueReference for v in reals]
    int_out = [v.valueReference for v in integers]
    bool_out = [v.valueReference for v in booleans]
    names = [v.name for v in reals + integers + booleans]
    rows = np.zeros((n + 1, 1 + len(names)))
    inputs = [variables[name].valueReference for p in loop.planes for name in p.forces]
    inputs.append(variables["drive.Omega"].valueReference)
    sensors = [variables[name].valueReference for p in loop.planes for name in p.sensors]
    # The plant's Boolean input driven by the drive controller's controller.powered (the
    # current-driven loop's amb.active): the whole AMB loses power at tFail.
    power = [] if loop.power is None else [variables[loop.power].valueReference]

    def measure():
        values = list(fmu.getReal(sensors))
        return [values[2 * i:2 * i + 2] for i in range(len(loop.planes))]

    def forces(measured):
        """Every controller's commands (forces or currents, controller.command) and, with a
        power link, the drive controller's controller.powered, last."""
        out = [f for ctrl, m in zip(ctrls, measured) for f in ctrl.commands(m)]
        return out + ([ctrls[drive].powered()] if power else [])

    def apply(published, omega):
        n_real = len(inputs) - 1
        fmu.setReal(inputs, [float(v) for v in published[:n_real]] + [omega])
        if power:
            fmu.setBoolean(power, [bool(published[n_real])])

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

        measured = measure()
        if zero_start:
            measured = [[0.0, 0.0] for _ in loop.planes]
        # Jacobi: the output the controllers published at the previous point. At t_0 it is the
        # output for the plant's initial position: the container propagates the outputs to the
        # connected inputs when it leaves initialization (fmpy's SSP master does not: zero_start).
        published = None
        if scheme == "jacobi":
            published = [0.0] * (len(inputs) - 1 + len(power)) if zero_start else forces(measured)
        for k in range(n):
            t = k * h
            force = forces(measured) if scheme == "gauss-seidel" else published
            omega = 0.0 if zero_start and k == 0 else ctrls[drive].omega(t)
            # Recorded as a master records: the plant's outputs at t_k before the inputs for
            # the next step are set (e.g. amb.forceX/Y: the force of the step that ended at
            # t_k), except at t_0, where the inputs set in initialization are shown.
            if k > 0:
                record(k, t)
            apply(force, omega)
            if k == 0:
                record(k, t)
            for ctrl, m in zip(ctrls, measured):
                ctrl.advance(m, h)
            if scheme == "jacobi":
                published = forces(measured)
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            measured = measure()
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
