"""One process-wide FMI logger behind fmpy's printf proxy, routed by instance name.

fmpy's printf proxy (fmpy/logging) keeps ONE process-wide target: every addLoggerProxy() call
redirects all proxied callbacks, fmpy's defaultCallbacks included, to the logger registered
last, and a target that Python has freed is a dangling pointer (segfault on the next message).
So this module registers a single dispatcher, on import, that lives for the whole process and
routes each message by instance name (route()); simulate() re-registers it after
simulate_fmu(logger=...). Import this module before anything instantiates an FMU."""

from __future__ import annotations

import re
from ctypes import byref

from fmpy import calloc, free
from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.logging import addLoggerProxy
from fmpy.simulation import simulate_fmu  # also re-exported: imported from here, the dispatcher is in place

# The logEvents messages of docs/interface.md: contact onset/loss and the stick-slip law's
# stick, slip and slip reversed (kinds "onset", "loss", "stick", "slip", "slip reversed").
EVENT_RE = re.compile(r"(?:contact )?(onset|loss|stick|slip reversed|slip) at t = ([0-9.eE+-]+) s")


def _text(value) -> str:
    return value.decode(errors="replace") if isinstance(value, bytes) else str(value)


class LogCapture:
    """Records (status, category, message) of every FMI logger call routed to it."""

    def __init__(self):
        self.records = []

    def __call__(self, component, instance_name, status, category, message):
        self.records.append((int(status), _text(category), _text(message)))

    def clear(self):
        self.records.clear()

    def events(self):
        """[(kind, t)] from the logEvents contact and stick-slip messages, in log order."""
        out = []
        for _, category, message in self.records:
            if category != "logEvents":
                continue
            match = EVENT_RE.search(message)
            if match:
                out.append((match.group(1), float(match.group(2))))
        return out


_SINKS = {}
UNROUTED = LogCapture()  # messages of instances nobody routed


def _dispatch(component, instance_name, status, category, message):
    _SINKS.get(_text(instance_name), UNROUTED)(component, instance_name, status, category, message)


_DISPATCH = fmi2CallbackLoggerTYPE(_dispatch)
_CALLBACKS = []  # keeps every callback struct handed to an instance alive


def make_callbacks():
    """fmi2CallbackFunctions whose logger is the dispatcher behind fmpy's printf proxy."""
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _DISPATCH
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    _CALLBACKS.append(callbacks)
    return callbacks


def route(instance_name: str, sink) -> None:
    """Sends the messages of the instance named instance_name to sink (a LogCapture)."""
    _SINKS[instance_name] = sink


def unroute(instance_name: str) -> None:
    _SINKS.pop(instance_name, None)


def simulate(fmu, capture=None, debug_logging=True, **kwargs):
    """fmpy.simulate_fmu, optionally with its log messages (by default with debug logging on)
    into `capture` (a LogCapture)."""
    if capture is None:
        return simulate_fmu(str(fmu), **kwargs)
    try:
        return simulate_fmu(str(fmu), debug_logging=debug_logging, logger=capture, **kwargs)
    finally:
        make_callbacks()  # fmpy's logger wrapper dies with simulate_fmu: point the proxy back


make_callbacks()  # fmpy's defaultCallbacks now also reach the live dispatcher
