"""Controller-in-the-loop with plain fmpy: steps out/RotorAuxBearing.fmu (amb.active = false,
gravity 9.81, starting at rest on the bearing) at a fixed communication step and computes the
AmbController law (same parameters as out/AmbController.fmu's defaults) in Python.

Usage: python -m rotor_tools.closed_loop.run [--step 5e-5] [--stop 0.8]
       [--scheme gauss-seidel|jacobi] [--container] [--current]
       (--container: also run out/closed-loop/RotorWithController.fmu, and the Python loop in
        the container's scheme, and compare; --current: also the current-driven loop
        (system.PLANAR_CURRENT), with --container its container
        out/closed-loop/RotorWithCurrentController.fmu; also scripts/closed_loop_python.py)
Writes out/closed-loop/closed-loop-python.csv and out/closed-loop/closed-loop.png; prints, per
variant, lift-off, centring, touchdown after the power loss, peak contact force and backward
whirl (the current-driven loop also its time at the current or slew limit and its largest
control current), and compares the variants: trajectories before tFail, statistics after it."""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ..fmi import model_defaults, save_csv
from ..paths import CLOSED_LOOP_CSV, CLOSED_LOOP_PNG, CONTROLLER_FMU, ROTOR_FMU, SSP, require
from .master import SCHEMES, max_difference, run_container, run_loop, run_python_loop
from .metrics import CENTRED_FRACTION, summary
from .plot import plot_runs
from .system import COMMUNICATION_STEP, PLANAR_CURRENT, STOP_TIME

# Tolerances of the comparison before tFail, in units of c. Same scheme: the same arithmetic,
# only the two masters' time grids differ by round-off. Different schemes: the container's
# controller acts on positions one step older, a difference first order in h
# (docs/communication-step.md: 0.26 c at 5e-5 s over the lift-off), gone once both are centred.
SAME_SCHEME_TOLERANCE = 1e-5
LIFT_OFF_TOLERANCE_PER_STEP = 0.3 / 5e-5
CENTRED_TOLERANCE = 0.01


def _ms(t: float) -> str:
    return "none" if math.isnan(t) else f"{t * 1e3:.2f} ms"


def summary_rows(s, t_fail: float) -> list[tuple[str, str]]:
    """The lines of a run's Summary: (what, value)."""
    touchdown = ("none" if math.isnan(s.touchdown_time)
                 else f"{s.touchdown_time:.4f} s ({s.touchdown_delay * 1e3:.1f} ms after tFail)")
    whirl = f"yes ({100 * s.backward_fraction:.0f} % of the contact time)" if s.backward_whirl else "no"
    return [
        ("lift-off", _ms(s.lift_off_time)),
        (f"centred (|r| <= {CENTRED_FRACTION:g} c) from", _ms(s.centred_time)),
        ("largest orbit on the speed ramp", f"{s.ramp_max_radius:.3f} c"),
        (f"touchdown after the power loss (tFail {t_fail:g} s)", touchdown),
        ("peak contact force", f"{s.peak_force:.0f} N"),
        ("impacts after tFail", f"{s.impacts_after_fail}"),
        ("time in contact after tFail", f"{100 * s.contact_fraction_after_fail:.0f} %"),
        ("backward whirl in contact after tFail", whirl),
        ("lowest whirl ratio in contact after tFail", f"{s.min_whirl_ratio:.2f}"),
        ("time at the current or slew limit (amb.saturated)",
         "-" if math.isnan(s.limit_time) else _ms(s.limit_time)),
        ("largest |amb.currentX|, |amb.currentY|",
         "-" if math.isnan(s.max_current) else f"{s.max_current:.3f} A"),
    ]


def print_summaries(runs, ctrl: dict, c: float) -> dict:
    """Prints the Summary of each (label, run) side by side; returns {label: Summary}."""
    sums = {label: summary(r, ctrl, c) for label, r in runs}
    table = [summary_rows(s, ctrl["tFail"]) for s in sums.values()]
    width = max(len(what) for what, _ in table[0])
    cols = [max(len(label), *(len(v) for _, v in rows)) for label, rows in zip(sums, table)]
    print(f"[closed-loop] summary (c = {c * 1e6:.0f} um; |r| = distance from the bearing centre; "
          "gauss-seidel: each step's force from the position at its start; jacobi: from the "
          "position one step older, as the container's parallel scheduling)")
    lines = [[""] + list(sums)] + [[what] + [rows[i][1] for rows in table]
                                   for i, (what, _) in enumerate(table[0])]
    for line in lines:
        cells = [f"{line[0]:<{width}}"] + [f"{v:<{w}}" for v, w in zip(line[1:], cols)]
        print(("  " + "  ".join(cells)).rstrip())
    return sums


def position_difference(a, b, c: float, t0: float, t1: float) -> float:
    """max(|x_a - x_b|, |y_a - y_b|) over [t0, t1), in units of c."""
    return max(max_difference(a, b, k, t0, t1) for k in ("rotor.x", "rotor.y")) / c


def verdict(value: float, tolerance: float) -> str:
    return f"{value:.2e} c (tolerance {tolerance:g} c: {'within' if value <= tolerance else 'EXCEEDED'})"


