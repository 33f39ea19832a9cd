"""Slave: a hand-driven co-simulation instance (fmpy FMU2Slave) with name-based access, its
messages routed to a LogCapture through the process-wide logger of fmpy_log."""

from __future__ import annotations

import numpy as np
from fmpy.fmi2 import FMU2Slave

from . import fmpy_log
from .fmi import get_value, set_value


class Slave:
    """An FMU2Slave instantiated on an extracted archive, addressed by variable names."""

    def __init__(self, fmu_dir, md, instance_name="instance", logger=None, logging_on=False):
        self.md = md
        self.vars = {v.name: v for v in md.modelVariables}
        self.logger = logger if logger is not None else fmpy_log.LogCapture()
        fmpy_log.route(instance_name, self.logger)
        self.callbacks = fmpy_log.make_callbacks()
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(fmu_dir),
                             modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=instance_name)
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)
        if logging_on:
            self.fmu.setDebugLogging(True, [])

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, **values):
        """set(rotor__x=...): keyword names with "__" for "."."""
        for name, value in values.items():
            self.set_value(name.replace("__", "."), value)

    def set_value(self, name, value):
        var = self.vars[name]
        set_value(self.fmu, var.type, var.valueReference, value)

    def get(self, names):
        return np.array([get_value(self.fmu, self.vars[n].type, self.vars[n].valueReference)
                         for n in names])

    def start(self, start_values=None, tolerance=None, start_time=0.0, stop_time=None):
        self.fmu.setupExperiment(tolerance=tolerance, startTime=start_time, stopTime=stop_time)
        for name, value in (start_values or {}).items():
            self.set_value(name, value)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.time = start_time

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def free(self):
        self.fmu.freeInstance()
        fmpy_log.unroute(self.fmu.instanceName)

    def close(self):
        try:
            self.fmu.terminate()
        finally:
            self.free()
