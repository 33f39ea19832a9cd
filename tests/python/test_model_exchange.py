"""Model Exchange in the same archive: fmpy's ModelExchange simulation with its CVode solver
(BDF, absolute tolerances = nominals x rtol, root finding on the event indicators, CVodeReInit
after each event) reproduces the Co-Simulation trajectory and the contact onset times.

Default parameters, drive.Omega = 857 rad/s, start x = 0.9 c, 0.05 s: twelve impacts.
Reference: Co-Simulation at rtol 1e-10 (its events are located to ~1e-12 s, test_event_location).
Model Exchange: CVode at rtol 1e-9. Measured differences (this FMU, fmpy 0.3.32): onset times
3.3e-9 s, states 1.4e-6 of their scale (c, c omega_n), energy.friction 9e-8 relative; at rtol
1e-8 they are 8.7e-9 s and 1.0e-5, at 1e-10 1.1e-9 s and 2.3e-7: the error is CVode's global
error, ~1000 rtol after a dozen impacts. Bounds: about 5-10 times the measured values."""

import numpy as np
import pytest

from rotor_tools.fmpy_log import LogCapture, simulate
from rotor_tools.nominal import C, OMEGA_N

STOP = 0.05
START = {"rotor.x": 0.9 * C}
STATES = ["rotor.x", "rotor.y", "rotor.vx", "rotor.vy", "rotor.theta"]
OUTPUTS = STATES + ["contact.count", "energy.friction", "energy.contactDamping",
                    "contact.penetration", "contact.active", "whirl.ratio", "whirl.backward"]
CS_RTOL = 1e-10
ME_RTOL = 1e-9
ONSET_TOL = 2e-8      # s
STATE_TOL = 1e-5      # of c (positions), c omega_n (velocities), 1 rad (theta)
ENERGY_RTOL = 1e-6


def _run(fmu_dir, md, fmi_type, rtol):
    capture = LogCapture()
    kwargs = {"solver": "CVode"} if fmi_type == "ModelExchange" else {}
    res = simulate(fmu_dir, capture, model_description=md, fmi_type=fmi_type, validate=True,
                   start_time=0.0, stop_time=STOP, output_interval=1e-4,
                   relative_tolerance=rtol, start_values=START, output=OUTPUTS, **kwargs)
    assert res["time"][-1] == pytest.approx(STOP, abs=1e-12)
    onsets = [t for kind, t in capture.events() if kind == "onset"]
    return res, onsets, capture


@pytest.fixture(scope="module")
def runs(fmu_dir, model_description):
    return {"cs": _run(fmu_dir, model_description, "CoSimulation", CS_RTOL),
            "me": _run(fmu_dir, model_description, "ModelExchange", ME_RTOL)}


def test_the_same_contacts_happen(runs):
    cs, cs_onsets, _ = runs["cs"]
    me, me_onsets, _ = runs["me"]
    assert len(cs_onsets) >= 10
    assert int(me["contact.count"][-1]) == int(cs["contact.count"][-1]) == len(cs_onsets)
    assert len(me_onsets) == len(cs_onsets), (me_onsets, cs_onsets)
    worst = max(abs(a - b) for a, b in zip(me_onsets, cs_onsets))
    assert worst < ONSET_TOL, f"onset times differ by {worst:.3e} s"


def test_the_trajectory_agrees(runs):
    cs = runs["cs"][0]
    me = runs["me"][0]
    scale = {"rotor.x": C, "rotor.y": C, "rotor.vx": C * OMEGA_N, "rotor.vy": C * OMEGA_N,
             "rotor.theta": 1.0}
    for name in STATES:
        # fmpy records ME at the output grid and at events: compare on the CS grid
        on_grid = np.interp(cs["time"], me["time"], me[name])
        deviation = np.max(np.abs(on_grid - cs[name])) / scale[name]
        assert deviation < STATE_TOL, f"{name}: {deviation:.3e} of {scale[name]:.3e}"


def test_the_dissipated_energies_agree(runs):
    """The two energies are continuous states in Model Exchange, quadratures in CS."""
    cs = runs["cs"][0]
    me = runs["me"][0]
    for name in ("energy.friction", "energy.contactDamping"):
        assert cs[name][-1] > 0.0, name
        assert me[name][-1] == pytest.approx(cs[name][-1], rel=ENERGY_RTOL), name


def test_contact_events_are_logged_once_each(runs):
    """Raw (mode-independent) event indicators: CVode sees one sign change per event, so the
    log has one onset and one loss per contact, as in Co-Simulation."""
    _, cs_onsets, cs_capture = runs["cs"]
    _, me_onsets, me_capture = runs["me"]
    kinds = [kind for kind, _ in me_capture.events()]
    assert kinds == [kind for kind, _ in cs_capture.events()]
    assert kinds[::2] == ["onset"] * len(me_onsets)
    messages = [m for _, c, m in me_capture.records if c == "logEvents"]
    # first the tolerance in use, logged by fmi2ExitInitializationMode, then the events
    assert messages[0].startswith("fmi2ExitInitializationMode: relative tolerance "), messages[0]
    assert all(m.startswith("fmi2NewDiscreteStates: ") for m in messages[1:]), messages[:3]


def test_no_error_or_warning_messages(runs):
    for key in ("cs", "me"):
        records = runs[key][2].records
        assert not [r for r in records if r[0] != 0], (key, records[:5])


