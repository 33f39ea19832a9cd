"""Communication-step study of the closed loop (docs/communication-step.md).

For each master scheme - "gauss-seidel" (the Python loop: the force of [t_k, t_k+h] from the
position at t_k) and "jacobi" (the FMU container's parallel scheduling: the force from the
position one step older; the Python emulation agrees with the container to 1e-9 m) -
  1. the largest stable communication step for the default gains, by bisection;
  2. the levitation and touchdown figures for a list of steps.
Stability criterion of a run (default system, to 0.55 s: lift-off, centring, speed ramp, before
tFail): after lift-off the rotor never touches the bearing again before tFail, and
max |r|/c over [0.08 s, ramp.tStart] < 0.01. The linear discrete-time prediction (spectral
radius of the sampled loop of a free mass, no unbalance) is printed next to it.

Usage: python -m rotor_tools.closed_loop.study [--quick]   (prints Markdown tables;
       also scripts/closed_loop_study.py)"""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..fmi import model_defaults
from ..paths import CONTROLLER_FMU, ROTOR_FMU, require
from .linear import Law, hold, sampled_loop
from .master import run_python_loop
from .metrics import figures


def stable(h: float, scheme: str, ctrl: dict, c: float, t_stop=0.55) -> bool:
    """The stability criterion above, on a nonlinear run of the Python loop."""
    try:
        r = run_python_loop(h, t_stop, scheme=scheme)
    except Exception:  # a Discard of the rotor (e.g. Zeno) counts as unstable
        return False
    f = figures(r, dict(ctrl, tFail=t_stop + 1.0), c, t_centred=0.08)
    radius = np.hypot(r["rotor.x"], r["rotor.y"]) / c
    finite = bool(np.all(np.isfinite(radius)))
    return finite and f.contacts_before_fail == 0 and f.centred_radius < 0.01


def bisect(scheme: str, ctrl: dict, c: float, lo: float, hi: float, rel=0.02) -> tuple[float, float]:
    """(largest stable, smallest unstable) step, geometric bisection to a ratio 1 + rel."""
    assert stable(lo, scheme, ctrl, c), f"{scheme}: h = {lo} should be stable"
    assert not stable(hi, scheme, ctrl, c), f"{scheme}: h = {hi} should be unstable"
    while hi / lo > 1 + rel:
        mid = math.sqrt(lo * hi)
        if stable(mid, scheme, ctrl, c):
            lo = mid
        else:
            hi = mid
    return lo, hi


def linear_spectral_radius(p: dict, m: float, h: float, scheme: str) -> float:
    """Spectral radius of the sampled loop: free mass m, force held over each step, the law of
    models/amb_controller/src/pid.rs (no saturation), one axis (linear.sampled_loop)."""
    a = np.array([[0.0, 1.0], [0.0, 0.0]], dtype=complex)
    b = np.array([[0.0], [1.0 / m]], dtype=complex)
    ad, bd = hold(a, b, h)
    loop = sampled_loop(ad, bd, np.array([[1.0, 0.0]], dtype=complex), [Law.of(p)], h, scheme)
    return float(max(abs(np.linalg.eigvals(loop))))


def linear_limit(p, m, scheme, lo=1e-6, hi=2e-3):
    """The largest step of spectral radius < 1: a log grid, then bisection."""
    grid = np.geomspace(lo, hi, 300)
    prev = grid[0]
    for h in grid:
        if linear_spectral_radius(p, m, h, scheme) >= 1.0:
            hi = h
            break
        prev = h
    lo = prev
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if linear_spectral_radius(p, m, mid, scheme) < 1.0:
            lo = mid
        else:
            hi = mid
    return lo


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="bisection only, coarser (10 %)")
    args = ap.parse_args(argv)
    require(ROTOR_FMU, CONTROLLER_FMU)
    ctrl = model_defaults(CONTROLLER_FMU)
    rotor = model_defaults(ROTOR_FMU)
    c, m = rotor["clearance"], rotor["rotor.m"]
    print(f"Default gains: kp = {ctrl['kp']:g} N/m, kd = {ctrl['kd']:g} N s/m, "
          f"ki = {ctrl['ki']:g} N/(m s), Tf = {ctrl['Tf']:g} s, Fmax = {ctrl['Fmax']:g} N\n")
    print("| master scheme | largest stable step (bisection, nonlinear run) | first unstable step | linear prediction |")
    print("|---|---|---|---|")
    rel = 0.1 if args.quick else 0.02
    for scheme, lo, hi in [("gauss-seidel", 1e-4, 2e-3), ("jacobi", 5e-5, 4e-4)]:
        s_lo, s_hi = bisect(scheme, ctrl, c, lo, hi, rel)
        lin = linear_limit(ctrl, m, scheme)
        print(f"| {scheme} | {s_lo:.3e} s | {s_hi:.3e} s | {lin:.3e} s |", flush=True)
    if args.quick:
        return
    print("\n| scheme | step (s) | max r/c, centred | max r/c, speed ramp | contacts before tFail | "
          "first touchdown (s) | contacts after tFail | peak N after tFail (N) | lowest whirl ratio in contact |")
    print("|---|---|---|---|---|---|---|---|---|")
    for scheme in ("gauss-seidel", "jacobi"):
        for h in (1e-5, 2.5e-5, 5e-5, 1e-4, 1.5e-4, 2.5e-4):
            try:
                r = run_python_loop(h, 0.8, scheme=scheme)
                f = figures(r, ctrl, c, t_centred=0.08)
                row = (f"{f.centred_radius:.2e} | {f.spin_max_radius:.3f} | {f.contacts_before_fail} | "
                       f"{f.touchdown_time:.4f} | {f.contacts_after_fail} | {f.nmax_after_fail:.0f} | "
                       f"{f.min_whirl_ratio_after_fail:.3f}")
            except Exception as e:  # noqa: BLE001
                row = f"failed: {str(e)[:60]} | | | | | |"
            print(f"| {scheme} | {h:g} | {row} |", flush=True)


if __name__ == "__main__":
    main()
