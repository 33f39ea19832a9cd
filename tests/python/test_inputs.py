"""Inputs through fmpy's `input` table (structured array with 'time' and input names). fmpy
interpolates a Real input linearly between table points and sets it at each communication
point; the FMU holds it over the step (docs/interface.md, inputs)."""

import math

import numpy as np
import pytest

from rotor_tools.fmi import input_table
from rotor_tools.fmpy_log import simulate
from rotor_tools.nominal import C, E, K1, M, OMEGA_N, ZETA


def _sim(fmu_dir, md, **kwargs):
    return simulate(fmu_dir, model_description=md, validate=False, **kwargs)


@pytest.mark.parametrize("no_unbalance", [
    pytest.param("e=0"),
    "Omega=0",  # nominal e but no spin: F_u = 0, the same linear system
])
def test_constant_amb_force_shifts_static_position(fmu_dir, model_description, no_unbalance):
    """F_amb = -k1 x + Fx_in (docs/model.md section 2): a constant Fx_in = k1·5e-5 N moves the rest
    position to x = 5e-5 m. From rest the transient decays as e^{-ζω_n t}: after 1.2 s it is
    5e-5·e^{-17.9} ≈ 1e-12 m. Tolerance 1e-9 m; y stays 0; the AMB output force is ~0 at rest."""
    shift = 5e-5
    names = ["amb.Fx"] + ([] if no_unbalance == "e=0" else ["drive.Omega"])
    row = [K1 * shift] + ([] if no_unbalance == "e=0" else [0.0])
    res = _sim(fmu_dir, model_description, stop_time=1.2, output_interval=1e-3,
               relative_tolerance=1e-10, input=input_table([[0.0] + row], names),
               start_values={"rotor.e": 0.0} if no_unbalance == "e=0" else {},
               output=["rotor.x", "rotor.y", "amb.forceX", "contact.count"])
    assert abs(res["rotor.x"][-1] - shift) <= 1e-9, res["rotor.x"][-1] - shift
    assert np.max(np.abs(res["rotor.x"][-50:] - shift)) <= 1e-9
    assert np.max(np.abs(res["rotor.y"])) <= 1e-12
    assert abs(res["amb.forceX"][-1]) <= K1 * 1e-9  # -k1 x + Fx_in
    assert res["contact.count"][-1] == 0


def test_run_up_through_the_critical_speed(fmu_dir, model_description):
    """drive.Omega ramps linearly 0.5 ω_n -> 1.5 ω_n over 2 s (Ω' = ω_n/2), clearance 5 mm so
    that nothing touches. The radius peaks just above the critical speed (a sweep delays the
    peak and lowers it below the steady resonance e/(2ζ) = 0.84 mm; measured η = 1.036,
    0.71 mm), and ends at the linear supercritical amplitude e η²/√((1-η²)²+(2ζη)²) at η = 1.5
    (docs/model.md row 2's formula; measured within 1.1 %: the sweep and the Ω' e^{iθ} term perturb
    it; bound 2 %). Communication step 1e-4 s, so the held input is a fine staircase."""
    stop, h = 2.0, 1e-4
    table = input_table([(0.0, 0.5 * OMEGA_N), (stop, 1.5 * OMEGA_N)], ["drive.Omega"])
    res = _sim(fmu_dir, model_description, stop_time=stop, output_interval=h,
               relative_tolerance=1e-8, start_values={"clearance": 5e-3}, input=table,
               output=["rotor.x", "rotor.y", "nd.eta", "contact.count"])
    assert res["contact.count"][-1] == 0
    radius = np.hypot(res["rotor.x"], res["rotor.y"])
    i = int(radius.argmax())
    eta_peak = res["nd.eta"][i]
    assert 1.0 <= eta_peak <= 1.1, eta_peak
    assert 0.5 * E / (2 * ZETA) <= radius[i] <= E / (2 * ZETA), radius[i]
    eta = 1.5
    amp = E * eta**2 / math.sqrt((1 - eta**2) ** 2 + (2 * ZETA * eta) ** 2)
    tail = radius[res["time"] >= stop - 0.01]
    assert np.max(np.abs(tail / amp - 1)) <= 2e-2, (tail.min() / amp, tail.max() / amp)


def test_phase_integrates_the_held_drive_speed(fmu_dir, model_description):
    """θ' = Ω with Ω held over each step (docs/model.md row 12 at the interface): θ(t_n) =
    Σ_{k<n} Ω(t_k) h for a linear ramp 857 -> 1285 rad/s over 0.1 s sampled by fmpy at each
    communication point. Tolerance 1e-9 relative (the solver integrates θ' = const exactly)."""
    stop, h = 0.1, 1e-4
    table = input_table([(0.0, 857.0), (stop, 1285.0)], ["drive.Omega"])
    res = _sim(fmu_dir, model_description, stop_time=stop, output_interval=h,
               relative_tolerance=1e-10, input=table, output=["rotor.theta", "nd.eta"])
    t = res["time"]
    held = np.interp(t[:-1], table["time"], table["drive.Omega"])
    expected = np.concatenate([[0.0], np.cumsum(held * np.diff(t))])
    np.testing.assert_allclose(res["rotor.theta"], expected, rtol=1e-9, atol=1e-12)
    # fmpy records at t_n before it sets the input of the next step: nd.eta(t_n) = Ω(t_{n-1})/ω_n
    np.testing.assert_allclose(res["nd.eta"][1:], held / OMEGA_N, rtol=1e-12)


def test_unbalance_without_spin_does_not_move_the_rotor(fmu_dir, model_description):
    """F_u = m e (Ω² cos θ + Ω' sin θ, Ω² sin θ - Ω' cos θ) = 0 for Ω ≡ 0 (nominal e = 29.2 µm):
    the centred rotor stays exactly at rest and the phase does not advance."""
    res = _sim(fmu_dir, model_description, stop_time=0.2, output_interval=1e-3,
               input=input_table([(0.0, 0.0)], ["drive.Omega"]),
               output=["rotor.x", "rotor.y", "rotor.vx", "rotor.vy", "rotor.theta",
                       "whirl.ratio"])
    for name in ("rotor.x", "rotor.y", "rotor.vx", "rotor.vy", "rotor.theta", "whirl.ratio"):
        assert np.max(np.abs(res[name])) == 0.0, name
    # and the same unbalance at 857 rad/s does move it (m e Ω² = 72 N)
    spun = _sim(fmu_dir, model_description, stop_time=0.02, output_interval=1e-3,
                output=["rotor.x"])
    assert np.max(np.abs(spun["rotor.x"])) > 1e-5 * M / M
