"""The closed-loop system: the links between the two FMUs, the rotor outputs every variant
records, and the start values the system sets on the rotor."""

from __future__ import annotations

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


def resting_position(rotor: dict[str, float]) -> float:
    """rotor.y of the rotor resting on the bottom of the bearing under its weight: the static
    penetration of the contact law (Hertz m g = kH d^1.5, linear m g = kc d)."""
    weight = rotor["rotor.m"] * GRAVITY
    if int(rotor["contact.law"]) == 2:
        penetration = (weight / rotor["contact.kH"]) ** (2.0 / 3.0)
    else:
        penetration = weight / rotor["contact.kc"]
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
