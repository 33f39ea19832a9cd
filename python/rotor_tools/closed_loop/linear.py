"""The linearised two-plane closed loop (docs/closed-loop.md, "Two planes", "The modes of the
levitated loop"): RotorTwoBearings about the centred axis at a constant spin Ω with one
AmbController per AMB plane, as the Python master runs it (master.run_loop).

The plant (docs/two-planes.md sections 1, 2 and 4) in complex coordinates, u = x + i y for the
translation and Φ = β_y − i β_x for the tilt, so that the axis at a station z is u + z Φ:

    m u''                 = Σ_j F_j − k_j (u + z_j Φ) − d_j (u' + z_j Φ')
    I_t Φ'' − i I_p Ω Φ'  = Σ_j z_j (F_j − k_j (u + z_j Φ) − d_j (u' + z_j Φ'))

F_j = F_jx + i F_jy is the force input of AMB j (ambA.Fx, ambA.Fy, ...); the spring–damper
terms are the plant's own AMBs, counted only where `ambA.active` / `ambB.active` is true (the
loop switches them off). Each plane's controller applies the law of controller.py
(models/amb_controller/src/pid.rs) to its station's u_j, the same in x and y, so the loop is
isotropic and the complex coordinates carry it whole: an eigenvalue λ of the complex loop with
Im λ > 0 is a forward whirl at the frequency Im λ, one with Im λ < 0 a backward whirl at −Im λ.

Per plane and communication step [t_k, t_k + h], with e_k = −u_j(t_k) (set point 0) and
a = exp(−h/Tf):

    F_k     = kp e_k + ki I_k + kd (e_k − z_k)/Tf       held over the step (zero-order hold)
    I_{k+1} = I_k + h e_k,   z_{k+1} = e_k + (z_k − e_k) a  (the filter integrated exactly for
                                                            the held error)

"gauss-seidel" applies F_k over [t_k, t_k + h]; "jacobi" applies the force published at t_k,
computed from e_{k−1} with the states already advanced by it (master.run_loop's two schemes).
The plant over one step with the force held is exact: X_{k+1} = e^{A h} X_k + ∫_0^h e^{A s} ds B F_k.
`sampled_modes` gives the eigenvalues μ of that one-step map (the z-domain loop) as the
equivalent continuous λ = ln(μ)/h. No saturation, no contacts: the modes of the levitated loop.

`continuous_modes` is the continuous-time law kp + ki/s + g kd s/(Tf s + 1), optionally behind a
delay τ (first-order Padé): with g = 1 and τ = 0 the law as written; the sample-and-hold makes
it g = (h/Tf)/(1 − e^{−h/Tf}) (the exactly integrated filter sees the error held at the step's
start, so its low-frequency derivative gain is this much larger, 1.27 at h/Tf = 0.5) and τ = h/2
(the held force), to first order in h.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

SCHEMES = ("gauss-seidel", "jacobi")
STATIONS = ("ambA", "ambB")
# A mode counts as a whirl (a rotor mode) when it oscillates: damping ratio rate/|λ| below
# this. The filter's and the integral's modes of the law are (nearly) real.
WHIRL_DAMPING_RATIO = 0.99


@dataclass(frozen=True)
class Mode:
    """One eigenvalue λ of the loop: rate = −Re λ (1/s), frequency = |Im λ| (rad/s)."""

    eigenvalue: complex
    shape: str  # "cylindrical" (m |u|² ≥ I_t |Φ|² in the eigenvector) or "conical"
    whirl: str  # "forward" (Im λ > 0), "backward" (Im λ < 0) or "none" (not oscillating)

    @property
    def rate(self) -> float:
        return -self.eigenvalue.real

    @property
    def frequency(self) -> float:
        return abs(self.eigenvalue.imag)


@dataclass(frozen=True)
class Law:
    """One plane's AmbController law (its parameters kp, kd, ki, Tf)."""

    kp: float
    kd: float
    ki: float
    tf: float

    @classmethod
    def of(cls, p: dict) -> "Law":
        return cls(p["kp"], p["kd"], p["ki"], p["Tf"])

    def derivative_gain_of_the_hold(self, h: float) -> float:
        """g = (h/Tf)/(1 − e^(−h/Tf)): the sampled filter's low-frequency derivative gain over kd."""
        x = h / self.tf
        return x / -math.expm1(-x)


def expm(a: np.ndarray) -> np.ndarray:
    """e^a of a square (complex) matrix: scaling and squaring with an 18-term Taylor series
    (after scaling the norm is ≤ 1/2, so the truncation is below 1e-22 relative)."""
    norm = np.linalg.norm(a, 1)
    squarings = max(0, int(math.ceil(math.log2(norm / 0.5)))) if norm > 0.5 else 0
    s = a / 2.0**squarings
    result = np.eye(len(a), dtype=complex)
    term = np.eye(len(a), dtype=complex)
    for n in range(1, 19):
        term = term @ s / n
        result = result + term
    for _ in range(squarings):
        result = result @ result
    return result


