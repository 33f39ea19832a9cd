"""The rotor's spin as a state (drive.mode = torque, docs/model.md 8.3) through both FMU
interfaces: Co-Simulation and fmpy's Model Exchange with CVode.

Two runs, both with the drive's power lost (drive.torque = 0) and the AMB off, gravity on:
- Row 17 (docs/model.md 8.4): e = 0, the rotor resting on the fixed race at the lean atan(mu)
  (N = m g / sqrt(1 + mu^2), delta = (N/kH)^(2/3)), spinning at 857 rad/s, 0.2 s. It slips, so
  the friction mu N acts at R and the spin runs down at Omega' = -mu N R / Ip. Both interfaces:
  rotor.Omega(t) = 857 + Omega' t to 1e-6 of the spin lost and der(rotor.Omega) = Omega' to
  1e-6 (measured 5e-12 and 5e-14), no event, energy.drive = 0, and energy.balanceResidual
  within 1e-6 of the friction heat (measured 1e-11). The Rust test
  tests/model_spin.rs::row_17_spin_down_on_a_fixed_race checks the physics (1e-3, measured
  8e-12).
- A run-down after a drop: Ip = 1e-5 kg m^2 (so that the friction's torque costs the spin tens
  of rad/s), the rotor falling from the centre, moving sideways at 0.02 m/s, 0.04 s: it hits
  the race five times, bounces and rubs, and loses 26.4 rad/s. Model Exchange (CVode rtol 1e-9)
  against Co-Simulation (rtol 1e-10): the same contact events, onsets to 1e-7 s (measured
  6.7e-9 s), rotor.Omega to 1e-5 of the spin lost (measured 3.5e-7), energy.friction to 1e-5
  (measured 3.7e-8), energy.balanceResidual within 1e-6 of the heat in both (measured 1.3e-9
  and 6.5e-8). The Rust twin,
  src/adapter/me_tests.rs::rk4_through_the_model_exchange_functions_reproduces_a_torque_mode_run_down,
  drives the Model Exchange functions by RK4 and measures 1.8e-8 of the spin lost.
"""

import math

import numpy as np
import pytest

from rotor_tools.fmpy_log import LogCapture, simulate
from rotor_tools.nominal import C, KH, M, R

MU = 0.015  # contact.mu default
G = 9.81
OMEGA0 = 857.0  # rotor.Omega start value
IP = 1e-3  # rotor.Ip default
TORQUE = 2  # drive.mode = torque
NORMAL = M * G / math.sqrt(1.0 + MU * MU)
SPIN_DOWN = -MU * NORMAL * R / IP  # Omega' of row 17, rad/s^2
CS_RTOL = 1e-10
ME_RTOL = 1e-9
OUTPUTS = ["rotor.Omega", "der(rotor.Omega)", "rotor.theta", "rotor.x", "rotor.y",
           "contact.active", "contact.count", "energy.friction", "energy.drive",
           "energy.balanceResidual"]


def _resting():
    delta = (NORMAL / KH) ** (2.0 / 3.0)
    r = C + delta
    s = math.sqrt(1.0 + MU * MU)
    return {"drive.mode": TORQUE, "drive.torque": 0.0, "rotor.x": -r * MU / s,
            "rotor.y": -r / s, "rotor.e": 0.0, "gravity": G, "amb.active": False}


def _dropping():
    return {"drive.mode": TORQUE, "drive.torque": 0.0, "rotor.Ip": 1e-5, "rotor.vx": 0.02,
            "gravity": G, "amb.active": False}


def _run(fmu_dir, md, fmi_type, start, stop):
    capture = LogCapture()
    kwargs = {"solver": "CVode"} if fmi_type == "ModelExchange" else {}
    rtol = ME_RTOL if fmi_type == "ModelExchange" else CS_RTOL
    res = simulate(fmu_dir, capture, model_description=md, fmi_type=fmi_type, validate=True,
                   start_time=0.0, stop_time=stop, output_interval=1e-3,
                   relative_tolerance=rtol, start_values=start, output=OUTPUTS, **kwargs)
    assert res["time"][-1] == pytest.approx(stop, abs=1e-12)
    assert not [r for r in capture.records if r[0] != 0], capture.records[:5]
    return res, capture.events()


@pytest.fixture(scope="module")
def spin_down(fmu_dir, model_description):
    return {kind: _run(fmu_dir, model_description, kind, _resting(), 0.2)
            for kind in ("CoSimulation", "ModelExchange")}


@pytest.fixture(scope="module")
def run_down(fmu_dir, model_description):
    return {kind: _run(fmu_dir, model_description, kind, _dropping(), 0.04)
            for kind in ("CoSimulation", "ModelExchange")}


@pytest.mark.parametrize("kind", ["CoSimulation", "ModelExchange"])
def test_row_17_spin_down_through_both_interfaces(spin_down, kind):
    res, events = spin_down[kind]
    assert events == [], events
    assert np.all(res["contact.active"])
    t = res["time"]
    lost = -SPIN_DOWN * t[-1]
    np.testing.assert_allclose(res["rotor.Omega"], OMEGA0 + SPIN_DOWN * t, rtol=0,
                               atol=1e-6 * lost)
    np.testing.assert_allclose(res["der(rotor.Omega)"], SPIN_DOWN, rtol=1e-6)
    assert np.all(res["energy.drive"] == 0.0)
    heat = res["energy.friction"][-1]
    assert heat > 0.0
    assert abs(res["energy.balanceResidual"][-1]) < 1e-6 * heat


def test_run_down_model_exchange_agrees_with_co_simulation(run_down):
    cs, cs_events = run_down["CoSimulation"]
    me, me_events = run_down["ModelExchange"]
    assert [k for k, _ in me_events] == [k for k, _ in cs_events], (me_events, cs_events)
    onsets = [(a, b) for (k, a), (_, b) in zip(me_events, cs_events) if k == "onset"]
    assert len(onsets) >= 2, cs_events
    worst = max(abs(a - b) for a, b in onsets)
    assert worst < 1e-7, f"onset times differ by {worst:.3e} s"
    lost = OMEGA0 - cs["rotor.Omega"][-1]
    assert lost > 10.0, f"the spin runs down by {lost} rad/s only"
    on_grid = np.interp(cs["time"], me["time"], me["rotor.Omega"])
    deviation = np.max(np.abs(on_grid - cs["rotor.Omega"])) / lost
    assert deviation < 1e-5, f"rotor.Omega: {deviation:.3e} of the spin lost"
    heat = cs["energy.friction"][-1]
    assert me["energy.friction"][-1] == pytest.approx(heat, rel=1e-5)
    for res in (cs, me):
        assert np.all(res["energy.drive"] == 0.0)
        assert np.max(np.abs(res["energy.balanceResidual"])) < 1e-6 * heat
