"""The current-driven closed loop (docs/closed-loop.md, "The current-driven loop"): RotorAuxBearing
with amb.actuator = currents driven by AmbController's current commands
(system.PLANAR_CURRENT): its static stiffness, its levitation on the speed ramp against the
force-driven loop, the container and the SSP against the Python master; and the rotor's current
loop alone through the saturation, Co-Simulation against the clamps and Model Exchange against
Co-Simulation."""

import math

import numpy as np
import pytest

from rotor_tools import closed_loop as cl
from rotor_tools.closed_loop import container, linear, ssp, system
from rotor_tools.fmpy_log import LogCapture, simulate

H = 5e-5  # the system's communication step
C = 3e-4  # clearance (rotor default)
CURRENT = system.PLANAR_CURRENT


# The archives the loops run (paths.ROTOR_FMU, paths.CONTROLLER_FMU): conftest's fixtures fail
# with the build command when one is missing.
@pytest.fixture(scope="module")
def rotor(fmu_path):
    return cl.model_defaults(fmu_path)


@pytest.fixture(scope="module")
def controller(controller2_path):
    return cl.model_defaults(controller2_path)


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


def test_the_container_and_the_ssp_agree_with_the_python_master(tmp_path, rotor, controller):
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
    from fmpy.ssp.ssd import read_ssd

    read_ssd(str(archive), validate=True)  # against the SSP 1.0 schema fmpy ships
    rs = ssp.run_ssp(archive, H, 0.15)
    assert len(rc) == len(rj) == 3001 and len(rs) == 3000
    assert rj["amb.saturated"].sum() > 0
    for name, tol in (("rotor.x", 1e-9), ("rotor.y", 1e-9), ("amb.currentX", 1e-9),
                      ("amb.currentY", 1e-9), ("amb.saturated", 0.0)):
        assert cl.max_difference(rj, rc, name) <= tol, name
        assert np.max(np.abs(rz[name][1:] - rs[name])) <= tol, name


# ---- the rotor's current loop alone: the clamps in Co-Simulation, Model Exchange against it

RAMP_STOP = 2e-3
RAMP_STEP = 1e-5
# amb.ix: 0 -> 5 A over 0.1 ms (5e4 A/s: the free rate a (1 - e^(-omega_a t)) passes the slew
# limit S = 1.5e4 A/s before the command reaches i_lim = 2.5 A), held to 1 ms, then down to
# -5 A over 1 ms: through the limit both ways.
RAMP = [(0.0, 0.0), (1e-4, 5.0), (1e-3, 5.0), (2e-3, -5.0)]
# The actuator's force off (amb.active = false), no spin (no unbalance force), no gravity (the
# rotor's default): the rotor stays at rest and only the current loop moves.
RAMP_START = {"amb.actuator": system.CURRENTS_ACTUATOR, "amb.active": False, "drive.Omega": 0.0,
              "rotor.Omega": 0.0}
RAMP_OUTPUTS = ["amb.currentX", "amb.saturated"]


def ramp_value_and_slope(t: float, ramp=RAMP) -> tuple[float, float]:
    """The command and its slope over the step starting at t (the ramp's breakpoints lie on
    the communication grid; a repeated time is a step of the command)."""
    for (t0, v0), (t1, v1) in zip(ramp, ramp[1:]):
        if t < t1 - 1e-15:
            slope = (v1 - v0) / (t1 - t0)
            return v0 + slope * (t - t0), slope
    return ramp[-1][1], 0.0


def co_simulation_with_the_ramp(fmu_dir, md, rtol: float, ramp=RAMP) -> np.ndarray:
    """Co-Simulation stepped at RAMP_STEP with amb.ix and its derivative set at every step
    (fmi2SetRealInputDerivatives: the rotor ramps the input inside the step, docs/interface.md).
    fmpy's own set_input_derivatives fails on one input (its derivative buffer), hence this loop."""
    from fmpy.fmi2 import FMU2Slave

    from rotor_tools.fmi import set_value

    variables = {v.name: v for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(fmu_dir),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="ramp")
    fmu.instantiate()
    n = int(round(RAMP_STOP / RAMP_STEP))
    rows = []
    ix = variables["amb.ix"].valueReference
    current = variables["amb.currentX"].valueReference
    saturated = variables["amb.saturated"].valueReference
    try:
        fmu.setupExperiment(tolerance=rtol, startTime=0.0, stopTime=RAMP_STOP)
        for name, value in RAMP_START.items():
            set_value(fmu, variables[name].type, variables[name].valueReference, value)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        for k in range(n + 1):
            t = k * RAMP_STEP
            if k < n:
                value, slope = ramp_value_and_slope(t, ramp)
                fmu.setReal([ix], [value])
                fmu.setRealInputDerivatives([ix], [1], [slope])
            rows.append((t, fmu.getReal([current])[0], float(fmu.getBoolean([saturated])[0])))
            if k < n:
                fmu.doStep(currentCommunicationPoint=t, communicationStepSize=RAMP_STEP)
        fmu.terminate()
    finally:
        fmu.freeInstance()
    return np.rec.fromrecords(rows, names=["time"] + RAMP_OUTPUTS)