def plant(rotor: dict, omega: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C) of the plant in X = (u, Φ, u', Φ'): X' = A X + B F with F = (F_A, F_B), the
    stations' axis u_j = C X (the sensor outputs ambA.x + i ambA.y, ambB.x + i ambB.y)."""
    m, it, ip = rotor["rotor.m"], rotor["rotor.It"], rotor["rotor.Ip"]
    z = np.array([rotor[f"{s}.z"] for s in STATIONS])
    c = np.zeros((2, 4), dtype=complex)
    c[:, 0], c[:, 1] = 1.0, z
    inverse_mass = np.diag([1.0 / m, 1.0 / it])
    lever = np.vstack([np.ones(2), z])  # generalised force (Σ F_j, Σ z_j F_j) of the forces F_j
    a = np.zeros((4, 4), dtype=complex)
    a[0:2, 2:4] = np.eye(2)
    a[3, 3] = 1j * ip * omega / it
    for j, s in enumerate(STATIONS):
        if rotor[f"{s}.active"]:
            a[2:4, 0:2] -= inverse_mass @ np.outer(lever[:, j], c[j, :2]) * rotor[f"{s}.k"]
            a[2:4, 2:4] -= inverse_mass @ np.outer(lever[:, j], c[j, :2]) * rotor[f"{s}.d"]
    b = np.zeros((4, 2), dtype=complex)
    b[2:4, :] = inverse_mass @ lever
    return a, b, c


