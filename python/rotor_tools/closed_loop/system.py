"""The closed-loop systems: the links between the FMUs, the rotor outputs every variant
records, and the start values the system sets on the rotor and the controllers.

Three systems (docs/closed-loop.md): PLANAR, RotorAuxBearing with one AmbController;
PLANAR_CURRENT, the same pair current-driven (section "The current-driven loop"); and
TWO_PLANES, RotorTwoBearings with one AmbController per AMB plane (section "Two planes"). Each is
a Loop; the Python master, the container and the SSP builders read everything from it."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..paths import CLOSED_LOOP_OUT, CONTAINER_FMU, CONTROLLER_FMU, OUT, ROTOR_FMU, SSP, SSP_OUT

GRAVITY = 9.81

# The system's communication step and end time: AmbController's default experiment states the
# same (models/amb_controller/src/interface.rs; tests/python/test_ssp.py checks that they agree), and the
# container, the Python loop and the SSP's OMSimulator annotation use them.
COMMUNICATION_STEP = 5e-5
STOP_TIME = 0.8

# Links of the system: (from FMU, from port, to FMU, to port). FMU names are the model
# identifiers; the SSP and the container use the same list.
LINKS = [
    ("RotorAuxBearing", "rotor.x", "AmbController", "sensor.x"),
    ("RotorAuxBearing", "rotor.y", "AmbController", "sensor.y"),
    ("AmbController", "amb.Fx", "RotorAuxBearing", "amb.Fx"),
    ("AmbController", "amb.Fy", "RotorAuxBearing", "amb.Fy"),
    ("AmbController", "drive.Omega", "RotorAuxBearing", "drive.Omega"),
]

# The joint power failure (docs/closed-loop.md, "The drive loop"): the rotor in torque mode,
# its spin driven by the controller's speed loop, which measures rotor.Omega; from tFail the
# AMB forces and the drive torque are 0 together. These links replace the drive.Omega link.
TORQUE_LINKS = [link for link in LINKS if link[1] != "drive.Omega"] + [
    ("AmbController", "drive.torque", "RotorAuxBearing", "drive.torque"),
    ("RotorAuxBearing", "rotor.Omega", "AmbController", "sensor.Omega"),
]
# drive.mode = torque (2); the spin starts where the controller's speed command starts
# (drive.OmegaStart, 0 by default: the rotor is lifted at rest, then run up by the loop).
TORQUE_MODE = 2


def links(drive: str = "speed") -> list[tuple[str, str, str, str]]:
    """The links of the system for the drive `speed` (drive.Omega prescribed by the controller's
    ramp) or `torque` (the joint power failure)."""
    if drive not in ("speed", "torque"):
        raise ValueError(f"drive {drive!r}: speed or torque")
    return TORQUE_LINKS if drive == "torque" else LINKS


# Rotor outputs recorded by every variant (the container exposes them under these names).
RECORDED = [
    "rotor.x",
    "rotor.y",
    "rotor.vx",
    "rotor.vy",
    "amb.forceX",
    "amb.forceY",
    "contact.N",
    "contact.Nmax",
    "contact.penetration",
    "whirl.ratio",
    "contact.count",
    "contact.active",
    "whirl.backward",
]


def static_penetration(load: float, law: int, k_hertz: float, k_linear: float) -> float:
    """The penetration of a contact carrying `load` at rest: Hertz (law 2) load = kH d^1.5,
    linear load = kc d (docs/model.md section 2)."""
    if int(law) == 2:
        return (load / k_hertz) ** (2.0 / 3.0)
    return load / k_linear


def resting_position(rotor: dict[str, float]) -> float:
    """rotor.y of the rotor resting on the bottom of the bearing under its weight: the static
    penetration of the contact law (Hertz m g = kH d^1.5, linear m g = kc d)."""
    weight = rotor["rotor.m"] * GRAVITY
    penetration = static_penetration(weight, rotor["contact.law"], rotor["contact.kH"],
                                     rotor["contact.kc"])
    return -(rotor["clearance"] + penetration)


# Also recorded in torque mode: the spin and the energies of its balance.
TORQUE_RECORDED = RECORDED + ["rotor.Omega", "energy.drive", "energy.friction",
                              "energy.mechanical", "energy.balanceResidual"]


def recorded(drive: str = "speed") -> list[str]:
    return TORQUE_RECORDED if drive == "torque" else RECORDED


def rotor_start_values(rotor_defaults: dict[str, float], drive: str = "speed",
                       controller_defaults: dict[str, float] | None = None,
                       **overrides) -> dict[str, float]:
    """Start values the system sets on the rotor (besides its connected inputs). In torque mode
    the spin starts at the controller's speed command at t = 0 (drive.OmegaStart)."""
    values = {"amb.active": False, "gravity": GRAVITY}
    if drive == "torque":
        values["drive.mode"] = TORQUE_MODE
        values["rotor.Omega"] = (controller_defaults or {}).get("drive.OmegaStart", 0.0)
    values.update(overrides)
    merged = dict(rotor_defaults, **values)
    values.setdefault("rotor.y", resting_position(merged))
    return values


