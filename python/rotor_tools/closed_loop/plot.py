"""The picture of closed-loop runs: positions, AMB force, contact force, whirl ratio in contact."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plotting import pyplot, save_figure


def plot_runs(runs, path: Path, c: float, t_fail: float) -> Path:
    """runs: [(label, recorded run)]; c: the clearance; a vertical line marks tFail."""
    plt = pyplot()
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    for label, r in runs:
        t = r["time"]
        ax[0].plot(t, r["rotor.x"] / c, label=f"x/c {label}")
        ax[0].plot(t, r["rotor.y"] / c, label=f"y/c {label}")
        ax[1].plot(t, r["amb.forceY"], label=f"AMB force y {label}")
        ax[2].plot(t, r["contact.N"], label=f"contact N {label}")
        ax[3].plot(t, np.where(r["contact.active"] > 0.5, r["whirl.ratio"], np.nan), ".", ms=2,
                   label=f"whirl ratio in contact {label}")
    return finish_time_panels(fig, ax, t_fail, ("position / c", "N", "N", "psi'/Omega"), path)


def finish_time_panels(fig, ax, t_fail: float, ylabels, path: Path) -> Path:
    """The panels over time of a closed-loop picture, one above the other: tFail marked in each,
    their legends and y labels, the time axis under the last; written to path."""
    for a, ylabel in zip(ax, ylabels, strict=True):
        a.axvline(t_fail, color="k", lw=0.5)
        a.legend(fontsize=7, loc="upper left")
        a.set_ylabel(ylabel)
    ax[-1].set_xlabel("time (s)  (vertical line: tFail)")
    return save_figure(fig, path)
