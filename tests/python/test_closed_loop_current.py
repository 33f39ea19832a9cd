"""The current-driven closed loop (docs/closed-loop.md, "The current-driven loop"): RotorAuxBearing
with amb.actuator = currents driven by AmbController's current commands
(system.PLANAR_CURRENT): its static stiffness, its levitation on the speed ramp against the
force-driven loop, the container and the SSP against the Python master."""

import math

import numpy as np
import pytest

from rotor_tools import closed_loop as cl
from rotor_tools.closed_loop import container, linear, ssp, system

H = 5e-5  # the system's communication step
C = 3e-4  # clearance (rotor default)
CURRENT = system.PLANAR_CURRENT


@pytest.fixture(scope="module", autouse=True)
def fmus():
    for fmu in (cl.ROTOR_FMU, cl.CONTROLLER_FMU):
        if not fmu.is_file():
            pytest.fail(f"{fmu} is missing: run scripts/build-fmu.sh")


@pytest.fixture(scope="module")
def rotor():
    return cl.model_defaults(cl.ROTOR_FMU)


@pytest.fixture(scope="module")
def controller():
    return cl.model_defaults(cl.CONTROLLER_FMU)


def actuator_force(rotor: dict, s: float, i: float) -> float:
    """The nonlinear actuator law (docs/actuator.md, "One actuator axis"), written out here."""
    ka, i0, g0 = rotor["amb.ka"], rotor["amb.i0"], rotor["amb.g0"]
    return ka * ((i0 + i) ** 2 / (g0 - s) ** 2 - (i0 - i) ** 2 / (g0 + s) ** 2)


