"""The rotating race with stick-slip friction through both FMU interfaces (docs/model.md 8.1,
8.2, row 18): Co-Simulation and fmpy's Model Exchange with CVode run the race spin-up of row 18
and agree on it.

Case (row 18): drive.Omega = 857 rad/s, amb.active = false, gravity = 9.81, rotor.e = 0,
race.motion = rotating, contact.frictionModel = stickSlip, the rotor lying on the race at the
lean atan(mu) where N and mu N carry its weight (N = m g / sqrt(1 + mu^2), delta = (N/kH)^(2/3)).
While it slips, J w_r' = A - b w_r with A = mu N R_r - T_c, so R_r w_r = R Omega at
t* = -(J/b) ln(1 - b w*/A), w* = R Omega / R_r; then the contact sticks and the friction heat
stops. The Rust test tests/model_race.rs::row_18_race_spin_up_then_stick checks the physics to
1e-3 (t*) and 1e-9 (w_r at the stick); here the FMU must give the same through its interfaces:
- Co-Simulation (rtol 1e-10): the logged stick time equals t* to 1e-3 relative (the drag's sgn
  ramp shifts it by ~1e-4); exactly one stick event and no slip or reversal after it; sticking,
  slip speed ~0, friction heat constant after the stick; before it, the drive's work through
  the friction, mu N R Omega t, equals the friction heat + 1/2 J w_r^2 + the drag's heat to 1e-6.
- Model Exchange (CVode rtol 1e-9, root finding on the stick-slip indicators z3 = d v_s and
  z4 = mu N - |f*|): the same single stick event at the Co-Simulation time to 1e-6 s, race.omega
  and energy.friction to 1e-6 relative, and no chattering (fmpy's result has one row per output
  point plus two per event: the row count bounds the number of events).
"""

import math

import numpy as np
import pytest

from rotor_tools.fmpy_log import LogCapture, simulate
from rotor_tools.nominal import C, KH, M, R

MU = 0.015  # contact.mu default
G = 9.81
OMEGA = 857.0
J, B, TC = 2.0e-6, 1.0e-7, 5.0e-4  # race.J, race.dragViscous, race.dragCoulomb defaults
RR = R + C  # race contact radius R_r
NORMAL = M * G / math.sqrt(1.0 + MU * MU)
A = MU * NORMAL * RR - TC
W_STAR = R * OMEGA / RR
T_STAR = -(J / B) * math.log(1.0 - B * W_STAR / A)
STOP = round(T_STAR + 0.05, 3)
OUTPUT_INTERVAL = 1e-3


def _start():
    delta = (NORMAL / KH) ** (2.0 / 3.0)
    r = C + delta
    s = math.sqrt(1.0 + MU * MU)
    return {"rotor.x": -r * MU / s, "rotor.y": -r / s, "rotor.e": 0.0, "gravity": G,
            "amb.active": False, "drive.Omega": OMEGA, "race.motion": 2,
            "contact.frictionModel": 2}


OUTPUTS = ["race.omega", "contact.slip", "contact.sticking", "energy.friction",
           "energy.raceDrag", "contact.active", "rotor.x", "rotor.y"]


def _run(fmu_dir, md, fmi_type, rtol):
    capture = LogCapture()
    kwargs = {"solver": "CVode"} if fmi_type == "ModelExchange" else {}
    res = simulate(fmu_dir, capture, model_description=md, fmi_type=fmi_type, validate=True,
                   start_time=0.0, stop_time=STOP, output_interval=OUTPUT_INTERVAL,
                   relative_tolerance=rtol, start_values=_start(), output=OUTPUTS, **kwargs)
    assert res["time"][-1] == pytest.approx(STOP, abs=1e-12)
    return res, capture.events()


@pytest.fixture(scope="module")
def runs(fmu_dir, model_description):
    return {"cs": _run(fmu_dir, model_description, "CoSimulation", 1e-10),
            "me": _run(fmu_dir, model_description, "ModelExchange", 1e-9)}


def _stick_events(events):
    return [t for kind, t in events if kind in ("stick", "slip", "slip reversed")]


def test_co_simulation_spins_the_race_up_to_rolling_at_t_star(runs):
    res, events = runs["cs"]
    tangential = _stick_events(events)
    assert [k for k, _ in events if k != "onset"] == ["stick"], events
    assert tangential[0] == pytest.approx(T_STAR, rel=1e-3)
    after = res["time"] > tangential[0] + OUTPUT_INTERVAL
    before = res["time"] < tangential[0] - OUTPUT_INTERVAL
    assert np.all(res["contact.sticking"][after]) and not np.any(res["contact.sticking"][before])
    assert np.all(res["contact.active"])
    assert np.max(np.abs(res["contact.slip"][after])) < 1e-9 * R * OMEGA
    # While it slips the rotor rests, so the drive does work mu N R Omega t through the
    # friction: it becomes friction heat, the race's kinetic energy and the drag's heat.
    heat = res["energy.friction"]
    t = res["time"][before]
    balance = heat[before] + 0.5 * J * res["race.omega"][before] ** 2 + res["energy.raceDrag"][before]
    np.testing.assert_allclose(balance, MU * NORMAL * R * OMEGA * t, rtol=1e-6, atol=1e-9)
    # then the friction heat stops, exactly
    assert np.all(heat[after] == heat[after][0])
    # rolling: the race turns at w* (within the rotor's swing, |v_t| / R_r < 1e-4 w*)
    assert res["race.omega"][-1] == pytest.approx(W_STAR, rel=1e-4)
    assert res["energy.raceDrag"][-1] > 0.0


def test_model_exchange_agrees_with_co_simulation(runs):
    cs, cs_events = runs["cs"]
    me, me_events = runs["me"]
    assert [k for k, _ in me_events] == [k for k, _ in cs_events], me_events
    worst = max(abs(a - b) for a, b in zip(_stick_events(me_events), _stick_events(cs_events)))
    assert worst < 1e-6, f"stick times differ by {worst:.3e} s"
    for name in ("race.omega", "energy.friction", "energy.raceDrag"):
        on_grid = np.interp(cs["time"], me["time"], me[name])
        scale = np.max(np.abs(cs[name]))
        deviation = np.max(np.abs(on_grid - cs[name])) / scale
        assert deviation < 1e-6, f"{name}: {deviation:.3e} of {scale:.3e}"
    assert np.array_equal(np.interp(cs["time"], me["time"], me["contact.sticking"]) > 0.5,
                          cs["contact.sticking"].astype(bool))


def test_model_exchange_does_not_chatter(runs):
    me, me_events = runs["me"]
    points = round(STOP / OUTPUT_INTERVAL) + 1
    assert len(me["time"]) <= points + 2 * 10, f"{len(me['time'])} rows for {points} points"
    assert len(me_events) <= 3, me_events
