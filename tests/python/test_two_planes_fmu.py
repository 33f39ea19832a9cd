"""The RotorTwoBearings FMU (out/RotorTwoBearings.fmu, built by scripts/build-fmu.sh) through
fmpy: both archives validate and declare Co-Simulation and Model Exchange, the default
experiment runs in Co-Simulation, and fmpy's Model Exchange (CVode) reproduces Co-Simulation on
a drop (docs/two-planes.md section 8)."""

import os
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from rotor_tools.paths import OUT

FMU = Path(os.environ.get("ROTOR_TWO_BEARINGS_FMU", OUT / "RotorTwoBearings.fmu"))


@pytest.fixture(scope="module")
def two_planes_path() -> Path:
    if not FMU.is_file():
        pytest.fail(f"{FMU} is missing: run scripts/build-fmu.sh first")
    return FMU


def test_the_archive_validates(two_planes_path):
    assert validate_fmu(str(two_planes_path)) == []
    md = read_model_description(str(two_planes_path))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None and md.modelExchange is not None
    assert md.coSimulation.canInterpolateInputs
    assert md.coSimulation.maxOutputDerivativeOrder == 1
    names = {v.name for v in md.modelVariables}
    for name in ["rotor.x", "rotor.betaY", "ambA.active", "ambB.Fy", "bearingA.count",
                 "bearingB.energy.friction", "contact.law", "solver.rtol", "bearingA.slip",
                 "bearingB.whirlRatio", "energy.contactDamping", "der(rotor.wX)",
                 "bearingA.backward", "bearingB.backwardTime", "energy.mechanical",
                 "energy.balanceResidual", "amb.actuator", "amb.forceLaw", "ambA.ka",
                 "ambB.slewRate", "ambA.ix", "ambB.iy", "ambA.saturated"]:
        assert name in names, name
    # The continuous states (docs/two-planes.md sections 8 and 11): the 24 of the physics
    # (rotor, each bearing's mount and race, the spin, the AMBs' control currents) and the 11
    # energies (one per quadrature, in its order), each with its der(x); one event indicator
    # per event function (five per bearing: gap, Hunt-Crossley clamp, slip, stick, whirl; two
    # per actuator axis: command and slew clamp).
    states = [d.variable.derivative.name for d in md.derivatives]
    assert len(states) == 35, states
    assert states[9:24] == [f"bearing{k}.{s}" for k in "AB"
                            for s in ["mount.x", "mount.y", "mount.vx", "mount.vy",
                                      "race.omega"]] + ["rotor.Omega"] + [
        f"amb{k}.current{a}" for k in "AB" for a in "XY"], states
    assert states[24:] == [
        "bearingA.energy.friction", "bearingB.energy.friction",
        "bearingA.energy.contactDamping", "bearingB.energy.contactDamping",
        "bearingA.energy.mountDamping", "bearingB.energy.mountDamping",
        "bearingA.energy.raceDrag", "bearingB.energy.raceDrag",
        "energy.ambDamping", "energy.ambInput", "energy.drive"], states
    assert md.numberOfEventIndicators == 18


def test_the_bearing_outputs_depend_on_their_mount(two_planes_path):
    """ModelStructure (docs/two-planes.md section 8): the offset of a bearing's station to its
    centre moves with a compliant mount, so bearingA.x lists bearingA.mount.x (and not
    bearingB's), the slip bearingA.race.omega and the spin rotor.Omega, bearingA.backward the
    whirl's states; energy.mechanical every physics state but the control currents (E has no
    actuator term, docs/two-planes.md section 11), energy.balanceResidual the energies too;
    ambA.saturated its commands and currents."""
    md = read_model_description(str(two_planes_path))
    deps = {o.variable.name: {d.name for d in (o.dependencies or [])} for o in md.outputs}
    assert {"rotor.x", "rotor.betaY", "bearingA.mount.x"} <= deps["bearingA.x"]
    assert "bearingB.mount.x" not in deps["bearingA.x"]
    assert {"bearingB.mount.y", "bearingB.mount.vy"} <= deps["bearingB.N"]
    assert {"bearingA.race.omega", "rotor.Omega", "drive.Omega"} <= deps["bearingA.slip"]
    assert {"rotor.Omega", "bearingA.mount.vx"} <= deps["bearingA.backward"]
    states = {d.variable.derivative.name for d in md.derivatives}
    currents = {f"amb{k}.current{a}" for k in "AB" for a in "XY"}
    physics = {s for s in states if "energy" not in s} - currents
    assert physics <= deps["energy.mechanical"]
    assert not currents & deps["energy.mechanical"]
    assert deps["ambA.saturated"] == {"ambA.ix", "ambA.iy", "ambA.currentX", "ambA.currentY"}
    assert states - currents <= deps["energy.balanceResidual"]