def static_sag(rotor: dict, controller: dict) -> float:
    """The PD loop's (ki = 0) rest position under gravity with the nonlinear law: the y with
    f(y, i_ref(y)) = m g, i_ref = (−kp y − k̂_s y)/k̂_i, by bisection on [−c/3, 0] (f grows as y
    falls: the loop is stable)."""
    weight = rotor["rotor.m"] * system.GRAVITY
    kp, ki_hat, ks_hat = controller["kp"], controller["amb.kiEstimate"], controller["amb.ksEstimate"]

    def excess(y):
        return actuator_force(rotor, y, (-kp * y - ks_hat * y) / ki_hat) - weight

    lo, hi = -C / 3, 0.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if excess(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def test_the_static_stiffness_is_the_papers_k1(rotor, controller):
    """The AmbController defaults give the current loop the static stiffness kp = k1 = 2.467e6
    N/m (MODEL.md section 10; the paper's k1, MODEL.md Table 1): with ki = 0 (PD: the integral
    would remove the sag) the rotor rests at m g / k_static under gravity. Linearised law
    (amb.forceLaw = 2), right estimates: exactly kp (1e-6 rel, the FMU's rtol). Nonlinear law:
    its equilibrium solved here by bisection (1e-6 rel); the law's third-order term in s i²
    makes it 0.1 % softer than k1 (bound 0.2 %). The force loop: kp (1e-9)."""
    pd = {"ki": 0.0}
    weight = rotor["rotor.m"] * system.GRAVITY
    k1 = 2.467e6
    assert controller["kp"] == k1
    force = cl.run_python_loop(H, 0.1, controller=pd)
    assert weight / -force["rotor.y"][-1] == pytest.approx(k1, rel=1e-9)
    linearised = cl.run_loop(CURRENT, H, 0.1, controller=pd, rotor={"amb.forceLaw": 2})
    assert weight / -linearised["rotor.y"][-1] == pytest.approx(k1, rel=1e-6)
    nonlinear = cl.run_loop(CURRENT, H, 0.1, controller=pd)
    y = nonlinear["rotor.y"][-1]
    assert y == pytest.approx(static_sag(rotor, controller), rel=1e-6)
    assert weight / -y == pytest.approx(k1, rel=2e-3)
    # at rest: the last 10 ms still (the loop's slowest mode decays at ~300 1/s)
    assert np.ptp(nonlinear["rotor.y"][-200:]) < 1e-6 * abs(y)


def test_the_current_loop_levitates_on_the_ramp_like_the_force_loop(rotor, controller):
    """Both loops, the default sequence up to tFail (lift-off, centring, the ramp to 1285
    rad/s): no contact after the lift-off, and the largest orbit on the ramp is the linearised
    loop's steady unbalance orbit at its worst spin (linear.planar_unbalance_orbit: the hold
    to first order in h; the current loop's amplifier lag L = ω_a/(s + ω_a) at Ω/ω_a ≈ 0.12 and
    the negative stiffness it leaves uncompensated, k_s (1 − L H)). Predicted 0.1381 c (force)
    and 0.1700 c (current, 23 % larger); measured 0.1391 c and 0.1723 c. Tolerance 2 % on each
    and on their ratio: the continuous approximation of the sampled loop is first order in h
    (docs/closed-loop.md: 0.5 % for the two-plane modes), the ramp is quasi-static (3212 rad/s²
    against the loop's decay rate ~300 1/s), and the nonlinear law changes the orbit by 0.3 %
    (against the linearised law)."""
    t_fail = controller["tFail"]
    force = cl.run_python_loop(H, t_fail)
    current = cl.run_loop(CURRENT, H, t_fail)
    spins = np.linspace(1.0, controller["drive.OmegaEnd"], 20001)
    predicted = {"force": linear.planar_unbalance_orbit(rotor, controller, spins, H).max() / C,
                 "current": linear.planar_unbalance_orbit(rotor, controller, spins, H,
                                                          actuator=rotor).max() / C}
    measured = {}
    for name, r in (("force", force), ("current", current)):
        f = cl.figures(r, controller, C, t_centred=0.09)
        assert f.lift_off_time < 2e-3, name
        assert f.contacts_before_fail == 0, name
        assert f.centred_radius < 0.01, name
        measured[name] = f.spin_max_radius
        assert measured[name] == pytest.approx(predicted[name], rel=0.02), name
    assert measured["current"] / measured["force"] == pytest.approx(
        predicted["current"] / predicted["force"], rel=0.02)
    # the current loop really runs on currents: its forces inputs are idle, its currents are not
    assert np.all(current["amb.currentY"][1:] != 0.0)
    s = cl.summary(current, controller, C)
    assert s.max_current == pytest.approx(2.5, rel=1e-6)  # the lift-off hits the limit i_lim
    assert 0 < s.limit_time < 0.01  # only during the lift-off
    assert math.isnan(cl.summary(force, controller, C).limit_time)


def test_the_container_and_the_ssp_agree_with_the_python_master(tmp_path):
    """The current-driven container (fmucontainer, parallel) against the Python loop in its
    scheme (jacobi), and the SSP run by fmpy's SSP master against the zero-start jacobi loop,
    0.15 s (lift-off at the current limit, centring): the same arithmetic, so equal to round-off
    of the time grids: positions 1e-9 m (measured 1e-18 m), currents 1e-9 A (measured 1e-11 A),
    amb.saturated at the same points (as test_closed_loop.py for the force loop)."""
    built = container.build(step=H, out=tmp_path / "RotorWithCurrentController.fmu", loop=CURRENT)
    archive = ssp.build(tmp_path / "RotorWithCurrentController.ssp", write_copy=False, loop=CURRENT)
    rc = cl.run_container(H, 0.15, container_fmu=built, output=list(CURRENT.recorded))
    rj = cl.run_loop(CURRENT, H, 0.15, scheme="jacobi")
    rz = cl.run_loop(CURRENT, H, 0.15, scheme="jacobi", zero_start=True)
    rs = ssp.run_ssp(archive, H, 0.15)
    assert len(rc) == len(rj) == 3001 and len(rs) == 3000
    assert rj["amb.saturated"].sum() > 0
    for name, tol in (("rotor.x", 1e-9), ("rotor.y", 1e-9), ("amb.currentX", 1e-9),
                      ("amb.currentY", 1e-9), ("amb.saturated", 0.0)):
        assert cl.max_difference(rj, rc, name) <= tol, name
        assert np.max(np.abs(rz[name][1:] - rs[name])) <= tol, name
