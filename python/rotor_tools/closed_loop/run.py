"""Controller-in-the-loop with plain fmpy: steps out/RotorAuxBearing.fmu (amb.active = false,
gravity 9.81, starting at rest on the bearing) at a fixed communication step and computes the
AmbController law (same parameters as out/AmbController.fmu's defaults) in Python.

Usage: python -m rotor_tools.closed_loop.run [--step 5e-5] [--stop 0.8]
       [--scheme gauss-seidel|jacobi] [--container]
       (--container: also run out/closed-loop/RotorWithController.fmu and compare;
        also scripts/closed_loop_python.py)
Writes out/closed-loop/closed-loop-python.csv and out/closed-loop/closed-loop.png; prints the
figures of the run."""

from __future__ import annotations

import argparse
import time

from ..fmi import model_defaults, save_csv
from ..paths import CLOSED_LOOP_CSV, CLOSED_LOOP_PNG, CONTROLLER_FMU, ROTOR_FMU, require
from .master import SCHEMES, max_difference, run_container, run_python_loop
from .metrics import figures
from .plot import plot_runs


def report(label, r, ctrl, c):
    """Prints the figures of run r and returns them."""
    f = figures(r, ctrl, c, t_centred=0.08)
    print(f"[closed-loop] {label}:")
    print(f"  lift-off at t = {f.lift_off_time * 1e3:.2f} ms; max |r|/c over [0.08 s, ramp start] "
          f"= {f.centred_radius:.2e}; max |r|/c during the speed ramp = {f.spin_max_radius:.3f}")
    print(f"  contacts before tFail = {f.contacts_before_fail}; after: {f.contacts_after_fail}, "
          f"first touchdown at t = {f.touchdown_time:.4f} s, peak N = {f.nmax_after_fail:.0f} N, "
          f"lowest whirl ratio in contact = {f.min_whirl_ratio_after_fail:.3f}")
    return f


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--step", type=float, default=5e-5)
    ap.add_argument("--stop", type=float, default=0.8)
    ap.add_argument("--scheme", default="gauss-seidel", choices=list(SCHEMES))
    ap.add_argument("--container", action="store_true",
                    help="also simulate out/closed-loop/RotorWithController.fmu (built with the same --step)")
    args = ap.parse_args(argv)
    require(ROTOR_FMU, CONTROLLER_FMU)
    ctrl = model_defaults(CONTROLLER_FMU)
    c = model_defaults(ROTOR_FMU)["clearance"]
    t0 = time.time()
    r = run_python_loop(args.step, args.stop, scheme=args.scheme)
    print(f"[closed-loop] python loop ({args.scheme}), step {args.step:g} s to {args.stop:g} s: "
          f"{time.time() - t0:.1f} s wall")
    report(f"python loop ({args.scheme})", r, ctrl, c)
    csv = save_csv(CLOSED_LOOP_CSV, r)
    runs = [(args.scheme, r)]
    if args.container:
        rc = run_container(args.step, args.stop)
        report("FMU container (fmucontainer, parallel)", rc, ctrl, c)
        dx = max(max_difference(r, rc, "rotor.x"), max_difference(r, rc, "rotor.y"))
        print(f"[closed-loop] max |position difference| python loop vs container: {dx:.3e} m "
              f"({dx / c:.3e} c)")
        runs.append(("container", rc))
    png = plot_runs(runs, CLOSED_LOOP_PNG, c, ctrl["tFail"])
    print(f"[closed-loop] wrote {csv} and {png}")


if __name__ == "__main__":
    main()