def test_the_default_experiment_runs_in_co_simulation(two_planes_path):
    result = simulate_fmu(
        str(two_planes_path),
        fmi_type="CoSimulation",
        output=["rotor.x", "rotor.y", "bearingA.count", "bearingB.N"],
    )
    assert result["time"][-1] == pytest.approx(0.2)
    assert np.all(np.isfinite(result["rotor.x"]))
    # The unbalance orbit with the AMBs on: the rotor moves.
    assert np.max(np.abs(result["rotor.x"])) > 1e-7
    assert np.all(np.isfinite(result["bearingB.N"]))


def test_a_drop_with_the_ambs_off_touches_both_bearings(two_planes_path):
    result = simulate_fmu(
        str(two_planes_path),
        fmi_type="CoSimulation",
        stop_time=0.05,
        start_values={"gravity": 9.81, "ambA.active": False, "ambB.active": False},
        output=["rotor.y", "bearingA.count", "bearingB.count"],
    )
    assert result["bearingA.count"][-1] >= 1
    assert result["bearingB.count"][-1] >= 1


def test_the_fmi3_archive_validates():
    fmu3 = OUT / "fmi3" / "RotorTwoBearings.fmu"
    if not fmu3.is_file():
        pytest.fail(f"{fmu3} is missing: run scripts/build-fmu.sh first")
    assert validate_fmu(str(fmu3)) == []
    md = read_model_description(str(fmu3))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.modelExchange is not None
    assert md.coSimulation.hasEventMode
    result = simulate_fmu(str(fmu3), fmi_type="CoSimulation", stop_time=0.01,
                          output=["rotor.x"])
    assert np.all(np.isfinite(result["rotor.x"]))
    result = simulate_fmu(str(fmu3), fmi_type="ModelExchange", solver="CVode", stop_time=0.01,
                          output=["rotor.x"])
    assert np.all(np.isfinite(result["rotor.x"]))


# The tilted drop of fmu/rotor_two_bearings/tests/fmi3_abi.rs: gravity, both AMBs off, the axis
# tilted by beta_y = 1e-3 rad, so that the two bearings' contacts differ. 30 ms: several
# onsets in each bearing.
DROP = {"gravity": 9.81, "ambA.active": False, "ambB.active": False, "rotor.betaY": 1e-3}
DROP_STOP = 0.03
CS_RTOL = 1e-10
ME_RTOL = 1e-9
STATE_TOL = 1e-5     # of c (rotor.x, rotor.y) and of c / arm (rotor.betaX, rotor.betaY)
ENERGY_RTOL = 3e-6
C = 3e-4          # both clearances (m)
ARM = 0.12        # the bearings' stations |z| (m)
DROP_STATES = ["rotor.x", "rotor.y", "rotor.betaX", "rotor.betaY"]
AXIS_SCALE = {"rotor.x": C, "rotor.y": C, "rotor.betaX": C / ARM, "rotor.betaY": C / ARM}
DROP_OUTPUTS = DROP_STATES + ["bearingA.count", "bearingB.count", "bearingA.energy.friction",
                              "bearingB.energy.friction", "energy.friction"]


def cs_and_me(path, **common):
    """fmpy Co-Simulation at solver.rtol 1e-10 (its events located by the FMU's integrator)
    and fmpy Model Exchange with CVode at rtol 1e-9 (root finding on the event indicators),
    on the same 1e-4 s output grid."""
    common = dict(output_interval=1e-4, **common)
    # fmi2SetupExperiment's tolerance tightens solver.rtol (docs/two-planes.md section 8)
    cs = simulate_fmu(str(path), fmi_type="CoSimulation", relative_tolerance=CS_RTOL, **common)
    me = simulate_fmu(str(path), fmi_type="ModelExchange", solver="CVode",
                      relative_tolerance=ME_RTOL, **common)
    return cs, me


