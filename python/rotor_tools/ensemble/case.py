"""One case of docs/ensembles.md ("One case"), on an FMU2Slave that is reused across cases.

A Model instantiates the FMU once (per Dask worker thread, or once for the serial run)
and calls fmi2Reset before every case after the first, as fmpy's parameter-variation example
does; fmpy's freeInstance also unloads the shared library, so a fresh FMU2Slave is only made
when a reset fails. run_case() never raises: a case whose setting, initialization or step fails
is a row with its error message (the FMU's logged error appended) and no output values.

The serial runner and the Dask engine both call run_case(): the case procedure is here only."""

from __future__ import annotations

import itertools

from .. import fmpy_log  # first: the one process-wide FMI logger (fmpy 0.3.32's printf proxy)
from ..fmi import set_value
from .spec import Spec

_NAMES = itertools.count()


class Model:
    """An extracted FMU (unzip_dir) and one co-simulation instance of it."""

    def __init__(self, unzip_dir, md):
        from fmpy.fmi2 import FMU2Slave  # noqa: F401  (fails here when the worker lacks fmpy)

        self.unzip_dir = str(unzip_dir)
        self.md = md
        self.log = fmpy_log.LogCapture()
        self.instance_name = f"ensemble-{next(_NAMES)}"
        fmpy_log.route(self.instance_name, self.log)
        self.slave = None
        self.used = False
        self._instantiate()

    def _instantiate(self):
        from fmpy.fmi2 import FMU2Slave

        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzip_dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName=self.instance_name)
        self.slave.instantiate(callbacks=fmpy_log.make_callbacks(), loggingOn=False)
        self.used = False

    def fresh(self):
        """The instance in Instantiated state: fmi2Reset after a case, a new instance if the
        reset fails (an instance left in error, say)."""
        if self.used:
            try:
                self.slave.reset()
            except Exception:
                try:
                    self.slave.freeInstance()
                except Exception:
                    pass
                self._instantiate()
        self.used = True
        self.log.clear()
        return self.slave

    def close(self):
        if self.slave is not None:
            try:
                self.slave.freeInstance()
            finally:
                self.slave = None
                fmpy_log.unroute(self.instance_name)


def _get(slave, var):
    if var.kind == "Real":
        return slave.getReal([var.vr])[0]
    if var.kind == "Boolean":
        return bool(slave.getBoolean([var.vr])[0])
    return int(slave.getInteger([var.vr])[0])


def _message(phase, error, log):
    """One line: the failing phase, fmpy's exception, the FMU's warnings and errors."""
    logged = [m for status, _, m in log.records if status >= 1]  # fmi2Warning and worse
    text = f"{phase}: {error}"
    if logged:
        text += " | " + " | ".join(logged[-3:])
    return text


def failed_row(spec: Spec, i: int, message: str) -> dict:
    """The row of a case that did not run: its drawn and grid values, no outputs, the message."""
    row = {"case": i, **spec.case_inputs(i)}
    for var in spec.outputs:
        row[var.name] = None
    row["error"] = " ".join(message.split())  # no newlines: one row is one CSV line (store.py)
    return row


def run_case(model: Model, spec: Spec, i: int) -> dict:
    """The row of case i: case, the drawn and grid values, the outputs, error ("" if it ran)."""
    row = failed_row(spec, i, "")
    phase = "instantiate"
    try:
        slave = model.fresh()
        # 1. setupExperiment(tolerance if given, start 0, stop), enterInitializationMode.
        phase = "setupExperiment"
        slave.setupExperiment(tolerance=spec.tolerance, startTime=0.0, stopTime=spec.stop)
        phase = "enterInitializationMode"
        slave.enterInitializationMode()
        # 2. [base], overridden by the grid point and the draws; each once, in name order.
        values = spec.values(i)
        for name, value in values.items():
            phase = f"set {name} = {value!r}"
            var = spec.variables[name]
            set_value(slave, var.kind, var.vr, value)
        # 3.
        phase = "exitInitializationMode"
        slave.exitInitializationMode()
        # 4. each AMB switch (amb.active; ambA.active, ambB.active) false before the first step
        # starting at t >= fail (within 1e-9 relative); "still true": the value the case set,
        # else the FMU's start value.
        active = {amb.name: bool(values.get(amb.name, amb.start)) for amb in spec.fail_switches}
        threshold = spec.fail - 1e-9 * max(1.0, abs(spec.fail))
        t = 0.0
        h = spec.step
        for k in range(spec.steps):
            if t >= threshold:
                for amb in spec.fail_switches:
                    if active[amb.name]:
                        phase = f"set {amb.name} = False at t = {t!r}"
                        slave.setBoolean([amb.vr], [False])
                        active[amb.name] = False
            phase = f"doStep(t = {t!r})"
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t = t + h
        # 5. the outputs, read at the end.
        phase = "read outputs"
        outputs = {var.name: _get(slave, var) for var in spec.outputs}
        phase = "terminate"
        slave.terminate()
    except Exception as error:  # noqa: BLE001: every failure is the case's row
        return failed_row(spec, i, _message(phase, error, model.log))
    row.update(outputs)
    return row

