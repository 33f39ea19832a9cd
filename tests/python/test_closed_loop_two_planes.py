"""The two-plane closed loop (docs/closed-loop.md, "Two planes"): RotorTwoBearings levitated by
one AmbController per AMB plane (rotor_tools.closed_loop.system.TWO_PLANES). The AMB-station
outputs, the levitation and the joint power failure, two PD controllers against the plant's own
spring-damper AMBs, and the FMU container and the SSP archive (fmpy's SSP master) against the
Python master."""

import math
import zipfile
from xml.etree import ElementTree as ET

import numpy as np
import pytest

from rotor_tools.closed_loop import container, linear, ssp, two_planes
from rotor_tools.closed_loop.master import run_container, run_loop
from rotor_tools.closed_loop.system import (GRAVITY, PLANE_SHARE, TWO_PLANES,
                                            resting_on_two_bearings)
from rotor_tools.fmi import model_defaults

H = 5e-5  # the system's communication step (docs/communication-step.md)


@pytest.fixture(scope="module", autouse=True)
def fmus():
    for fmu in (TWO_PLANES.plant_fmu, TWO_PLANES.controller_fmu):
        if not fmu.is_file():
            pytest.fail(f"{fmu} is missing: run scripts/build-fmu.sh")


@pytest.fixture(scope="module")
def rotor():
    return model_defaults(TWO_PLANES.plant_fmu)


def test_the_amb_station_outputs_are_the_axis_at_the_stations(rotor):
    """ambA.x ... ambB.y are u(z) = (x + z betaY, y - z betaX) at z_A, z_B (docs/two-planes.md
    section 1), to round-off (1e-15 m on 3e-4 m), on a tilted, moving run."""
    r = run_loop(TWO_PLANES, H, 0.01, rotor={"rotor.betaX": 1e-3, "rotor.betaY": -7e-4})
    for station, z in (("ambA", rotor["ambA.z"]), ("ambB", rotor["ambB.z"])):
        assert np.max(np.abs(r[f"{station}.x"] - (r["rotor.x"] + z * r["rotor.betaY"]))) < 1e-15
        assert np.max(np.abs(r[f"{station}.y"] - (r["rotor.y"] - z * r["rotor.betaX"]))) < 1e-15
    assert np.ptp(r["rotor.betaX"]) > 1e-4, "the tilt moves: the check is not on constants"


def test_the_start_rests_on_both_bearings(rotor):
    """The start state touches both bearings at the bottom, penetrated by the static Hertz
    penetration of each bearing's share of the weight (lever rule; m g = 33 N, half each for the
    symmetric defaults: (16.5 N / kH)^(2/3) = 3.6e-6 m), so the first step starts at rest in
    contact."""
    start = resting_on_two_bearings(dict(rotor, gravity=GRAVITY))
    r = run_loop(TWO_PLANES, H, H)
    for name in ("bearingA", "bearingB"):
        depth = (rotor["rotor.m"] * GRAVITY / 2 / rotor[f"{name}.kH"]) ** (2 / 3)
        assert r[f"{name}.penetration"][0] == pytest.approx(depth, rel=1e-9)
        assert r[f"{name}.active"][0] == 1.0
    assert r["rotor.y"][0] == pytest.approx(start["rotor.y"], rel=1e-15)


def test_the_loop_levitates_and_the_power_failure_touches_both_bearings():
    """From rest on both bearings, a shortened sequence (ramp 0 -> 1285 rad/s over 0.05 ... 0.15 s,
    the joint power failure of both controllers at tFail = 0.2 s): at each bearing station the
    rotor lifts off within 1 ms, is centred to 0.01 c over [0.03 s, 0.05 s], stays within 0.3 c
    through the speed ramp (the cylindrical critical speed, 830 rad/s, is crossed; the planar
    loop's orbit on its ramp is 0.139 c), never touches before tFail, and after tFail both
    bearings are touched within 20 ms (a free fall of c takes sqrt(2 c / g) = 7.8 ms)."""
    ctrl = {"ramp.tStart": 0.05, "ramp.tEnd": 0.15, "tFail": 0.2}
    r = run_loop(TWO_PLANES, H, 0.25, controller=ctrl)
    params = two_planes.controller_parameters(ctrl)
    figures = two_planes.station_figures(r, params, t_centred=0.03)
    weight = 3.36 * GRAVITY
    for name, f in figures.items():
        assert f.lift_off_time < 1e-3, name
        assert f.centred_radius < 0.01, name
        assert f.spin_max_radius < 0.3, name
        assert f.contacts_before_fail == 0, name
        assert f.contacts_after_fail >= 1, name
        assert 0.2 < f.touchdown_time < 0.22, name
        assert f.nmax_after_fail > weight / 2, name