def worst_differences(cs, me, scale):
    """The largest |ME - CS| of each output on the CS grid (ME interpolated), over its scale."""
    return {name: float(np.max(np.abs(np.interp(cs["time"], me["time"], me[name]) - cs[name]))
                        / s) for name, s in scale.items()}


def assert_same_onsets(cs, me, at_least):
    for name in ("bearingA.count", "bearingB.count"):
        assert int(cs[name][-1]) >= at_least, name
        assert int(me[name][-1]) == int(cs[name][-1]), name


@pytest.fixture(scope="module")
def drop_runs(two_planes_path):
    return cs_and_me(two_planes_path, stop_time=DROP_STOP, output=DROP_OUTPUTS,
                     start_values=DROP)


def test_model_exchange_and_co_simulation_agree_on_a_drop(drop_runs):
    """The same contacts in both interfaces (the onset counts of each bearing at the end), the
    axis at the mass centre's plane and the tilts on the output grid to STATE_TOL of c and of
    c / arm, and the friction heats to ENERGY_RTOL. Measured (fmpy 0.3.32, this FMU; printed
    with -s): the same onsets; positions 1.3e-6 of c, tilts 2.3e-6 of c/arm; heats 8.7e-7
    relative (with the whirl indicators CVode stops at the whirl switches too: before them
    4.9e-7, 1.2e-6, 2.9e-7). The bounds are four to ten times those, as RotorAuxBearing's
    test_model_exchange.py (STATE_TOL 1e-5 against its measured 1.4e-6): the differences are
    CVode's global error at rtol 1e-9 after the impacts."""
    cs, me = drop_runs
    assert me["time"][-1] == pytest.approx(DROP_STOP, abs=1e-12)
    assert_same_onsets(cs, me, 2)
    worst = worst_differences(cs, me, AXIS_SCALE)
    print("two-plane ME vs CS, largest differences (of c, c/arm):", worst)
    for name, deviation in worst.items():
        assert deviation < STATE_TOL, f"{name}: {deviation:.3e}"
    heats = {name: float(abs(me[name][-1] / cs[name][-1] - 1.0))
             for name in ("bearingA.energy.friction", "bearingB.energy.friction")}
    print("two-plane ME vs CS, friction heats (relative):", heats)
    for name in ("bearingA.energy.friction", "bearingB.energy.friction", "energy.friction"):
        assert cs[name][-1] > 0.0, name
        assert me[name][-1] == pytest.approx(cs[name][-1], rel=ENERGY_RTOL), name
    assert cs["energy.friction"][-1] == pytest.approx(
        cs["bearingA.energy.friction"][-1] + cs["bearingB.energy.friction"][-1], rel=1e-15)



# Current-driven AMBs (docs/two-planes.md section 11): amb.actuator = currents, no controller,
# current commands set from the start: AMB A's x command 10 A (it slews at S, then is clamped
# to i_lim = 2.5 A), AMB B's y command -2 A (it slews, then follows the loop), AMB A's y 1 A
# (free). The unstable actuators pull the rotor into both bearings.
CURRENTS = {"amb.actuator": 2, "ambA.ix": 10.0, "ambB.iy": -2.0, "ambA.iy": 1.0}
CURRENTS_STOP = 0.02
CURRENTS_OUTPUTS = DROP_STATES + ["ambA.currentX", "ambA.currentY", "ambB.currentY",
                                  "ambA.saturated", "ambB.saturated", "bearingA.count",
                                  "bearingB.count", "energy.ambInput"]


CURRENTS_SCALE = {**AXIS_SCALE, "ambA.currentX": 2.5, "ambB.currentY": 2.5}


