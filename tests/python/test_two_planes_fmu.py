"""The RotorTwoBearings FMU (out/RotorTwoBearings.fmu, built by scripts/build-fmu.sh) through
fmpy: its FMI 2.0 archive validates, and its default experiment runs in Co-Simulation
(docs/two-planes.md, "The FMU")."""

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
    assert md.coSimulation is not None and md.modelExchange is None
    names = {v.name for v in md.modelVariables}
    for name in ["rotor.x", "rotor.betaY", "ambA.active", "ambB.Fy", "bearingA.count",
                 "bearingB.energy.friction", "contact.law", "solver.rtol"]:
        assert name in names, name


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
    result = simulate_fmu(str(fmu3), fmi_type="CoSimulation", stop_time=0.01,
                          output=["rotor.x"])
    assert np.all(np.isfinite(result["rotor.x"]))
