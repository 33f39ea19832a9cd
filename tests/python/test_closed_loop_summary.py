"""The closed-loop demo's summary and comparison (rotor_tools.closed_loop.metrics.summary,
run.print_summaries/compare, master.tool_messages) on a synthetic trajectory whose figures are
known by construction: no FMU is run."""

import math

import numpy as np
import pytest

from rotor_tools.closed_loop import master, metrics, run

C = 3e-4
H = 1e-3
CTRL = {"tFail": 0.6, "ramp.tStart": 0.1}
FIELDS = ("rotor.x", "rotor.y", "contact.active", "contact.count", "contact.N", "contact.Nmax",
          "whirl.ratio", "whirl.backward")


def synthetic(shift=0.0):
    """Rests in contact until 5 ms, decays to the centre (|r| = 1.02 c exp(-t / 10 ms), inside
    0.01 c from 47 ms), orbits at 0.1 c on the ramp, and after tFail = 0.6 s touches down at
    0.61 s: contacts over [0.61, 0.63) and [0.70, 0.72), backward whirl over [0.615, 0.62),
    peak force 1200 N. shift: an offset of x after tFail (a second, 'chaotic' variant)."""
    t = np.round(np.arange(0, 1.0 + H / 2, H), 9)
    radius = np.where(t < 0.1, 1.02 * np.exp(-t / 0.01), 0.1)
    x = np.where(t < 0.1, 0.0, 0.1 * np.cos(100 * t)) * C
    y = np.where(t < 0.1, -radius, 0.1 * np.sin(100 * t)) * C
    x = x + np.where(t >= 0.6, shift * C, 0.0)
    active = ((t < 0.005) | ((t >= 0.61) & (t < 0.63)) | ((t >= 0.70) & (t < 0.72))).astype(float)
    onsets = (t >= 0.61).astype(float) + (t >= 0.70).astype(float)
    n = np.where(active > 0, 500.0, 0.0)
    nmax = np.where(t >= 0.62, 1200.0, 33.0)
    backward = ((t >= 0.615) & (t < 0.62)).astype(float)
    ratio = np.where(backward > 0, -0.2, np.where(active > 0, 0.3, 0.0))
    columns = [t, x, y, active, onsets, n, nmax, ratio, backward]
    return np.rec.fromarrays(columns, dtype=[("time", float)] + [(f, float) for f in FIELDS])


def test_summary_of_a_synthetic_run():
    s = metrics.summary(synthetic(), CTRL, C)
    assert s.lift_off_time == pytest.approx(0.005)
    assert s.centred_time == pytest.approx(0.047)  # first sample with 1.02 exp(-t/0.01) <= 0.01
    assert s.ramp_max_radius == pytest.approx(0.1)
    assert s.touchdown_time == pytest.approx(0.61) and s.touchdown_delay == pytest.approx(0.01)
    assert s.peak_force == 1200.0
    assert s.impacts_after_fail == 2
    assert s.contact_fraction_after_fail == pytest.approx(40 / 401)  # 40 of the 401 samples
    assert s.backward_whirl and s.backward_fraction == pytest.approx(5 / 40)
    assert s.min_whirl_ratio == pytest.approx(-0.2)


def test_summary_without_centring_touchdown_or_backward_whirl():
    r = synthetic()
    r["rotor.y"][r["time"] < 0.1] = -0.5 * C  # never within 0.01 c before the ramp
    r["contact.active"][r["time"] >= 0.6] = 0.0
    r["contact.count"][:] = 0.0
    r["whirl.backward"][:] = 0.0
    s = metrics.summary(r, CTRL, C)
    assert math.isnan(s.centred_time) and math.isnan(s.touchdown_time)
    assert s.impacts_after_fail == 0 and s.contact_fraction_after_fail == 0.0
    assert not s.backward_whirl and s.backward_fraction == 0.0


def test_printed_summary_and_comparison(capsys):
    a, b = synthetic(), synthetic(shift=0.5)
    sums = run.print_summaries([("python loop (jacobi)", a), ("FMU container (jacobi)", b)], CTRL, C)
    assert set(sums) == {"python loop (jacobi)", "FMU container (jacobi)"}
    run.compare("python loop (jacobi)", a, "FMU container (jacobi)", b, True, H, CTRL, C)
    out = capsys.readouterr().out
    for line in ("lift-off", "5.00 ms", "centred (|r| <= 0.01 c) from", "47.00 ms",
                 "0.6100 s (10.0 ms after tFail)", "1200 N", "yes (12 % of the contact time)", "-0.20"):
        assert line in out, line
    # Identical before tFail (the 0.5 c offset is after it): within the same-scheme tolerance.
    assert "[0, tFail): 0.00e+00 c (tolerance 1e-05 c: within)" in out


def test_different_schemes_are_compared_on_the_lift_off_and_at_the_ramp_start(capsys):
    a, b = synthetic(), synthetic()
    b["rotor.x"][b["time"] < 0.05] += 0.2 * C
    run.compare("python loop (gauss-seidel)", a, "FMU container (jacobi)", b, False, 5e-5, CTRL, C)
    out = capsys.readouterr().out
    assert "[0, 0.1 s): 2.00e-01 c (tolerance 0.3 c: within)" in out
    assert "at the ramp start (0.1 s): 0.00e+00 c (tolerance 0.01 c: within)" in out
    run.compare("python loop (gauss-seidel)", a, "FMU container (jacobi)", b, False, 2.5e-5, CTRL, C)
    assert "(tolerance 0.15 c: EXCEEDED)" in capsys.readouterr().out


def test_tool_messages_are_explained_once_and_others_shown_as_they_are():
    records = [(1, "", "FMUContainer 'V2.0'"), (3, "", "Solver configure...."), (0, "", "hello"),
               (3, "", "Solver configure....")]
    lines = master.tool_messages(records)
    assert len(lines) == 3
    assert lines[0].startswith("\"[WARNING] FMUContainer 'V2.0'\": ")
    assert lines[1].startswith('"[ERROR] Solver configure....": ') and "not a failure" in lines[1]
    assert lines[2] == "[OK] hello"