def test_co_simulation_follows_the_slew_and_the_current_limit(fmu_dir, model_description):
    """RotorAuxBearing alone in currents mode, amb.active = false (no actuator force: the rotor
    stays at rest: RAMP_START), amb.ix ramped at a = 5e4 A/s through the limit (RAMP). The amplifier
    i' = clamp(omega_a (clamp(i_ref, ±i_lim) - i), ±S) (MODEL.md section 10) in closed form: free,
    i = a (t - (1 - e^(-omega_a t))/omega_a), until the rate a (1 - e^(-omega_a t)) reaches S at
    t_s = -ln(1 - S/a)/omega_a; then i rises at S until omega_a (i_lim - i) = S (the command is
    clamped to i_lim from 2.5/a = 50 us on), i.e. i = i_lim - S/omega_a; then
    i = i_lim - (S/omega_a) e^(-omega_a (t - t_f)) until the command leaves the limit at 1.25 ms.
    Co-Simulation (rtol 1e-10, the clamps located as events: MODEL.md rows 33-34) matches it to
    1e-8 A (measured 1.4e-10 A); |i| never exceeds i_lim; amb.saturated is set on the slew and at the limit."""
    v = {x.name: float(x.start) for x in model_description.modelVariables
         if x.name in ("amb.bandwidth", "amb.slewRate", "amb.i0", "amb.iMax")}
    wa, slew = v["amb.bandwidth"], v["amb.slewRate"]
    i_lim = min(v["amb.i0"], v["amb.iMax"] - v["amb.i0"])
    a = RAMP[1][1] / RAMP[1][0]
    t_s = -math.log(1 - slew / a) / wa
    i_s = a * t_s - slew / wa
    t_f = t_s + (i_lim - slew / wa - i_s) / slew
    assert 0 < t_s < i_lim / a < t_f < 1e-3

    def exact(t):
        if t <= t_s:
            return a * (t - (1 - math.exp(-wa * t)) / wa)
        if t <= t_f:
            return i_s + slew * (t - t_s)
        return i_lim - slew / wa * math.exp(-wa * (t - t_f))

    cs = co_simulation_with_the_ramp(fmu_dir, model_description, 1e-10)
    window = cs["time"] <= 1.2e-3
    expected = np.array([exact(t) for t in cs["time"][window]])
    assert np.max(np.abs(cs["amb.currentX"][window] - expected)) < 1e-8
    i = cs["amb.currentX"]
    assert np.max(np.abs(i)) <= i_lim * (1 + 1e-12) and np.min(i) < -0.9 * i_lim
    slewing = (cs["time"] > t_s) & (cs["time"] < t_f)
    assert slewing.sum() >= 3 and np.all(cs["amb.saturated"][slewing] == 1.0)
    assert cs["amb.saturated"][0] == 0.0 and cs["amb.saturated"][-1] == 1.0


# amb.ix for the Model Exchange comparison: steps to 3 A at 0 and to -3 A at 1 ms, held between.
# fmpy's CVode applies the inputs only in its root function and at input events, not in the
# right-hand side, so a command that changes continuously reaches the model late between
# events (docs/closed-loop.md); steps at input events reach it exactly.
STEPS = [(0.0, 3.0), (1e-3, 3.0), (1e-3, -3.0), (RAMP_STOP, -3.0)]


def test_model_exchange_and_co_simulation_agree_through_the_current_limit(fmu_dir, model_description):
    """Command steps beyond the coil limit both ways (STEPS: the current slews at S, then settles
    on +-i_lim with the command clamped) in Model Exchange (fmpy's CVode, rtol 1e-9) against
    Co-Simulation (rtol 1e-10): amb.currentX within 1e-5 A, CVode's global error of about 1000
    rtol on the current's nominal 1 A (as test_model_exchange.py measures for the rotor's
    states) times 10; both saturate, and |i| stays within i_lim in both."""
    from rotor_tools.fmi import input_table

    cs = co_simulation_with_the_ramp(fmu_dir, model_description, 1e-10, STEPS)
    me = simulate(fmu_dir, LogCapture(), model_description=model_description,
                  fmi_type="ModelExchange", solver="CVode", start_time=0.0, stop_time=RAMP_STOP,
                  output_interval=RAMP_STEP, relative_tolerance=1e-9, start_values=RAMP_START,
                  input=input_table(STEPS, ["amb.ix"]), output=RAMP_OUTPUTS)
    on_grid = np.interp(cs["time"], me["time"], me["amb.currentX"])
    assert np.max(np.abs(on_grid - cs["amb.currentX"])) < 1e-5
    assert me["amb.saturated"].any() and cs["amb.saturated"].any()
    limit = 2.5 * (1 + 1e-9)
    assert np.max(np.abs(me["amb.currentX"])) <= limit and np.max(np.abs(cs["amb.currentX"])) <= limit