# ---- the systems as data

@dataclass(frozen=True)
class Plane:
    """One AMB plane of a system: its AmbController and the plant variables it is wired to."""

    controller: str  # the controller's component name (an AmbController instance)
    sensors: tuple[str, str]  # plant outputs read as its sensor.x, sensor.y
    # plant inputs driven by its commands: amb.Fx, amb.Fy (Loop.command "force") or amb.ix,
    # amb.iy (Loop.command "current")
    forces: tuple[str, str]


# The controller's outputs per Loop.command (AmbController's controller.command: force = 1,
# current = 2; docs/actuator.md, "The controller's current output").
COMMAND_PORTS = {"force": ("amb.Fx", "amb.Fy"), "current": ("amb.ix", "amb.iy")}
COMMAND_CODES = {"force": 1, "current": 2}


@dataclass(frozen=True)
class Loop:
    """A closed-loop system: a plant FMU, one AmbController per AMB plane, one of them driving
    the plant's speed; the outputs every variant records; the start values the system sets.
    Component names are the plant's model identifier and the controllers' names."""

    name: str  # the system's name: the container's file stem, the SSP's system
    description: str
    plant: str
    plant_fmu: Path
    planes: tuple[Plane, ...]
    drive: str  # the controller whose drive.Omega drives the plant's drive.Omega
    recorded: tuple[str, ...]
    # (plant defaults, overrides) -> the plant's start values (besides its connected inputs)
    plant_starts: Callable[..., dict]
    # controller defaults -> the start values the system sets on every controller
    controller_starts: Callable[[dict], dict]
    container_fmu: Path
    ssp: Path
    ssd_copy: str  # the readable copy of the SSD written next to the SSP archive
    controller_fmu: Path = field(default=CONTROLLER_FMU)
    # what the controllers command (COMMAND_PORTS): forces, or control currents for the plant's
    # current-driven actuator
    command: str = "force"
    # a plant Boolean input driven by the drive controller's controller.powered (None: none)
    power: str | None = None

    @property
    def controllers(self) -> list[str]:
        return [p.controller for p in self.planes]

    @property
    def components(self) -> dict[str, Path]:
        """Component name -> FMU archive, the plant first."""
        return {self.plant: self.plant_fmu, **{c: self.controller_fmu for c in self.controllers}}

    def links(self) -> list[tuple[str, str, str, str]]:
        """(from component, from port, to component, to port): every plane's sensors, then every
        plane's forces, then the drive speed."""
        sense = [(self.plant, out, p.controller, f"sensor.{axis}")
                 for p in self.planes for out, axis in zip(p.sensors, "xy")]
        push = [(p.controller, port, self.plant, into)
                for p in self.planes for into, port in zip(p.forces, COMMAND_PORTS[self.command])]
        power = [] if self.power is None else [(self.drive, "controller.powered", self.plant,
                                                self.power)]
        return sense + push + [(self.drive, "drive.Omega", self.plant, "drive.Omega")] + power


