"""The figures a run of the closed loop is judged by: lift-off, centring, the speed ramp, and
the touchdown after the power loss at tFail."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class Figures:
    """What a run of the system is judged by (lengths in units of the clearance c)."""

    lift_off_time: float  # first time the rotor is out of contact after the start
    centred_radius: float  # max |r|/c over [t_centred, ramp start]
    spin_max_radius: float  # max |r|/c over the speed ramp, before tFail
    contacts_before_fail: int
    contacts_after_fail: int
    touchdown_time: float  # first contact onset after tFail (nan: none)
    nmax_after_fail: float  # largest contact.N after tFail (N)
    min_whirl_ratio_after_fail: float  # most backward whirl ratio in contact after tFail
    stable: bool


def figures(r: np.ndarray, controller: dict, c: float, t_centred: float) -> Figures:
    """The Figures of a recorded run r (controller: its parameters, c: the clearance)."""
    t = r["time"]
    radius = np.hypot(r["rotor.x"], r["rotor.y"]) / c
    t_fail = controller["tFail"]
    ramp_start = controller["ramp.tStart"]
    before_fail = t < t_fail
    after_fail = t >= t_fail
    lifted = np.nonzero((r["contact.active"] < 0.5) & (t > 0))[0]
    centred = (t >= t_centred) & (t <= ramp_start)
    spin = (t >= ramp_start) & before_fail
    count = r["contact.count"]
    count_at_fail = count[before_fail][-1] if before_fail.any() else 0
    onsets_after = np.nonzero(after_fail[1:] & (np.diff(count) > 0))[0]
    in_contact_after = after_fail & (r["contact.active"] > 0.5)
    return Figures(
        lift_off_time=float(t[lifted[0]]) if lifted.size else math.nan,
        centred_radius=float(radius[centred].max()) if centred.any() else math.nan,
        spin_max_radius=float(radius[spin].max()) if spin.any() else math.nan,
        contacts_before_fail=int(count_at_fail),
        contacts_after_fail=int(count[-1] - count_at_fail),
        touchdown_time=float(t[onsets_after[0] + 1]) if onsets_after.size else math.nan,
        nmax_after_fail=float(r["contact.N"][after_fail].max()) if after_fail.any() else 0.0,
        min_whirl_ratio_after_fail=(
            float(r["whirl.ratio"][in_contact_after].min()) if in_contact_after.any() else 0.0
        ),
        stable=bool(np.all(np.isfinite(radius)) and radius[before_fail & (t >= t_centred)].max() < 1.0)
        if (before_fail & (t >= t_centred)).any()
        else bool(np.all(np.isfinite(radius))),
    )
