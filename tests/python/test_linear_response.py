"""docs/model.md section 7 rows 1 and 2 through fmpy.simulate_fmu on the packaged archive, contact-free:
the AMB-supported rotor is then a linear isotropic oscillator m z'' + d1 z' + k1 z = F_u."""

import math

import numpy as np
import pytest

from rotor_tools.fmpy_log import simulate_fmu
from rotor_tools.nominal import C, D1, E, K1, M, OMEGA_N, ZETA

RTOL = 1e-10  # solver tolerance, passed as fmi2SetupExperiment's tolerance


def test_derived_constants_match_model_md():
    """docs/model.md section 3 'Derived': the closed forms below use these numbers."""
    assert OMEGA_N == pytest.approx(856.870, abs=5e-4)
    assert ZETA == pytest.approx(0.0173666, abs=5e-8)
    log_decrement = 2 * math.pi * ZETA / math.sqrt(1 - ZETA**2)
    assert log_decrement == pytest.approx(0.109134, abs=5e-7)


@pytest.mark.parametrize("no_unbalance", [
    pytest.param("e=0"),
    "Omega=0",  # the same linear system with the nominal e: F_u = m e (Ω² ..., Ω' ...) = 0
])
def test_free_decay_matches_closed_form(fmu_dir, model_description, no_unbalance):
    """Row 1: free decay, no contact (no unbalance force, x0 = c/2, v0 = 0):
    x(t) = x0 e^{-ζω_n t} (cos ω_d t + ζ/√(1-ζ²) sin ω_d t), ω_d = ω_n √(1-ζ²); y ≡ 0.
    Tolerance 1e-6 · x0 at every output point (docs/model.md row 1: 1e-6 rel)."""
    x0 = 0.5 * C
    res = simulate_fmu(str(fmu_dir), model_description=model_description, validate=False,
                       start_time=0.0, stop_time=0.1, output_interval=2e-5,
                       relative_tolerance=RTOL,
                       start_values={"rotor.x": x0, **({"rotor.e": 0.0} if no_unbalance == "e=0" else {})},
                       input=None if no_unbalance == "e=0" else _omega_input(0.0),
                       output=["rotor.x", "rotor.y", "contact.count"])
    t = res["time"]
    wd = OMEGA_N * math.sqrt(1 - ZETA**2)
    expected = x0 * np.exp(-ZETA * OMEGA_N * t) * (
        np.cos(wd * t) + ZETA / math.sqrt(1 - ZETA**2) * np.sin(wd * t))
    err = np.max(np.abs(res["rotor.x"] - expected)) / x0
    assert err <= 1e-6, f"max |x - closed form| / x0 = {err:.3e}"
    assert np.max(np.abs(res["rotor.y"])) <= 1e-6 * x0
    assert res["contact.count"][-1] == 0
    # ~13.6 periods covered: the comparison sees the frequency and the decay, not just t = 0
    assert t[-1] * wd / (2 * math.pi) > 13


def _omega_input(omega):
    """A constant drive.Omega through simulate_fmu's input table."""
    return np.array([(0.0, omega)], dtype=[("time", np.float64), ("drive.Omega", np.float64)])


def _steady_radius(eta):
    """Row 2: |z|/c = (e/c) η² / √((1-η²)² + (2ζη)²) and the phase lag φ = atan2(2ζη, 1-η²)."""
    amp = (E / C) * eta**2 / math.sqrt((1 - eta**2) ** 2 + (2 * ZETA * eta) ** 2)
    lag = math.atan2(2 * ZETA * eta, 1 - eta**2)
    return amp, lag


@pytest.mark.parametrize("eta, expected_radius, expected_lag_deg", [
    (0.55, 0.042197, 1.569),
    (1.28, 0.249194, 176.016),
])
def test_linear_unbalance_response(fmu_dir, model_description, eta, expected_radius,
                                   expected_lag_deg):
    """Row 2: after ≥ 200 forcing periods from rest the orbit is the circle of radius
    (e/c) η²/√((1-η²)²+(2ζη)²) (1e-5 relative), lagging the unbalance by φ (1e-4 rad; the
    table's 3-decimal degrees are compared at their rounding, 5e-4 °). No contact."""
    amp, lag = _steady_radius(eta)
    assert amp == pytest.approx(expected_radius, abs=5e-7)  # the table rounds to 6 decimals
    assert math.degrees(lag) == pytest.approx(expected_lag_deg, abs=5e-4)
    omega = eta * OMEGA_N
    period = 2 * math.pi / omega
    # transient e^{-ζω_n t} must be far below 1e-5 at the sampling window
    t_end = max(200 * period, 20.0 / (ZETA * OMEGA_N)) + period
    res = simulate_fmu(str(fmu_dir), model_description=model_description, validate=False,
                       start_time=0.0, stop_time=t_end, output_interval=period / 16,
                       relative_tolerance=RTOL,
                       input=_omega_input(omega),
                       output=["rotor.x", "rotor.y", "rotor.theta", "contact.count", "nd.X", "nd.Y"])
    assert res["contact.count"][-1] == 0
    last = res[res["time"] >= t_end - period * (1 - 1e-9)]
    assert len(last) >= 16
    radius = np.hypot(last["rotor.x"], last["rotor.y"]) / C
    rel = np.max(np.abs(radius / amp - 1))
    assert rel <= 1e-5, f"radius/c {radius.min():.7f}..{radius.max():.7f} vs {amp:.7f}: {rel:.2e}"
    np.testing.assert_allclose(np.hypot(last["nd.X"], last["nd.Y"]), radius, rtol=1e-12)
    # response angle = θ - φ (unbalance force along (cos θ, sin θ))
    dphase = np.angle(np.exp(1j * (last["rotor.theta"] - np.arctan2(last["rotor.y"], last["rotor.x"]))))
    assert np.max(np.abs(dphase - lag)) <= 1e-4, dphase
