"""The two-plane closed loop (docs/closed-loop.md, "Two planes"): RotorTwoBearings levitated by
one AmbController per AMB plane (system.TWO_PLANES), run by the Python master, the FMU container
and fmpy's SSP master, summarised per bearing station and compared; and the modal coordinates
of a free decay with their fitted whirl modes ("The modes of the levitated loop").

Usage: python -m rotor_tools.closed_loop.two_planes [--step 5e-5] [--stop 0.8] [--container] [--ssp]
       (--container: also run out/closed-loop/RotorTwoBearingsWithControllers.fmu and the Python
        loop in its scheme (jacobi); --ssp: also run out/ssp/RotorTwoBearingsWithControllers.ssp
        with fmpy's SSP master and the Python loop in its scheme (jacobi from zero couplings);
        also scripts/closed_loop_two_planes.py)
Writes out/closed-loop/two-planes-python.csv and out/closed-loop/two-planes.png."""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ..fmi import model_defaults, save_csv
from ..paths import CLOSED_LOOP_OUT, require
from .linear import WHIRL_DAMPING_RATIO
from .master import max_difference, run_container, run_loop
from .metrics import CENTRED_FRACTION, bearing_station, exponential_fit, figures
from .plot import finish_time_panels
from .ssp import run_ssp
from .system import COMMUNICATION_STEP, STOP_TIME, TWO_PLANES

CSV = CLOSED_LOOP_OUT / "two-planes-python.csv"
PNG = CLOSED_LOOP_OUT / "two-planes.png"
STATIONS = ("bearingA", "bearingB")
# Agreement of two variants in the same scheme, max |difference| of the four AMB-station
# coordinates before tFail (m): the same arithmetic, only the masters' time grids differ by
# round-off (the planar loop's container agrees to 2e-10 m, docs/closed-loop.md).
SAME_SCHEME_TOLERANCE = 1e-9
SENSORS = [name for plane in TWO_PLANES.planes for name in plane.sensors]


def controller_parameters(overrides: dict | None = None) -> dict:
    """Every plane's AmbController parameters in the two-plane loop."""
    params = model_defaults(TWO_PLANES.controller_fmu)
    params.update(TWO_PLANES.controller_starts(params))
    params.update(overrides or {})
    return params


def clearances() -> dict[str, float]:
    rotor = model_defaults(TWO_PLANES.plant_fmu)
    return {name: rotor[f"{name}.clearance"] for name in STATIONS}


def station_figures(r, ctrl: dict, t_centred: float) -> dict:
    """{bearingA: Figures, bearingB: Figures} of a recorded two-plane run."""
    c = clearances()
    return {name: figures(r, ctrl, c[name], t_centred, bearing_station(name)) for name in STATIONS}


def sensor_difference(a, b, t0=-np.inf, t1=np.inf) -> float:
    """Largest |a - b| of the four AMB-station coordinates over [t0, t1) (m)."""
    return max(max_difference(a, b, name, t0, t1) for name in SENSORS)


# The fit of the levitated loop's free decay (docs/closed-loop.md, "The modes of the levitated
# loop"): each modal coordinate carries four of the loop's exponentials (linear.py): its forward
# and its backward whirl, the derivative filter's mode (about 1/Tf) and the integral's (ki > 0);
# the jacobi scheme's published force is a fifth state.
FIT_ORDER = {"gauss-seidel": 4, "jacobi": 5}


def modal_coordinates(r, rotor: dict) -> dict[str, np.ndarray]:
    """The cylindrical and the conical coordinate of a recorded run, complex (x + i y), from the
    AMB stations' outputs u_A = ambA.x + i ambA.y and u_B: the axis at the mass centre
    u = (z_B u_A − z_A u_B)/(z_B − z_A), which is (u_A + u_B)/2 for z_A = −z_B, and
    (u_B − u_A)/2 = (z_B − z_A) Φ/2 (u(z) = u + z Φ, docs/two-planes.md section 1)."""
    za, zb = rotor["ambA.z"], rotor["ambB.z"]
    ua = r["ambA.x"] + 1j * r["ambA.y"]
    ub = r["ambB.x"] + 1j * r["ambB.y"]
    return {"cylindrical": (zb * ua - za * ub) / (zb - za), "conical": (ub - ua) / 2}


def fitted_whirl_modes(r, rotor: dict, t0: float, t1: float,
                       scheme: str = "gauss-seidel") -> dict[tuple[str, str], complex]:
    """{(shape, whirl): λ} fitted to a recorded free decay over [t0, t1) of the master's `scheme`:
    per modal coordinate the FIT_ORDER[scheme] exponentials of metrics.exponential_fit, of which the oscillating one
    (damping ratio below linear.WHIRL_DAMPING_RATIO) of the largest amplitude with Im λ > 0 is
    the forward whirl and with Im λ < 0 the backward whirl (the complex coordinate's sign of the
    frequency is the sense of the whirl, docs/two-planes.md section 4)."""
    t = r["time"]
    window = (t >= t0 - 1e-12) & (t < t1 - 1e-12)
    found = {}
    for shape, s in modal_coordinates(r, rotor).items():
        for lam, _ in exponential_fit(t[window], s[window], FIT_ORDER[scheme]):
            if abs(lam) == 0 or -lam.real / abs(lam) >= WHIRL_DAMPING_RATIO:
                continue
            found.setdefault((shape, "forward" if lam.imag > 0 else "backward"), lam)
    return found