def compare(label_a, a, label_b, b, same_scheme: bool, h: float, ctrl: dict, c: float) -> None:
    """Prints the comparison of two variants: positions before tFail, statistics after it."""
    t_fail, ramp = ctrl["tFail"], ctrl["ramp.tStart"]
    print(f"[closed-loop] {label_a} vs {label_b}, max |difference| of rotor.x, rotor.y before tFail:")
    if same_scheme:
        print(f"  [0, tFail): {verdict(position_difference(a, b, c, 0.0, t_fail), SAME_SCHEME_TOLERANCE)}"
              " - the same scheme, so the same trajectory")
    else:
        lift = LIFT_OFF_TOLERANCE_PER_STEP * h
        print(f"  lift-off and centring [0, {ramp:g} s): "
              f"{verdict(position_difference(a, b, c, 0.0, ramp), lift)} - the schemes differ by one "
              "step of delay, first order in h")
        print(f"  at the ramp start ({ramp:g} s): "
              f"{verdict(position_difference(a, b, c, ramp - h / 2, ramp + h / 2), CENTRED_TOLERANCE)}"
              f"; on the ramp [{ramp:g} s, tFail): {position_difference(a, b, c, ramp, t_fail):.2e} c "
              "(the orbits' phase differs; not a pass/fail figure)")


def compare_loops(force, current, ctrl: dict, c: float) -> None:
    """Prints how the current-driven loop differs from the force-driven one in the Python master
    (gauss-seidel) before tFail: the orbit on the speed ramp and the largest position difference
    (the current loop's amplifier lag, about Omega/omega_a at the spin Omega, and the actuator's
    nonlinearity; docs/closed-loop.md, "The current-driven loop")."""
    ramp, t_fail = ctrl["ramp.tStart"], ctrl["tFail"]
    t = force["time"]
    on_ramp = (t >= ramp) & (t < t_fail)
    rf = np.hypot(force["rotor.x"], force["rotor.y"])[on_ramp] / c
    rc = np.hypot(current["rotor.x"], current["rotor.y"])[on_ramp] / c
    print("[closed-loop] current-driven vs force-driven loop (python master, same scheme) before tFail: "
          f"largest orbit on the ramp {rc.max():.3f} c vs {rf.max():.3f} c "
          f"({100 * (rc.max() / rf.max() - 1):+.1f} %); orbit at tFail {rc[-1]:.3f} c vs {rf[-1]:.3f} c; "
          f"max |position difference| on the ramp "
          f"{position_difference(force, current, c, ramp, t_fail):.3f} c")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--step", type=float, default=COMMUNICATION_STEP)
    ap.add_argument("--stop", type=float, default=STOP_TIME)
    ap.add_argument("--scheme", default="gauss-seidel", choices=list(SCHEMES))
    ap.add_argument("--container", action="store_true",
                    help="also simulate out/closed-loop/RotorWithController.fmu (built with the same --step)")
    ap.add_argument("--current", action="store_true",
                    help="also the current-driven loop (rotor amb.actuator = currents, controller.command = "
                         "current); with --container also out/closed-loop/RotorWithCurrentController.fmu")
    args = ap.parse_args(argv)
    require(ROTOR_FMU, CONTROLLER_FMU)
    ctrl = model_defaults(CONTROLLER_FMU)
    c = model_defaults(ROTOR_FMU)["clearance"]
    h = args.step
    runs = []
    for scheme in [args.scheme] + (["jacobi"] if args.container and args.scheme != "jacobi" else []):
        t0 = time.time()
        runs.append((f"python loop ({scheme})", run_python_loop(h, args.stop, scheme=scheme)))
        print(f"[closed-loop] python loop ({scheme}), step {h:g} s to {args.stop:g} s: "
              f"{time.time() - t0:.1f} s wall")
    csv = save_csv(CLOSED_LOOP_CSV, runs[0][1])
    if args.container:
        t0 = time.time()
        runs.append(("FMU container (jacobi)", run_container(h, args.stop)))
        print(f"[closed-loop] FMU container (fmucontainer, parallel = jacobi), step {h:g} s: "
              f"{time.time() - t0:.1f} s wall")
    groups = [runs]
    if args.current:
        if args.container:
            require(PLANAR_CURRENT.container_fmu)
        current = []
        for scheme in [args.scheme] + (["jacobi"] if args.container and args.scheme != "jacobi" else []):
            t0 = time.time()
            current.append((f"current loop ({scheme})", run_loop(PLANAR_CURRENT, h, args.stop, scheme=scheme)))
            print(f"[closed-loop] current-driven python loop ({scheme}), step {h:g} s: "
                  f"{time.time() - t0:.1f} s wall")
        if args.container:
            t0 = time.time()
            current.append(("current container (jacobi)",
                            run_container(h, args.stop, container_fmu=PLANAR_CURRENT.container_fmu,
                                          output=list(PLANAR_CURRENT.recorded))))
            print(f"[closed-loop] current-driven FMU container (parallel = jacobi), step {h:g} s: "
                  f"{time.time() - t0:.1f} s wall")
        groups.append(current)
    print_summaries([run for group in groups for run in group], ctrl, c)
    if args.container:
        for group in groups:
            container_label, rc = group[-1]
            for label, r in group[:-1]:
                compare(label, r, container_label, rc, label.endswith("(jacobi)"), h, ctrl, c)
    if args.current:
        compare_loops(groups[0][0][1], groups[1][0][1], ctrl, c)
    runs = [run for group in groups for run in group]
    if args.container:
        print("[closed-loop] after tFail the variants are compared by the statistics above only: the "
              "bouncing in the bearing is chaotic (it depends sensitively on the state at tFail), so "
              "trajectories that agree before it need not agree after it")
    print(f"[closed-loop] SSP: {SSP} is built for SSP tools and not simulated by this demo")
    png = plot_runs(runs, CLOSED_LOOP_PNG, c, ctrl["tFail"])
    print(f"[closed-loop] wrote {csv} and {png}")


if __name__ == "__main__":
    main()