PLANAR = Loop(
    name="RotorWithController",
    description="RotorAuxBearing levitated by AmbController (internal AMB off, gravity on): "
                "lift-off, centring, speed ramp, power loss at tFail, touchdown",
    plant="RotorAuxBearing",
    plant_fmu=ROTOR_FMU,
    planes=(Plane("AmbController", ("rotor.x", "rotor.y"), ("amb.Fx", "amb.Fy")),),
    drive="AmbController",
    recorded=tuple(RECORDED),
    plant_starts=lambda defaults, **overrides: rotor_start_values(defaults, **overrides),
    controller_starts=lambda defaults: {},
    container_fmu=CONTAINER_FMU,
    ssp=SSP,
    ssd_copy="SystemStructure.ssd",
)
assert PLANAR.links() == LINKS


# ---- the current-driven planar loop (docs/closed-loop.md, "The current-driven loop")

# amb.actuator = currents (RotorAuxBearing's enumeration AmbActuator).
CURRENTS_ACTUATOR = 2
# Also recorded by the current-driven loop: the actuator's control currents and its limit flag.
CURRENT_RECORDED = ("amb.currentX", "amb.currentY", "amb.saturated")


def current_start_values(rotor_defaults: dict[str, float], **overrides) -> dict[str, float]:
    """Start values of the current-driven loop on RotorAuxBearing: the planar loop's (gravity,
    at rest on the bearing) with the actuator in currents mode and on (amb.active = true: in
    currents mode amb.active switches the actuator's force, and amb.k, amb.d are not used).
    amb.active is driven by the controller's controller.powered, so the whole AMB, its bias
    current too, loses power at tFail."""
    values = {"amb.active": True, "amb.actuator": CURRENTS_ACTUATOR}
    values.update(overrides)
    return rotor_start_values(rotor_defaults, **values)


PLANAR_CURRENT = Loop(
    name="RotorWithCurrentController",
    description="RotorAuxBearing with its current-driven AMB (amb.actuator = currents) levitated "
                "by AmbController's current commands (controller.command = current, gravity on): "
                "lift-off, centring, speed ramp, power loss of the AMB at tFail, touchdown",
    plant="RotorAuxBearing",
    plant_fmu=ROTOR_FMU,
    planes=(Plane("AmbController", ("rotor.x", "rotor.y"), ("amb.ix", "amb.iy")),),
    drive="AmbController",
    recorded=tuple(RECORDED) + CURRENT_RECORDED,
    plant_starts=current_start_values,
    controller_starts=lambda defaults: {"controller.command": COMMAND_CODES["current"]},
    container_fmu=CLOSED_LOOP_OUT / "RotorWithCurrentController.fmu",
    ssp=SSP_OUT / "RotorWithCurrentController.ssp",
    ssd_copy="RotorWithCurrentController.ssd",
    command="current",
    power="amb.active",
)


# ---- the two-plane loop (docs/closed-loop.md, "Two planes")

TWO_PLANES_FMU = OUT / "RotorTwoBearings.fmu"

# Each plane's controller gets this share of the planar controller's gains and force limit:
# with kp/2, kd/2, ki/2 per AMB the cylindrical mode (both planes in phase) has the planar loop's
# 857 rad/s and damping ratio 0.35, as the two-plane rotor's passive AMBs (each k/2, d/2:
# docs/two-planes.md section 4) have the planar AMB's; the conical mode, the same gains acting
# on the tilt through the lever z_A = -z_B, is stiffer and better damped (docs/closed-loop.md).
PLANE_SHARE = 0.5
SHARED_GAINS = ("kp", "kd", "ki", "Fmax")


def plane_controller_values(controller_defaults: dict[str, float]) -> dict[str, float]:
    """The start values every plane's AmbController gets: PLANE_SHARE of the gains and Fmax."""
    return {name: PLANE_SHARE * controller_defaults[name] for name in SHARED_GAINS}