def _free_decay_start(own_ambs: bool, damping: float) -> dict:
    """The plant's start of a free decay (no gravity, no unbalance) with both modes excited: the
    axis shifted by 0.1 c in x and tilted so that AMB B's station is 0.08 c off in y; the plant's
    own AMBs on (own_ambs) or off, each with d = damping."""
    rotor = model_defaults(TWO_PLANES.plant_fmu)
    c = rotor["bearingA.clearance"]
    return {"gravity": 0.0, "rotor.e": 0.0, "ambA.active": own_ambs, "ambB.active": own_ambs,
            "ambA.d": damping, "ambB.d": damping,
            "rotor.x": 0.1 * c, "rotor.y": 0.0, "rotor.betaX": -0.08 * c / rotor["ambB.z"],
            "rotor.betaY": 0.0}


def _free_decay(h: float, controller: dict, own_ambs: bool, damping: float,
                omega: float = 500.0, scheme: str = "gauss-seidel") -> np.ndarray:
    """0.03 s of the levitated rotor spinning at omega from _free_decay_start."""
    ctrl = {"drive.OmegaStart": omega, "drive.OmegaEnd": omega, **controller}
    return run_loop(TWO_PLANES, h, 0.03, scheme=scheme, rotor=_free_decay_start(own_ambs, damping),
                    controller=ctrl)


def test_two_pd_controllers_are_the_plants_own_spring_damper_ambs(rotor):
    """The plant's own AMBs are the spring-dampers F_j = -k u(z_j) - d u'(z_j) (MODEL.md section
    9); two controllers set to the same law (kp = k = 1.2335e6 N/m, the plane controller's kp;
    d = 1000 N s/m, the plane controller's kd, set on the plant too; ki = 0, no force limit) on
    the plant with its own AMBs off give the same motion up to the sampled law's errors. At h/Tf
    fixed the exactly integrated filter (docs/closed-loop.md, "AmbController") has the
    low-frequency derivative gain kd (h/Tf) / (1 - e^(-h/Tf)) (5 % high at h/Tf = 0.1), so the
    controllers get kd = d Tf (1 - e^(-h/Tf)) / h; what is left is first order in h and Tf: the
    hold delays the force by h/2 (a damping change -k h/2) and kd s/(Tf s + 1) = kd s - kd Tf s^2
    + ... (an inertia change). Against the plant's own AMBs over 0.03 s (about 4 periods of each
    mode, both excited, spinning at 500 rad/s): the largest difference of the four AMB-station
    coordinates is below 2 % of the start offset 0.1 c at h = 5e-6 s, Tf = 5e-5 s (measured
    1.5 %), and halves from h = 1e-5 s, Tf = 1e-4 s (ratio 0.5 +/- 0.05, measured 0.494: first
    order)."""
    k, d = rotor["ambA.k"], 1000.0
    assert rotor["ambB.k"] == k == two_planes.controller_parameters()["kp"]
    assert two_planes.controller_parameters()["kd"] == d
    c = rotor["bearingA.clearance"]
    own = _free_decay(5e-6, {"kp": 0.0, "kd": 0.0, "ki": 0.0}, own_ambs=True, damping=d)
    assert np.max(np.abs(own["ambA.x"][own["time"] > 0.025])) < 0.05 * 0.1 * c, "decays"
    errors = []
    for h in (1e-5, 5e-6):
        tf = 10 * h
        law = {"kp": k, "kd": d * tf * (1 - math.exp(-h / tf)) / h, "ki": 0.0, "Tf": tf, "Fmax": 1e9}
        r = _free_decay(h, law, own_ambs=False, damping=d)
        reference = own[::int(round(h / 5e-6))]
        assert len(r) == len(reference)
        assert np.allclose(r["time"], reference["time"], rtol=0, atol=1e-12)
        errors.append(two_planes.sensor_difference(r, reference) / (0.1 * c))
    print(f"two PD controllers vs the plant's own AMBs: max |difference| / (0.1 c) = "
          f"{errors[0]:.3e} (h 1e-5 s), {errors[1]:.3e} (h 5e-6 s)")
    assert errors[1] < 0.02
    assert 0.45 < errors[1] / errors[0] < 0.55


