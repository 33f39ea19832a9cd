"""AMB failure: amb.active switched to false at t = 0.05 s through an input table with a step,
gravity on. The rotor drops into the auxiliary bearing (contact.count rises) and comes to rest
on it (Ω = 0) or climbs the race against friction (Ω > 0)."""

import math

import numpy as np
import pytest

from rotor_tools.fmi import input_table
from rotor_tools.fmpy_log import simulate
from rotor_tools.nominal import KC, KH, M

G = 9.81
T_FAIL = 0.05
MB, K2 = 0.069, 1.0e7  # bearing.m, bearing.k defaults (docs/model.md section 3)


def _drop(fmu_dir, md, stop, omega, start_values, extra_inputs=None, h=1e-4):
    extra_inputs = extra_inputs or {}
    names = ["amb.active", "drive.Omega"] + list(extra_inputs)
    rows = [(t, active, omega, *extra_inputs.values())
            for t, active in ((0.0, True), (T_FAIL, True), (T_FAIL, False), (stop, False))]
    table = input_table(rows, names, {"amb.active": np.bool_})
    return simulate(fmu_dir, model_description=md, validate=False, stop_time=stop,
                    output_interval=h, relative_tolerance=1e-8, input=table,
                    start_values=start_values,
                    output=["rotor.x", "rotor.y", "rotor.vx", "rotor.vy", "contact.penetration",
                            "contact.N", "contact.Fx", "contact.Fy", "contact.count",
                            "contact.active", "bearing.y", "amb.forceY"])


def _impulse_balance(res, window, axis, weight):
    """With the AMB off and e = 0 (or Ω = 0) only contact and gravity act: over a window,
    mean(F_c) = m Δv / T + (0, m g) exactly (sampled mean of a continuous force, h = 1e-4 s)."""
    t = res["time"]
    w = (t >= window[0]) & (t <= window[1])
    tw = t[w]
    v = res[f"rotor.v{axis}"][w]
    force = res[f"contact.F{axis}"][w]
    mean_force = np.trapezoid(force, tw) / (tw[-1] - tw[0])
    return mean_force - (M * (v[-1] - v[0]) / (tw[-1] - tw[0]) + weight)


@pytest.mark.parametrize("law, mount, stop, expected, how", [
    # Hertz: N = kH δ^{3/2} at rest -> δ = (m g / kH)^{2/3}; Hunt-Crossley damping settles it
    pytest.param(2, 1, 0.6, (M * G / KH) ** (2 / 3), "gravity"),
    # the same load as the external AMB force amb.Fy = -m g (applied also with the AMB off)
    pytest.param(2, 1, 0.6, (M * G / KH) ** (2 / 3), "amb.Fy"),
    # linear: δ = m g / kc; the linear law has no damping, so the compliant mount's d2 settles it
    pytest.param(1, 2, 1.0, M * G / KC, "gravity"),
])
def test_drop_comes_to_rest_at_static_penetration(fmu_dir, model_description, law, mount, stop,
                                                  expected, how):
    """e = 0 (or Ω = 0), Ω = 0: after the drop and the bounces the rotor rests at the bottom with
    the static penetration. Tolerance 1e-3 relative over the last 50 ms (measured: 1.4e-7 Hertz
    at 0.6 s, 1.3e-5 linear with compliant mount at 1.0 s). x stays exactly 0 (no tangential
    slip, so no friction). Compliant mount: the bearing sags by (m + mb) g / k2 (1e-3)."""
    start = {}
    extra = {}
    if how == "gravity":
        start.update({"gravity": G, "rotor.e": 0.0, "contact.law": law, "bearing.mount": mount})
    else:
        extra["amb.Fy"] = -M * G
    res = _drop(fmu_dir, model_description, stop, 0.0, start, extra)
    t = res["time"]
    assert res["contact.count"][t <= T_FAIL].max() == 0
    assert res["contact.count"][-1] >= 3  # it bounces
    tail = t >= stop - 0.05
    pen = res["contact.penetration"][tail]
    assert np.all(res["contact.active"][tail] == 1)
    assert np.max(np.abs(pen / expected - 1)) <= 1e-3, (pen.min() / expected, pen.max() / expected)
    assert np.max(np.abs(res["rotor.x"])) == 0.0
    assert res["contact.N"][-1] == pytest.approx(M * G, rel=1e-3)
    if mount == 2:
        assert res["bearing.y"][-1] == pytest.approx(-(M + MB) * G / K2, rel=1e-3)
    assert abs(_impulse_balance(res, (0.1, stop), "y", M * G)) <= 1e-3 * M * G


def test_linear_drop_on_fixed_mount_keeps_bouncing(fmu_dir, model_description):
    """The linear law kc δ dissipates nothing and the dropped rotor has no other damping: it
    keeps bouncing (no rest state to compare with m g / kc), but the impulse balance
    mean(F_y) = m g + m Δv_y / T holds over any window (1e-3 m g)."""
    start = {"gravity": G, "rotor.e": 0.0, "contact.law": 1}
    res = _drop(fmu_dir, model_description, 0.6, 0.0, start)
    tail = res["time"] >= 0.55
    assert res["contact.count"][-1] >= 10
    assert res["contact.active"][tail].min() == 0 and res["contact.active"][tail].max() == 1
    assert abs(_impulse_balance(res, (0.1, 0.6), "y", M * G)) <= 1e-3 * M * G


def test_friction_pushes_the_spinning_rotor_up_the_race(fmu_dir, model_description):
    """Ω = 857 rad/s, e = 0, μ = 0.1. Slipping contact (v_s ≈ RΩ = 8.3 m/s > 0): F_f = -μN t;
    at the bottom n = (0,-1), t = (1,0), so friction points to -x and the rest angle from the
    bottom is atan(μ) = 0.0997 rad on the side x < 0 (N n + μ N t vertical).

    Once the AMB is off the swing about that angle is undamped (friction at constant slip
    direction does no net work over a swing), with amplitude -0.24..+0.46 rad from the drop;
    the mean over 0.3-1.0 s (~25 swings of 2π√(c/g) = 35 ms) is 0.1086 rad, the same in both
    halves of the window to 0.3 %. The large swing is not harmonic (the centripetal part of N
    adds μ φ'² to φ''), which biases the mean towards larger angles: measured +9 %. Tolerance
    15 % on the angle (a wrong friction sign gives -0.1, a missing friction 0), 2 % between
    window halves, and the exact impulse balance in x and y (1e-3 m g)."""
    mu = 0.1
    start = {"gravity": G, "rotor.e": 0.0, "contact.mu": mu}
    res = _drop(fmu_dir, model_description, 1.0, 857.0, start)
    t = res["time"]
    assert res["contact.count"][-1] >= 3
    angle = np.arctan2(-res["rotor.x"], -res["rotor.y"])  # from the bottom, > 0 towards -x
    w1 = (t >= 0.3) & (t < 0.65)
    w2 = (t >= 0.65)
    mean = angle[t >= 0.3].mean()
    assert mean == pytest.approx(math.atan(mu), rel=0.15), mean
    assert angle[w1].mean() == pytest.approx(angle[w2].mean(), rel=2e-2)
    assert res["rotor.x"][t >= 0.3].mean() < 0
    assert abs(_impulse_balance(res, (0.3, 1.0), "x", 0.0)) <= 1e-3 * M * G
    assert abs(_impulse_balance(res, (0.3, 1.0), "y", M * G)) <= 1e-3 * M * G