def hold(a: np.ndarray, b: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """(Ad, Bd) of X' = A X + B F over one step of length h with F held: Ad = e^{A h},
    Bd = ∫_0^h e^{A s} ds B (the exponential of the augmented matrix [[A, B], [0, 0]] h)."""
    n, p = b.shape
    aug = np.zeros((n + p, n + p), dtype=complex)
    aug[:n, :n], aug[:n, n:] = a * h, b * h
    e = expm(aug)
    return e[:n, :n], e[:n, n:]


def _gains(laws, derivative_gain: float = 1.0):
    """The diagonal matrices kp, ki, g kd/Tf and 1/Tf over the laws."""
    return (np.diag([w.kp for w in laws]), np.diag([w.ki for w in laws]),
            np.diag([derivative_gain * w.kd / w.tf for w in laws]), np.diag([1.0 / w.tf for w in laws]))


def sampled_loop(ad: np.ndarray, bd: np.ndarray, c: np.ndarray, laws, h: float,
                 scheme: str = "gauss-seidel") -> np.ndarray:
    """The one-step map of the sampled loop: the held plant (Ad, Bd) with the sensors C, one Law
    per sensor, in the state (X, I, z) and, for jacobi, the published forces P."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme {scheme!r}: gauss-seidel or jacobi")
    kp, ki, kf, _ = _gains(laws)
    a = np.diag([math.exp(-h / w.tf) for w in laws])
    n, p = ad.shape[0], len(laws)
    jacobi = scheme == "jacobi"
    size = n + (3 if jacobi else 2) * p
    x, i, z, f = slice(0, n), slice(n, n + p), slice(n + p, n + 2 * p), slice(n + 2 * p, n + 3 * p)
    e = np.zeros((p, size), dtype=complex)  # e_k = −C X_k as rows over the state
    e[:, x] = -c
    i_next = h * e
    i_next[:, i] += np.eye(p)
    z_next = (np.eye(p) - a) @ e
    z_next[:, z] += a
    phi = np.zeros((size, size), dtype=complex)
    if jacobi:  # the force published at t_k: from e_{k-1}, with I and z advanced by it
        applied = np.zeros((p, size), dtype=complex)
        applied[:, f] = np.eye(p)
        phi[f, :] = (kp + kf) @ e + ki @ i_next - kf @ z_next
    else:  # F_k from e_k and the states at t_k
        applied = (kp + kf) @ e
        applied[:, i] += ki
        applied[:, z] -= kf
    phi[x, x] = ad
    phi[x, :] += bd @ applied
    phi[i, :], phi[z, :] = i_next, z_next
    return phi


def continuous_loop(a: np.ndarray, b: np.ndarray, c: np.ndarray, laws, derivative_gain: float = 1.0,
                    delay: float = 0.0) -> np.ndarray:
    """The continuous-time loop's matrix in (X, I, z[, w]): each sensor's force
    kp e + ki I + g kd (e − z)/Tf with I' = e, z' = (e − z)/Tf, behind the delay τ as the
    first-order Padé (1 − s τ/2)/(1 + s τ/2) = −1 + 2/(1 + s τ/2) with its state w (τ = 0: no
    delay)."""
    kp, ki, kf, rate = _gains(laws, derivative_gain)
    n, p = a.shape[0], len(laws)
    size = n + (3 if delay > 0 else 2) * p
    x, i, z, w = slice(0, n), slice(n, n + p), slice(n + p, n + 2 * p), slice(n + 2 * p, n + 3 * p)
    e = np.zeros((p, size), dtype=complex)
    e[:, x] = -c
    command = (kp + kf) @ e
    command[:, i] += ki
    command[:, z] -= kf
    force = command
    m = np.zeros((size, size), dtype=complex)
    if delay > 0:
        force = -command
        force[:, w] += 2.0 * np.eye(p)
        m[w, :] = 2.0 / delay * command
        m[w, w] -= 2.0 / delay * np.eye(p)
    m[x, x] = a
    m[x, :] += b @ force
    m[i, :] = e
    m[z, :] = rate @ e
    m[z, z] -= rate
    return m


def modes_of(matrix: np.ndarray, rotor: dict, h: float | None = None) -> list[Mode]:
    """The modes of a loop matrix (continuous, or the one-step map of step h), classified from
    the plant part (u, Φ) of each eigenvector; sorted by shape, whirl and rate."""
    values, vectors = np.linalg.eig(matrix)
    m, it = rotor["rotor.m"], rotor["rotor.It"]
    out = []
    for mu, v in zip(values, vectors.T):
        if h is None:
            lam = complex(mu)
        elif abs(mu) == 0.0:
            continue  # a pure delay of the one-step map: no continuous equivalent
        else:
            lam = complex(np.log(mu)) / h
        shape = "conical" if it * abs(v[1]) ** 2 > m * abs(v[0]) ** 2 else "cylindrical"
        oscillating = abs(lam) > 0 and -lam.real / abs(lam) < WHIRL_DAMPING_RATIO
        whirl = ("forward" if lam.imag > 0 else "backward") if oscillating else "none"
        out.append(Mode(lam, shape, whirl))
    return sorted(out, key=lambda md: (md.shape, md.whirl, md.rate))


def whirl_modes(modes: list[Mode]) -> dict[tuple[str, str], Mode]:
    """{(shape, whirl): the least damped oscillating mode of that class}."""
    found: dict[tuple[str, str], Mode] = {}
    for md in modes:
        key = (md.shape, md.whirl)
        if md.whirl != "none" and (key not in found or md.rate < found[key].rate):
            found[key] = md
    return found


def sampled_modes(rotor: dict, controller: dict, omega: float, h: float,
                  scheme: str = "gauss-seidel") -> dict[tuple[str, str], Mode]:
    """The whirl modes of the sampled loop (both planes with the law `controller`)."""
    law = Law.of(controller)
    a, b, c = plant(rotor, omega)
    ad, bd = hold(a, b, h)
    return whirl_modes(modes_of(sampled_loop(ad, bd, c, (law, law), h, scheme), rotor, h))


def continuous_modes(rotor: dict, controller: dict, omega: float, derivative_gain: float = 1.0,
                     delay: float = 0.0) -> dict[tuple[str, str], Mode]:
    """The whirl modes of the continuous-time loop (see the module's docstring)."""
    law = Law.of(controller)
    a, b, c = plant(rotor, omega)
    return whirl_modes(modes_of(continuous_loop(a, b, c, (law, law), derivative_gain, delay), rotor))


# ---- the planar loop's unbalance orbit, force- or current-driven (docs/closed-loop.md,
# "The current-driven loop")

def planar_unbalance_orbit(rotor: dict, controller: dict, omega: np.ndarray, h: float,
                           actuator: dict | None = None) -> np.ndarray:
    """The radius (m) of the planar levitated rotor's steady unbalance orbit at the spins
    `omega` (rad/s), the loop linearised about the centre as the Python master (gauss-seidel)
    runs it, to first order in h: m s² X = F + m e Ω² with the law
    C(s) = kp + ki/s + g kd s/(Tf s + 1) behind the hold's delay H = e^(−s h/2) (g of
    Law.derivative_gain_of_the_hold; the module's docstring).

    actuator None: the force-driven loop, F = −C H X. Otherwise the current-driven one
    (actuator: RotorAuxBearing's amb.bandwidth ω_a, amb.ka, amb.i0, amb.g0; the controller's
    amb.kiEstimate, amb.ksEstimate): the current loop L = ω_a/(s + ω_a) follows the held command
    i_ref = (F_cmd − k̂_s x_k)/k̂_i, the linearised actuator applies k_i i + k_s x
    (docs/actuator.md), so F = k_i/k̂_i L H (−C X − k̂_s X) + k_s X: with right estimates the
    commanded force lags by L and the negative stiffness is left uncompensated by
    k_s (1 − L H) ≈ k_s s (1/ω_a + h/2), a negative damping."""
    law = Law.of(controller)
    w = np.asarray(omega, dtype=float)
    s = 1j * w
    law_c = law.kp + law.ki / s + law.derivative_gain_of_the_hold(h) * law.kd * s / (law.tf * s + 1)
    held = np.exp(-s * h / 2)
    if actuator is None:
        stiffness = law_c * held
    else:
        ka, i0, g0 = actuator["amb.ka"], actuator["amb.i0"], actuator["amb.g0"]
        k_i, k_s = 4 * ka * i0 / g0**2, 4 * ka * i0**2 / g0**3
        lag = actuator["amb.bandwidth"] / (s + actuator["amb.bandwidth"])
        ratio = k_i / controller["amb.kiEstimate"]
        stiffness = ratio * lag * held * (law_c + controller["amb.ksEstimate"]) - k_s
    m, e = rotor["rotor.m"], rotor["rotor.e"]
    return np.abs(m * e * w**2 / (-m * w**2 + stiffness))