def test_whirl_backward_follows_its_event_indicator(runs):
    """whirl.backward is a Boolean output, so in Model Exchange it keeps the value of the last
    event; its event indicator (the whirl ratio in contact) makes CVode stop where it changes,
    so at every output point it is what the Real outputs imply (in contact and whirl.ratio < 0),
    away from the roots themselves, and it agrees with Co-Simulation."""
    for key in ("me", "cs"):
        res = runs[key][0]
        implied = res["contact.active"] & (res["whirl.ratio"] < 0)
        clear = np.abs(res["whirl.ratio"]) > 1e-6
        assert np.array_equal(res["whirl.backward"][clear], implied[clear]), key


WHIP = {"gravity": 9.81, "rotor.e": 0.0, "contact.mu": 0.3, "contact.frictionModel": 2,
        "amb.active": False, "drive.Omega": 1.5 * OMEGA_N}
WHIP_STEP = 2e-5
WHIP_OUTPUTS = ["whirl.backwardTime", "whirl.backward", "whirl.ratio", "contact.active"]


def test_the_backward_whirl_time_agrees_in_both_interfaces(fmu_dir, model_description):
    """whirl.backwardTime (docs/model.md section 5): the balanced rotor falls onto the fixed
    race at 1.5 omega_n with mu = 0.3, stick-slip, and whips backward. In CS the switches of
    whirl.backward are events of the FMU's integrator, in ME CVode's roots of the whirl
    indicator, after which fmi2NewDiscreteStates switches the flag: both times agree (measured
    3.8e-8 s of 0.0227 s; bound 1e-6 s, CVode's error at rtol 1e-9 over a dozen impacts, as for
    the onsets above). In CS the output-grid measure of whirl.backward (samples x 20 us) equals
    it to one sample per switch (the flag is exact, the grid is not)."""
    runs = {}
    for fmi_type, rtol in (("CoSimulation", CS_RTOL), ("ModelExchange", ME_RTOL)):
        kwargs = {"solver": "CVode"} if fmi_type == "ModelExchange" else {}
        runs[fmi_type] = simulate(fmu_dir, LogCapture(), model_description=model_description,
                                  fmi_type=fmi_type, start_time=0.0, stop_time=0.1,
                                  output_interval=WHIP_STEP, relative_tolerance=rtol,
                                  start_values=WHIP, output=WHIP_OUTPUTS, **kwargs)
    cs, me = runs["CoSimulation"], runs["ModelExchange"]
    time = cs["whirl.backwardTime"][-1]
    assert time > 0.02, time
    assert abs(me["whirl.backwardTime"][-1] - time) < 1e-6
    backward = cs["whirl.backward"].astype(bool)
    switches = int(np.count_nonzero(backward[1:] != backward[:-1]))
    assert switches > 0
    assert abs(np.count_nonzero(backward[1:]) * WHIP_STEP - time) <= WHIP_STEP * switches
    # the time grows at rate 1 exactly while whirl.backward holds, between samples
    growth = np.diff(cs["whirl.backwardTime"])
    steady = backward[1:] & backward[:-1]
    assert np.allclose(growth[steady], WHIP_STEP, rtol=0, atol=1e-12)
    assert np.all(growth[~backward[1:] & ~backward[:-1]] == 0.0)


def test_the_first_stick_and_its_heat_agree_in_both_interfaces(fmu_dir, model_description):
    """touchdown.rollingTime and touchdown.rollingHeat (energy.friction at the first stick,
    docs/model.md section 5): a balanced rotor (e = 0) falls from the centre onto the rotating
    race (stick-slip, 856.87 rad/s), bounces 11 times and rolls from 0.376 s (docs/touchdown.md
    section 3.2: no chaos without unbalance). In CS the stick is an event of the FMU's
    integrator, in ME CVode's root of the slip indicator, and fmi2NewDiscreteStates records the
    heat there from the energy state. Measured: 1.9e-9 s and 5e-9 relative; bounds 1e-7 s and
    1e-7, CVode's error at rtol 1e-9 over a dozen impacts as for the onsets above."""
    start = {"gravity": 9.81, "rotor.e": 0.0, "race.motion": 2, "contact.frictionModel": 2,
             "amb.active": False, "drive.Omega": 856.87}
    outputs = ["touchdown.rolled", "touchdown.rollingTime", "touchdown.rollingHeat",
               "energy.friction"]
    runs = {}
    for fmi_type, rtol in (("CoSimulation", CS_RTOL), ("ModelExchange", ME_RTOL)):
        kwargs = {"solver": "CVode"} if fmi_type == "ModelExchange" else {}
        runs[fmi_type] = simulate(fmu_dir, LogCapture(), model_description=model_description,
                                  fmi_type=fmi_type, start_time=0.0, stop_time=0.5,
                                  output_interval=1e-4, relative_tolerance=rtol,
                                  start_values=start, output=outputs, **kwargs)
    cs, me = runs["CoSimulation"], runs["ModelExchange"]
    assert cs["touchdown.rolled"][-1] and me["touchdown.rolled"][-1]
    t_cs = cs["touchdown.rollingTime"][-1]
    assert 0.3 < t_cs < 0.45, t_cs
    assert abs(me["touchdown.rollingTime"][-1] - t_cs) < 1e-7
    heat = cs["touchdown.rollingHeat"][-1]
    assert 0.0 < heat <= cs["energy.friction"][-1]
    assert me["touchdown.rollingHeat"][-1] == pytest.approx(heat, rel=1e-7)
    # before the stick the heat output is 0; it jumps to energy.friction there and stays
    before = cs["time"] < t_cs - 1e-4
    assert np.all(cs["touchdown.rollingHeat"][before] == 0.0)
    assert np.all(cs["touchdown.rollingHeat"][cs["time"] > t_cs + 1e-4] == heat)
