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


# The columns of one bearing station in a recorded run: the planar rotor's (its one bearing)
# and each auxiliary bearing of the two-plane rotor (position relative to the bearing centre,
# contact mode, onset count, normal force; the two-plane rotor has no whirl outputs).
PLANAR_STATION = {"x": "rotor.x", "y": "rotor.y", "active": "contact.active",
                  "count": "contact.count", "N": "contact.N", "whirl": "whirl.ratio"}


def bearing_station(name: str) -> dict[str, str | None]:
    """The columns of the two-plane rotor's bearing `name` (bearingA, bearingB)."""
    return {"x": f"{name}.x", "y": f"{name}.y", "active": f"{name}.active",
            "count": f"{name}.count", "N": f"{name}.N", "whirl": None}


def figures(r: np.ndarray, controller: dict, c: float, t_centred: float,
            station: dict | None = None) -> Figures:
    """The Figures of a recorded run r at one bearing station (controller: its parameters, c:
    the station's clearance; station: its columns, default PLANAR_STATION; without whirl
    outputs the whirl ratio is nan)."""
    col = PLANAR_STATION if station is None else station
    t = r["time"]
    radius = np.hypot(r[col["x"]], r[col["y"]]) / c
    t_fail = controller["tFail"]
    ramp_start = controller["ramp.tStart"]
    before_fail = t < t_fail
    after_fail = t >= t_fail
    lifted = np.nonzero((r[col["active"]] < 0.5) & (t > 0))[0]
    centred = (t >= t_centred) & (t <= ramp_start)
    spin = (t >= ramp_start) & before_fail
    count = r[col["count"]]
    count_at_fail = count[before_fail][-1] if before_fail.any() else 0
    onsets_after = np.nonzero(after_fail[1:] & (np.diff(count) > 0))[0]
    in_contact_after = after_fail & (r[col["active"]] > 0.5)
    if col["whirl"] is None:
        min_whirl = math.nan
    else:
        min_whirl = float(r[col["whirl"]][in_contact_after].min()) if in_contact_after.any() else 0.0
    return Figures(
        lift_off_time=float(t[lifted[0]]) if lifted.size else math.nan,
        centred_radius=float(radius[centred].max()) if centred.any() else math.nan,
        spin_max_radius=float(radius[spin].max()) if spin.any() else math.nan,
        contacts_before_fail=int(count_at_fail),
        contacts_after_fail=int(count[-1] - count_at_fail),
        touchdown_time=float(t[onsets_after[0] + 1]) if onsets_after.size else math.nan,
        nmax_after_fail=float(r[col["N"]][after_fail].max()) if after_fail.any() else 0.0,
        min_whirl_ratio_after_fail=min_whirl,
        stable=bool(np.all(np.isfinite(radius)) and radius[before_fail & (t >= t_centred)].max() < 1.0)
        if (before_fail & (t >= t_centred)).any()
        else bool(np.all(np.isfinite(radius))),
    )


# "Centred": |r| within this fraction of the clearance c.
CENTRED_FRACTION = 0.01


@dataclass
class Summary:
    """What a user reads off a run of the closed loop (lengths in units of c)."""

    lift_off_time: float  # first time out of contact after the start (nan: never)
    centred_time: float  # from then on |r| <= CENTRED_FRACTION c until the ramp start (nan: never)
    ramp_max_radius: float  # largest |r|/c on the speed ramp, before tFail
    touchdown_time: float  # first contact onset after tFail (nan: none)
    touchdown_delay: float  # touchdown_time - tFail
    peak_force: float  # largest contact.N of the run, over every integrator step (contact.Nmax)
    impacts_after_fail: int  # contact onsets after tFail
    contact_fraction_after_fail: float  # fraction of the time after tFail in contact
    backward_whirl: bool  # whirl.backward at some communication point after tFail
    backward_fraction: float  # fraction of the in-contact time after tFail whirling backward
    min_whirl_ratio: float  # lowest whirl ratio in contact after tFail (0: no contact)
    # The current-driven loop (amb.saturated, amb.currentX/Y recorded; nan otherwise):
    limit_time: float = math.nan  # time with amb.saturated (coil current or slew limit), s
    max_current: float = math.nan  # largest |amb.currentX|, |amb.currentY| of the run (A)


