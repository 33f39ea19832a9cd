"""Shared fixtures: the packaged FMU built by scripts/build-fmu.sh, extracted once per session.

ROTOR_AUX_BEARING_FMU=/path/to/other.fmu runs the suite on another archive. The helpers are
the rotor_tools package (python/, installed into .venv by scripts/setup.sh)."""

import os
from pathlib import Path

import pytest

# Before any FMU is instantiated: the one process-wide logger behind fmpy's printf proxy.
import rotor_tools.fmpy_log  # noqa: F401
from rotor_tools.paths import ROTOR_FMU

FMU = Path(os.environ.get("ROTOR_AUX_BEARING_FMU", ROTOR_FMU))


@pytest.fixture(scope="session")
def fmu_path() -> Path:
    if not FMU.is_file():
        pytest.fail(f"{FMU} is missing: run scripts/build-fmu.sh first")
    return FMU


@pytest.fixture(scope="session")
def fmu_dir(fmu_path, tmp_path_factory) -> Path:
    """The archive extracted once (fmpy accepts an extracted directory as its `filename`)."""
    from fmpy import extract

    return Path(extract(str(fmu_path), unzipdir=str(tmp_path_factory.mktemp("fmu"))))


@pytest.fixture(scope="session")
def model_description(fmu_path):
    from fmpy import read_model_description

    return read_model_description(str(fmu_path), validate=False)