def resting_on_two_bearings(rotor: dict[str, float]) -> dict[str, float]:
    """The state of the two-plane rotor at rest on both auxiliary bearings under its weight
    (gravity at the mass centre, z = 0): the weight splits between the bearing stations z_A < 0 <
    z_B by the lever rule, each bearing's static penetration follows from its share, and the
    axis through the two contact points gives rotor.x, rotor.y, rotor.betaX, rotor.betaY
    (u(z) = (x + z betaY, y - z betaX), docs/two-planes.md section 1)."""
    weight = rotor["rotor.m"] * GRAVITY
    z = [rotor["bearingA.z"], rotor["bearingB.z"]]
    span = z[1] - z[0]
    loads = [weight * z[1] / span, weight * -z[0] / span]
    points = []
    for name, load in zip(("bearingA", "bearingB"), loads):
        depth = static_penetration(load, rotor["contact.law"], rotor[f"{name}.kH"],
                                   rotor[f"{name}.kc"])
        points.append((rotor[f"{name}.xs"], rotor[f"{name}.ys"] - rotor[f"{name}.clearance"] - depth))
    beta_y = (points[1][0] - points[0][0]) / span
    beta_x = (points[0][1] - points[1][1]) / span
    return {"rotor.x": points[0][0] - z[0] * beta_y, "rotor.y": points[0][1] + z[0] * beta_x,
            "rotor.betaX": beta_x, "rotor.betaY": beta_y}


def two_plane_start_values(rotor_defaults: dict[str, float], **overrides) -> dict[str, float]:
    """Start values the two-plane system sets on RotorTwoBearings: both internal AMBs off (the
    controllers replace them), gravity on, at rest on both bearings, no motion."""
    values = {"ambA.active": False, "ambB.active": False, "gravity": GRAVITY,
              "rotor.vx": 0.0, "rotor.vy": 0.0, "rotor.wX": 0.0, "rotor.wY": 0.0}
    values.update(overrides)
    merged = dict(rotor_defaults, **values)
    for name, value in resting_on_two_bearings(merged).items():
        values.setdefault(name, value)
    return values


# Recorded by every variant of the two-plane loop.
TWO_PLANES_RECORDED = (
    "rotor.x", "rotor.y", "rotor.betaX", "rotor.betaY",
    "ambA.x", "ambA.y", "ambB.x", "ambB.y",
    "bearingA.x", "bearingA.y", "bearingA.N", "bearingA.Nmax", "bearingA.penetration",
    "bearingB.x", "bearingB.y", "bearingB.N", "bearingB.Nmax", "bearingB.penetration",
    "bearingA.count", "bearingB.count", "bearingA.active", "bearingB.active",
)

# ControllerA drives the speed: a plant input takes one source, and both controllers run the
# same ramp from the same parameters, so either gives the same command; A by convention. What
# must be common to both is tFail (the joint power failure) and the ramp: the system sets them
# on neither, so both keep the controller's defaults (or the same override, run_loop's
# `controller`).
TWO_PLANES = Loop(
    name="RotorTwoBearingsWithControllers",
    description="RotorTwoBearings levitated by one AmbController per AMB plane (internal AMBs off, "
                "gravity on): lift-off from both bearings, centring, speed ramp, joint power loss "
                "at tFail, touchdown in both bearings",
    plant="RotorTwoBearings",
    plant_fmu=TWO_PLANES_FMU,
    planes=(Plane("ControllerA", ("ambA.x", "ambA.y"), ("ambA.Fx", "ambA.Fy")),
            Plane("ControllerB", ("ambB.x", "ambB.y"), ("ambB.Fx", "ambB.Fy"))),
    drive="ControllerA",
    recorded=TWO_PLANES_RECORDED,
    plant_starts=two_plane_start_values,
    controller_starts=plane_controller_values,
    container_fmu=CLOSED_LOOP_OUT / "RotorTwoBearingsWithControllers.fmu",
    ssp=SSP_OUT / "RotorTwoBearingsWithControllers.ssp",
    ssd_copy="RotorTwoBearingsWithControllers.ssd",
)

SYSTEMS = {"planar": PLANAR, "current": PLANAR_CURRENT, "two-planes": TWO_PLANES}