def limit_time(r: np.ndarray) -> float:
    """The time the run spends with amb.saturated (an axis at its coil current limit or its slew
    limit): the communication steps starting at a point where it is set, times the step."""
    t = r["time"]
    return float(np.sum(np.diff(t)[r["amb.saturated"][:-1] > 0.5]))


def summary(r: np.ndarray, controller: dict, c: float) -> Summary:
    """The Summary of a recorded run r (controller: its parameters, c: the clearance)."""
    t = r["time"]
    radius = np.hypot(r["rotor.x"], r["rotor.y"]) / c
    t_fail, ramp_start = controller["tFail"], controller["ramp.tStart"]
    lift = figures(r, controller, c, t_centred=ramp_start)
    # Centred from the first sample after which every sample up to the ramp start is inside.
    window = np.nonzero(t < ramp_start)[0]
    outside = window[radius[window] > CENTRED_FRACTION]
    first_inside = outside[-1] + 1 if outside.size else 0
    centred_time = float(t[first_inside]) if window.size and first_inside <= window[-1] else math.nan
    after = t >= t_fail
    in_contact = after & (r["contact.active"] > 0.5)
    backward = in_contact & (r["whirl.backward"] > 0.5)
    return Summary(
        lift_off_time=lift.lift_off_time,
        centred_time=centred_time,
        ramp_max_radius=lift.spin_max_radius,
        touchdown_time=lift.touchdown_time,
        touchdown_delay=lift.touchdown_time - t_fail,
        peak_force=float(np.max(r["contact.Nmax"])),
        impacts_after_fail=lift.contacts_after_fail,
        contact_fraction_after_fail=float(in_contact.sum() / after.sum()) if after.any() else 0.0,
        backward_whirl=bool(backward.any()),
        backward_fraction=float(backward.sum() / in_contact.sum()) if in_contact.any() else 0.0,
        min_whirl_ratio=lift.min_whirl_ratio_after_fail,
        **({"limit_time": limit_time(r),
            "max_current": float(max(np.max(np.abs(r["amb.currentX"])),
                                     np.max(np.abs(r["amb.currentY"]))))}
           if "amb.saturated" in r.dtype.names else {}),
    )



def exponential_fit(t: np.ndarray, s: np.ndarray, order: int) -> list[tuple[complex, complex]]:
    """The sum of `order` exponentials s(t) ≈ Σ_k c_k e^(λ_k (t − t_0)) closest to the (complex)
    samples s on the uniform grid t, by the matrix-pencil method: the Hankel matrix of the
    samples is U Σ V^H; the transpose W of the leading `order` rows of V^H is shift-invariant, so
    the eigenvalues of W₁⁺ W₂ (W without its last, without its first row) are q_k = e^(λ_k Δt);
    the c_k follow by least squares. Returns [(λ_k, c_k)], the largest |c_k| first. Samples of at
    most `order` exponentials are fitted exactly (to round-off)."""
    t = np.asarray(t, dtype=float)
    s = np.asarray(s, dtype=complex)
    dt = t[1] - t[0]
    if not np.allclose(np.diff(t), dt, rtol=1e-9, atol=0.0):
        raise ValueError("exponential_fit needs a uniform time grid")
    rows = len(s) // 2
    hankel = np.array([s[i:i + len(s) - rows] for i in range(rows + 1)])
    # The rows of V^H span those of [q_k^j]: its transpose (not V) is shift-invariant.
    v = np.linalg.svd(hankel, full_matrices=False)[2][:order].T
    q = np.linalg.eigvals(np.linalg.pinv(v[:-1]) @ v[1:])
    lam = np.log(q) / dt
    amplitudes = np.linalg.lstsq(np.exp(np.outer(t - t[0], lam)), s, rcond=None)[0]
    return sorted(zip(lam.tolist(), amplitudes.tolist()), key=lambda p: -abs(p[1]))