def _ms(t: float) -> str:
    return "none" if math.isnan(t) else f"{t * 1e3:.2f} ms"


def print_summary(runs, ctrl: dict) -> None:
    """Per run and bearing station: lift-off, centring, orbit on the ramp, touchdown."""
    t_centred = ctrl["ramp.tStart"] - 0.02
    print(f"[two-planes] per bearing station (|r|/c: distance from the bearing centre over its "
          f"clearance; centred: |r| <= {CENTRED_FRACTION:g} c over [{t_centred:g} s, ramp start])")
    for label, r in runs:
        for name, f in station_figures(r, ctrl, t_centred).items():
            touchdown = ("none" if math.isnan(f.touchdown_time)
                         else f"{(f.touchdown_time - ctrl['tFail']) * 1e3:.1f} ms after tFail")
            print(f"  {label:<32} {name}: lift-off {_ms(f.lift_off_time)}, centred {f.centred_radius:.4f} c, "
                  f"largest orbit on the ramp {f.spin_max_radius:.3f} c, contacts before tFail "
                  f"{f.contacts_before_fail}, after {f.contacts_after_fail}, touchdown {touchdown}, "
                  f"peak N after tFail {f.nmax_after_fail:.0f} N")


def plot(runs, path, ctrl: dict):
    from ..plotting import pyplot

    plt = pyplot()
    c = clearances()
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for label, r in runs:
        t = r["time"]
        for name in STATIONS:
            ax[0].plot(t, np.hypot(r[f"{name}.x"], r[f"{name}.y"]) / c[name], label=f"{name} |r|/c {label}")
            ax[1].plot(t, r[f"{name}.N"], label=f"{name} N {label}")
        ax[2].plot(t, r["rotor.betaX"] * 1e3, label=f"betaX {label}")
        ax[2].plot(t, r["rotor.betaY"] * 1e3, label=f"betaY {label}")
    return finish_time_panels(fig, ax, ctrl["tFail"], ("|r| / c", "N", "tilt (mrad)"), path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--step", type=float, default=COMMUNICATION_STEP)
    ap.add_argument("--stop", type=float, default=STOP_TIME)
    ap.add_argument("--container", action="store_true")
    ap.add_argument("--ssp", action="store_true")
    args = ap.parse_args(argv)
    require(TWO_PLANES.plant_fmu, TWO_PLANES.controller_fmu)
    ctrl = controller_parameters()
    h = args.step
    runs, pairs = [], []

    def timed(label, run):
        t0 = time.time()
        r = run()
        print(f"[two-planes] {label}, step {h:g} s to {args.stop:g} s: {time.time() - t0:.1f} s wall")
        runs.append((label, r))
        return r

    timed("python loop (gauss-seidel)", lambda: run_loop(TWO_PLANES, h, args.stop))
    save_csv(CSV, runs[0][1])
    if args.container:
        require(TWO_PLANES.container_fmu)
        rj = timed("python loop (jacobi)", lambda: run_loop(TWO_PLANES, h, args.stop, scheme="jacobi"))
        rc = timed("FMU container (jacobi)", lambda: run_container(h, args.stop, TWO_PLANES.container_fmu,
                                                                   output=list(TWO_PLANES.recorded)))
        pairs.append(("python loop (jacobi)", rj, "FMU container", rc))
    if args.ssp:
        require(TWO_PLANES.ssp)
        rz = timed("python loop (jacobi, zero start)",
                   lambda: run_loop(TWO_PLANES, h, args.stop, scheme="jacobi", zero_start=True))
        rs = timed("SSP, fmpy's master", lambda: run_ssp(TWO_PLANES.ssp, h, args.stop))
        pairs.append(("python loop (jacobi, zero start)", rz[1:], "SSP", rs))
    print_summary(runs, ctrl)
    for label_a, a, label_b, b in pairs:
        d = sensor_difference(a, b, t1=ctrl["tFail"])
        verdict = "within" if d <= SAME_SCHEME_TOLERANCE else "EXCEEDED"
        print(f"[two-planes] {label_a} vs {label_b}: max |difference| of ambA.x ... ambB.y before tFail "
              f"{d:.2e} m (tolerance {SAME_SCHEME_TOLERANCE:g} m: {verdict})")
    png = plot(runs[:1], PNG, ctrl)
    print(f"[two-planes] wrote {CSV} and {png}")


if __name__ == "__main__":
    main()