def test_model_exchange_and_co_simulation_agree_with_current_driven_ambs(two_planes_path):
    """The drop comparison's tolerances with the actuators (their clamp switches located by
    the FMU's integrator in Co-Simulation, by CVode's root finding on the eight actuator
    indicators in Model Exchange): the same onsets, positions and tilts to STATE_TOL of c and
    c / arm, the control currents to STATE_TOL of i_lim, the same saturation on the grid, and
    the actuators' work energy.ambInput to ENERGY_RTOL."""
    cs, me = cs_and_me(two_planes_path, stop_time=CURRENTS_STOP, output=CURRENTS_OUTPUTS,
                       start_values=CURRENTS)
    assert me["time"][-1] == pytest.approx(CURRENTS_STOP, abs=1e-12)
    # The current limit: AMB A's x current ends at i_lim = min(i0, iMax - i0) = 2.5 A, held.
    assert cs["ambA.currentX"][-1] == pytest.approx(2.5, rel=1e-9)
    assert cs["ambA.saturated"][-1] and not cs["ambB.saturated"][-1]
    assert cs["ambB.saturated"][0]  # slewing at the start, until (2 - S / omega_a) / S = 27 us
    assert_same_onsets(cs, me, 1)
    worst = worst_differences(cs, me, {**CURRENTS_SCALE, "ambA.currentY": 2.5})
    print("two-plane currents ME vs CS, largest differences (of c, c/arm, i_lim):", worst)
    for name, deviation in worst.items():
        assert deviation < STATE_TOL, f"{name}: {deviation:.3e}"
    for name in ("ambA.saturated", "ambB.saturated"):
        on_grid = np.interp(cs["time"], me["time"], me[name].astype(float)) > 0.5
        assert np.array_equal(on_grid[1:], cs[name][1:].astype(bool)), name
    assert cs["energy.ambInput"][-1] != 0.0
    assert me["energy.ambInput"][-1] == pytest.approx(cs["energy.ambInput"][-1], rel=ENERGY_RTOL)


# A command staircase (steps at the 1e-4 s output grid's points, so that Co-Simulation holds
# each exactly and fmpy's Model Exchange stops at it as an input event, setting the input
# outside event mode too): AMB A's x command 0, 2, 4, ... A every 2 ms (the first step slews
# at S, from 4 A on it is clamped to i_lim = 2.5 A), AMB B's y command the same negated.
STAIRS_STOP = 0.02


def staircase(stop, step, period, names_signs):
    """An fmpy input table: each column steps by sign * step every period (two rows at each
    step's time: fmpy's input event)."""
    times = np.arange(0.0, stop + period / 2, period)
    rows = []
    for k, t in enumerate(times):
        for level in ([k - 1, k] if k > 0 else [0]):
            rows.append((t, *[sign * step * level for _, sign in names_signs]))
    dtype = [("time", np.float64)] + [(name, np.float64) for name, _ in names_signs]
    return np.array(rows, dtype=dtype)


def test_model_exchange_and_co_simulation_agree_on_a_command_staircase(two_planes_path):
    """As the test above with the commands as fmpy inputs: positions and tilts to STATE_TOL of
    c and c / arm, the currents to STATE_TOL of i_lim (measured before the Model Exchange
    modes were kept out of continuous-time input changes: 1.9e-5 of i_lim, the modes
    re-derived at a stale point)."""
    commands = staircase(STAIRS_STOP, 2.0, 2e-3, [("ambA.ix", 1.0), ("ambB.iy", -1.0)])
    cs, me = cs_and_me(two_planes_path, stop_time=STAIRS_STOP, output=CURRENTS_OUTPUTS,
                       start_values={"amb.actuator": 2}, input=commands)
    assert cs["ambA.saturated"].any() and not cs["ambA.saturated"].all()
    assert cs["ambA.currentX"][-1] == pytest.approx(2.5, rel=1e-9)
    assert cs["ambB.currentY"][-1] == pytest.approx(-2.5, rel=1e-9)
    assert_same_onsets(cs, me, 1)
    worst = worst_differences(cs, me, CURRENTS_SCALE)
    print("two-plane command staircase ME vs CS, largest differences:", worst)
    for name, deviation in worst.items():
        assert deviation < STATE_TOL, f"{name}: {deviation:.3e}"
    assert me["energy.ambInput"][-1] == pytest.approx(cs["energy.ambInput"][-1], rel=ENERGY_RTOL)