def test_the_linear_plant_has_the_rotors_modes(rotor):
    """closed_loop.linear's plant with the plant's own AMBs (k = 1.2335e6 N/m each, d = 0) and
    no controller, at 857 rad/s: the cylindrical whirls at sqrt(sum k / m) and the conical ones
    at the roots of I_t w^2 -/+ I_p Omega w - k_theta = 0, forward the higher (docs/two-planes.md
    section 4, row 24: 1230.117 and 1179.706 rad/s), undamped; 1e-9 relative (the eigenvalue
    solver's round-off)."""
    plant = dict(rotor, **{"ambA.d": 0.0, "ambB.d": 0.0})
    omega, m, it, ip = 857.0, rotor["rotor.m"], rotor["rotor.It"], rotor["rotor.Ip"]
    k = rotor["ambA.k"] + rotor["ambB.k"]
    k_theta = rotor["ambA.k"] * rotor["ambA.z"] ** 2 + rotor["ambB.k"] * rotor["ambB.z"] ** 2
    root = math.sqrt((ip * omega) ** 2 + 4 * it * k_theta)
    expected = {("cylindrical", "forward"): math.sqrt(k / m), ("cylindrical", "backward"): math.sqrt(k / m),
                ("conical", "forward"): (ip * omega + root) / (2 * it),
                ("conical", "backward"): (root - ip * omega) / (2 * it)}
    modes = linear.continuous_modes(plant, {"kp": 0.0, "kd": 0.0, "ki": 0.0, "Tf": 1e-4}, omega)
    assert set(modes) == set(expected)
    for key, frequency in expected.items():
        assert modes[key].frequency == pytest.approx(frequency, rel=1e-9), key
        assert abs(modes[key].rate) < 1e-9 * frequency, key
    assert expected[("conical", "forward")] == pytest.approx(1230.117, abs=1e-3)
    assert expected[("conical", "backward")] == pytest.approx(1179.706, abs=1e-3)


# The fitted whirl modes of the free decay against the sampled loop's eigenvalues, relative.
# The loop is linear (no contact, no saturation: every axis' force stays within 38 N of
# Fmax = 300 N), and its one-step map is the plant's step with the forces held, which the FMU
# integrates to solver.rtol = 1e-8 relative: a relative perturbation d of the map moves ln(mu) by
# about kappa d (kappa: the eigenvalue's condition number), so lambda = ln(mu)/h by kappa d/h =
# kappa 2e-4 1/s, 2.3e-7 kappa of |lambda| >= 880 1/s; the matrix pencil fits noise-free samples
# to round-off. 1e-5 holds for kappa up to 40 (measured: 1e-12, the integrator's actual error on
# this smooth linear motion being far below rtol).
DECAY_TOLERANCE = 1e-5
DECAY_WINDOW = (0.0, 0.015)  # s: 300 samples; the faster conical mode falls to 1e-6 by its end


@pytest.mark.parametrize("omega,law,scheme", [(0.0, "PID", "gauss-seidel"), (500.0, "PID", "gauss-seidel"),
                                               (0.0, "PD", "gauss-seidel"), (500.0, "PD", "gauss-seidel"),
                                               (500.0, "PID", "jacobi")])
