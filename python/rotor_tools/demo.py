"""Runs the FMU's DefaultExperiment through fmpy and writes
out/default-run.csv (time, rotor.x, rotor.y, contact.N, whirl.ratio, contact.count, nd.X, nd.Y)
and out/default-run.png (orbit in the clearance circle, contact force, whirl ratio).

Usage: python -m rotor_tools.demo [FMU]   (default out/RotorAuxBearing.fmu; also
       scripts/demo.py, run by scripts/demo.sh)"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from .fmi import save_csv
from .paths import DEFAULT_RUN_CSV, DEFAULT_RUN_PNG, ROTOR_FMU, require
from .plotting import pyplot, save_figure

COLUMNS = ["rotor.x", "rotor.y", "contact.N", "whirl.ratio", "contact.count", "nd.X", "nd.Y"]


def plot_default_run(res, path: Path, title: str) -> Path:
    """Orbit in the clearance circle, contact force and whirl ratio of a default run."""
    plt = pyplot()
    t = res["time"]
    fig, (ax_orbit, ax_force, ax_whirl) = plt.subplots(
        1, 3, figsize=(15, 4.6), gridspec_kw={"width_ratios": [1, 1.4, 1.4]})
    phi = np.linspace(0, 2 * np.pi, 361)
    ax_orbit.plot(np.cos(phi), np.sin(phi), "k--", lw=1, label="clearance circle")
    ax_orbit.plot(res["nd.X"], res["nd.Y"], lw=0.6, color="tab:blue", label="rotor centre")
    ax_orbit.plot(res["nd.X"][0], res["nd.Y"][0], "o", color="tab:green", ms=4, label="start")
    ax_orbit.set_aspect("equal")
    ax_orbit.set_xlim(-1.2, 1.2)
    ax_orbit.set_ylim(-1.55, 1.2)
    ax_orbit.set_xlabel("x / c  [-]")
    ax_orbit.set_ylabel("y / c  [-]")
    ax_orbit.set_title("Orbit")
    ax_orbit.legend(loc="lower center", fontsize=7, ncol=3, handlelength=1.2, columnspacing=0.8)

    ax_force.plot(t * 1e3, res["contact.N"], lw=0.7, color="tab:red")
    ax_force.set_xlabel("time  [ms]")
    ax_force.set_ylabel("normal contact force N  [N]")
    ax_force.set_title("Contact force")
    ax_force.grid(alpha=0.3)

    ax_whirl.plot(t * 1e3, res["whirl.ratio"], lw=0.7, color="tab:purple")
    ax_whirl.axhline(1.0, color="k", lw=0.8, ls=":", label="forward synchronous")
    ax_whirl.set_xlabel("time  [ms]")
    ax_whirl.set_ylabel("whirl ratio ψ'/Ω  [-]")
    ax_whirl.set_title("Whirl ratio (< 0: backward)")
    ax_whirl.legend(loc="lower right", fontsize=7)
    ax_whirl.grid(alpha=0.3)

    fig.suptitle(title, fontsize=11)
    return save_figure(fig, path)


def main(argv=None):
    from fmpy import read_model_description, simulate_fmu

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmu", nargs="?", type=Path, default=ROTOR_FMU, help="the archive to run")
    fmu = ap.parse_args(argv).fmu
    require(fmu)
    md = read_model_description(str(fmu))
    exp = md.defaultExperiment
    start, stop = float(exp.startTime), float(exp.stopTime)
    step, tol = float(exp.stepSize), float(exp.tolerance)
    starts = {v.name: v.start for v in md.modelVariables}
    clearance = float(starts["clearance"])
    omega = float(starts["drive.Omega"])

    res = simulate_fmu(str(fmu), start_time=start, stop_time=stop, output_interval=step,
                       relative_tolerance=tol, output=COLUMNS + ["contact.Nmax"])

    fmt = ["%.9g"] * (1 + len(COLUMNS))
    fmt[COLUMNS.index("contact.count") + 1] = "%d"
    csv = save_csv(DEFAULT_RUN_CSV, res, ["time"] + COLUMNS, fmt=fmt)
    png = plot_default_run(res, DEFAULT_RUN_PNG,
                           f"RotorAuxBearing default experiment: Ω = {omega:g} rad/s, "
                           f"c = {clearance * 1e3:g} mm, {start:g}–{stop:g} s")

    contacts = int(res["contact.count"][-1])
    peak = float(res["contact.Nmax"][-1])  # over all integrator steps, not only the samples
    print(f"[demo] wrote {csv}")
    print(f"[demo] wrote {png}")
    print(f"[demo] default experiment {start:g}-{stop:g} s: {contacts} contact onsets, "
          f"peak normal force {peak:.1f} N, "
          f"final whirl ratio {float(res['whirl.ratio'][-1]):.4f}")


if __name__ == "__main__":
    main()
