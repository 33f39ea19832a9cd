"""The closed-loop system: the links between the two FMUs, the rotor outputs every variant
records, and the start values the system sets on the rotor."""

from __future__ import annotations

GRAVITY = 9.81

# The system's communication step and end time: AmbController's default experiment states the
# same (controller/src/interface.rs; tests/python/test_ssp.py checks that they agree), and the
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


def rotor_start_values(rotor_defaults: dict[str, float], **overrides) -> dict[str, float]:
    """Start values the system sets on the rotor (besides its connected inputs)."""
    values = {"amb.active": False, "gravity": GRAVITY}
    values.update(overrides)
    merged = dict(rotor_defaults, **values)
    values.setdefault("rotor.y", resting_position(merged))
    return values