def test_the_levitated_modes_decay_as_the_sampled_linear_loop_predicts(rotor, omega, law, scheme):
    """The free decay of the levitated loop (no gravity, no unbalance, both modes excited, the
    Python master at h = 5e-5 s, the plane controllers' kp = 1.2335e6 N/m, kd = 1000 N s/m,
    Tf = 1e-4 s and their ki = 5e7 N/(m s) (PID) or ki = 0 (PD), spinning at omega): the rate and
    frequency of the forward and backward whirl of each mode, fitted (matrix pencil) to the
    cylindrical and the conical coordinate of ambA.x ... ambB.y, are the eigenvalues of the
    sampled linear loop (closed_loop.linear.sampled_modes: the plant held over each step, the
    exactly integrated filter, the master's scheme: gauss-seidel, and jacobi, the container's,
    whose one step older force takes half the damping) to DECAY_TOLERANCE relative (measured
    1e-12). At omega = 500 rad/s the conical pair splits by the gyroscopic moment (forward
    faster and more damped)."""
    controller = {"ki": 0.0} if law == "PD" else {}
    r = _free_decay(H, controller, own_ambs=False, damping=1000.0, omega=omega, scheme=scheme)
    plant = dict(rotor, **_free_decay_start(own_ambs=False, damping=1000.0))
    params = two_planes.controller_parameters(controller)
    predicted = linear.sampled_modes(plant, params, omega, H, scheme)
    fitted = two_planes.fitted_whirl_modes(r, plant, *DECAY_WINDOW, scheme)
    assert r["bearingA.count"][-1] == r["bearingB.count"][-1] == 0, "no contact: the loop is linear"
    assert set(fitted) == set(predicted) == {(s, w) for s in ("cylindrical", "conical")
                                             for w in ("forward", "backward")}
    for key, mode in sorted(predicted.items()):
        lam = fitted[key]
        rate, frequency = -lam.real, abs(lam.imag)
        print(f"{law} {scheme} omega {omega:g}: {key[0]} {key[1]}: rate {rate:.4f} 1/s (predicted "
              f"{mode.rate:.4f}), frequency {frequency:.4f} rad/s (predicted {mode.frequency:.4f}); "
              f"|d lambda|/|lambda| {abs(lam - mode.eigenvalue) / abs(mode.eigenvalue):.1e}")
        assert rate == pytest.approx(mode.rate, rel=DECAY_TOLERANCE), key
        assert frequency == pytest.approx(mode.frequency, rel=DECAY_TOLERANCE), key
    split = predicted[("conical", "forward")].frequency - predicted[("conical", "backward")].frequency
    if omega == 0.0:
        assert split == pytest.approx(0.0, abs=1e-9 * predicted[("conical", "forward")].frequency)
    else:  # about I_p omega / I_t = 29 rad/s, well above the tolerance's 0.01 rad/s
        assert split > 30.0


def test_the_hold_explains_the_sampled_rates(rotor):
    """Why a continuous prediction misses the sampled loop's rates (the plane PID, h = 5e-5 s,
    Tf = 1e-4 s, at 0 and 500 rad/s): the law as written, kp + ki/s + kd s/(Tf s + 1), alone or
    behind the hold's delay h/2 (the cylindrical rate 288.6 1/s: the 289 1/s an earlier,
    continuous prediction gave against the fitted 386), predicts rates more than 20 % below the
    sampled loop's. The exactly integrated filter sees the error held at the step's start: its
    derivative gain is g = (h/Tf)/(1 - e^(-h/Tf)) = 1.271 times kd (linear.py's docstring). With
    g and h/2 the continuous loop is the sampled one to 1 % on every rate and frequency (the
    remainder is second order in h: (h |lambda|)^2 = 0.45 % for the conical mode; measured
    0.46 % at most)."""
    plant = dict(rotor, **_free_decay_start(own_ambs=False, damping=1000.0))
    params = two_planes.controller_parameters()
    g = linear.Law.of(params).derivative_gain_of_the_hold(H)
    assert g == pytest.approx(0.5 / (1 - math.exp(-0.5)), rel=1e-12)
    for omega in (0.0, 500.0):
        sampled = linear.sampled_modes(plant, params, omega, H)
        as_written = linear.continuous_modes(plant, params, omega)
        delayed = linear.continuous_modes(plant, params, omega, delay=H / 2)
        held = linear.continuous_modes(plant, params, omega, derivative_gain=g, delay=H / 2)
        for key, mode in sorted(sampled.items()):
            print(f"omega {omega:g} {key}: sampled {mode.rate:.2f} 1/s {mode.frequency:.2f} rad/s; "
                  f"as written {as_written[key].rate:.2f}, {as_written[key].frequency:.2f}; "
                  f"with h/2 {delayed[key].rate:.2f}, {delayed[key].frequency:.2f}; "
                  f"with g and h/2 {held[key].rate:.2f}, {held[key].frequency:.2f}")
            assert as_written[key].rate < 0.8 * mode.rate, key
            assert delayed[key].rate < 0.8 * mode.rate, key
            assert held[key].rate == pytest.approx(mode.rate, rel=0.01), key
            assert held[key].frequency == pytest.approx(mode.frequency, rel=0.01), key


def test_the_plane_gains_are_half_the_planar_controllers():
    """Each plane's controller gets PLANE_SHARE = 1/2 of kp, kd, ki, Fmax (docs/closed-loop.md,
    "Two planes"); the ramp and tFail are the controller's own, the same for both planes."""
    defaults = model_defaults(TWO_PLANES.controller_fmu)
    p = two_planes.controller_parameters()
    for name in ("kp", "kd", "ki", "Fmax"):
        assert p[name] == PLANE_SHARE * defaults[name]
    for name in ("tFail", "ramp.tStart", "ramp.tEnd", "drive.OmegaEnd"):
        assert p[name] == defaults[name]


