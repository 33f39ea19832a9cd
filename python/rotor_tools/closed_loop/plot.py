"""The picture of closed-loop runs: positions, AMB force, contact force, whirl ratio in contact."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plotting import pyplot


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
    for a in ax:
        a.axvline(t_fail, color="k", lw=0.5)
        a.legend(fontsize=7, loc="upper left")
    ax[0].set_ylabel("position / c")
    ax[1].set_ylabel("N")
    ax[2].set_ylabel("N")
    ax[3].set_ylabel("psi'/Omega")
    ax[3].set_xlabel("time (s)  (vertical line: tFail)")
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
