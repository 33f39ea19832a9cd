"""AmbController's law in Python, the same arithmetic as models/amb_controller/src/pid.rs: two PID axes
with saturation and anti-windup, the power loss at tFail and the drive-speed ramp; in current mode
(controller.command = current) the force command turned into control-current commands as
models/amb_controller/src/current.rs does (docs/actuator.md, "The controller's current output")."""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass
class PidAxis:
    """One axis of AmbController's law."""

    kp: float
    kd: float
    ki: float
    tf: float
    fmax: float
    integral: float = 0.0
    filter: float = 0.0

    def unsaturated(self, e: float) -> float:
        return self.kp * e + self.ki * self.integral + self.kd * (e - self.filter) / self.tf

    def command(self, e: float) -> float:
        return min(max(self.unsaturated(e), -self.fmax), self.fmax)

    def advance(self, e: float, h: float) -> None:
        u = self.unsaturated(e)
        if not (abs(u) > self.fmax and e * u > 0.0):
            self.integral += e * h
        self.filter = e + (self.filter - e) * math.exp(-h / self.tf)


@dataclass
class PythonController:
    """AmbController in Python: two PidAxis, the power loss and the drive-speed ramp."""

    p: dict[str, float]
    axes: list[PidAxis] = field(default_factory=list)
    primed: bool = False
    time: float = 0.0

    def __post_init__(self):
        p = self.p
        self.axes = [PidAxis(p["kp"], p["kd"], p["ki"], p["Tf"], p["Fmax"]) for _ in range(2)]
        self.set_point = (p["x0"], p["y0"])

    def powered(self) -> bool:
        t_fail = self.p["tFail"]
        return self.time < t_fail - 1e-9 * max(abs(t_fail), 1.0)

    def forces(self, measured) -> tuple[float, float]:
        if not self.powered():
            return 0.0, 0.0
        out = []
        for axis, sp, m in zip(self.axes, self.set_point, measured):
            e = sp - m
            if not self.primed:
                axis.filter = e
            out.append(axis.command(e))
        return out[0], out[1]

    def current_mode(self) -> bool:
        """controller.command = current (2): the outputs are amb.ix, amb.iy."""
        return int(self.p.get("controller.command", 1)) == 2

    def commands(self, measured) -> tuple[float, float]:
        """The outputs the plant gets: the forces amb.Fx, amb.Fy, or in current mode the
        control currents amb.ix, amb.iy = (F - amb.ksEstimate x) / amb.kiEstimate with x the
        measured position (0 from tFail on, as the forces)."""
        forces = self.forces(measured)
        if not self.current_mode():
            return forces
        if not self.powered():
            return 0.0, 0.0
        ki, ks = self.p["amb.kiEstimate"], self.p["amb.ksEstimate"]
        return tuple((f - ks * m) / ki for f, m in zip(forces, measured))

    def advance(self, measured, h: float) -> None:
        if self.powered():
            for axis, sp, m in zip(self.axes, self.set_point, measured):
                e = sp - m
                if not self.primed:
                    axis.filter = e
                axis.advance(e, h)
            self.primed = True
        self.time += h

    def omega(self, t: float) -> float:
        p = self.p
        if t >= p["ramp.tEnd"]:
            return p["drive.OmegaEnd"]
        if t <= p["ramp.tStart"]:
            return p["drive.OmegaStart"]
        s = (t - p["ramp.tStart"]) / (p["ramp.tEnd"] - p["ramp.tStart"])
        return p["drive.OmegaStart"] + s * (p["drive.OmegaEnd"] - p["drive.OmegaStart"])