def test_the_container_agrees_with_the_python_master(tmp_path):
    """out/closed-loop/RotorTwoBearingsWithControllers.fmu's build (fmucontainer, parallel
    scheduling) against the Python master in the same scheme (jacobi), 0.1 s from rest: lift-off
    and centring agree to 1e-9 m at the four AMB-station coordinates (the same arithmetic; the
    planar container agrees to 2e-10 m, docs/closed-loop.md), and the bearing outputs follow."""
    built = container.build(step=H, out=tmp_path / "RotorTwoBearingsWithControllers.fmu",
                            loop=TWO_PLANES)
    rc = run_container(H, 0.1, container_fmu=built, output=list(TWO_PLANES.recorded))
    rj = run_loop(TWO_PLANES, H, 0.1, scheme="jacobi")
    assert len(rc) == len(rj) == 2001
    assert two_planes.sensor_difference(rj, rc) < 1e-9
    assert np.array_equal(rj["bearingA.count"], rc["bearingA.count"])
    assert np.array_equal(rj["bearingB.count"], rc["bearingB.count"])


@pytest.fixture(scope="module")
def archive(tmp_path_factory):
    return ssp.build(tmp_path_factory.mktemp("ssp2") / "RotorTwoBearingsWithControllers.ssp",
                     loop=TWO_PLANES)


def test_the_ssp_names_variables_of_its_fmus(archive):
    """Every connector of the SSD is a variable of its component's FMU with that causality,
    every connection goes from an output to an input along TWO_PLANES.links(), both controllers
    use the one resources/AmbController.fmu and bind their plane gains."""
    from fmpy import read_model_description

    ns = {"ssd": ssp.SSD, "ssc": ssp.SSC, "ssv": ssp.SSV}
    with zipfile.ZipFile(archive) as z:
        root = ET.fromstring(z.read(ssp.SSD_NAME))
        names = set(z.namelist())
    assert names == {ssp.SSD_NAME, "resources/RotorTwoBearings.fmu", "resources/AmbController.fmu"}
    kinds = {}
    for component in root.findall("ssd:System/ssd:Elements/ssd:Component", ns):
        fmu = TWO_PLANES.components[component.get("name")]
        variables = {v.name: v for v in read_model_description(str(fmu), validate=False).modelVariables}
        assert component.get("source") == f"resources/{fmu.name}"
        for connector in component.findall("ssd:Connectors/ssd:Connector", ns):
            v = variables[connector.get("name")]
            assert connector.get("kind") == v.causality
            kinds[(component.get("name"), v.name)] = v.causality
        bound = {p.get("name") for p in component.iter(f"{{{ssp.SSV}}}Parameter")}
        assert bound <= set(variables)
        if component.get("name") != TWO_PLANES.plant:
            assert bound == {"kp", "kd", "ki", "Fmax"}
    connections = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                    c.get("endConnector")) for c in root.findall("ssd:System/ssd:Connections/ssd:Connection", ns)]
    assert connections == TWO_PLANES.links()
    for a, pa, b, pb in connections:
        assert kinds[(a, pa)] == "output" and kinds[(b, pb)] == "input"


def test_the_ssp_runs_in_fmpy_as_the_python_master(archive):
    """fmpy's SSP master (fmpy.ssp.simulation, with the SSD's own bindings) on the archive, 0.05 s
    from rest, against the Python master in fmpy's scheme (jacobi with the couplings 0 over the
    first step): the four AMB-station coordinates agree to 1e-9 m, the rotor lifts off both
    bearings."""
    rs = ssp.run_ssp(archive, H, 0.05)
    rz = run_loop(TWO_PLANES, H, 0.05, scheme="jacobi", zero_start=True)[1:]
    assert len(rs) == len(rz) == 1000
    assert np.allclose(rs["time"], rz["time"], rtol=0, atol=1e-12)
    assert two_planes.sensor_difference(rz, rs) < 1e-9
    for name in ("bearingA", "bearingB"):
        assert rs[f"{name}.active"][-1] == 0.0
        assert np.hypot(rs[f"{name}.x"][-1], rs[f"{name}.y"][-1]) < 0.05 * 3e-4
