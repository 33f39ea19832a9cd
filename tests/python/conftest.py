"""Shared fixtures: the packaged FMUs built by scripts/build-fmu.sh (FMI 2.0 in out/, FMI 3.0 in
out/fmi3/), extracted once per session.

ROTOR_AUX_BEARING_FMU=/path/to/other.fmu runs the suite on another archive (and
ROTOR_AUX_BEARING_FMU3, AMB_CONTROLLER_FMU3, AMB_CONTROLLER_FMU the FMI 3.0 tests). The helpers
are the rotor_tools package (python/, installed into .venv by scripts/setup.sh)."""

import os
from pathlib import Path

import pytest

# Before any FMU is instantiated: the one process-wide logger behind fmpy's printf proxy.
import rotor_tools.fmpy_log  # noqa: F401
from rotor_tools.paths import CONTROLLER_FMU, CONTROLLER_FMU3, ROTOR_FMU, ROTOR_FMU3

FMU = Path(os.environ.get("ROTOR_AUX_BEARING_FMU", ROTOR_FMU))
FMU3 = Path(os.environ.get("ROTOR_AUX_BEARING_FMU3", ROTOR_FMU3))
CONTROLLER3 = Path(os.environ.get("AMB_CONTROLLER_FMU3", CONTROLLER_FMU3))
CONTROLLER2 = Path(os.environ.get("AMB_CONTROLLER_FMU", CONTROLLER_FMU))


def _existing(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/build-fmu.sh first")
    return path


def _extract(path: Path, factory, name: str) -> Path:
    """The archive extracted once (fmpy accepts an extracted directory as its `filename`)."""
    from fmpy import extract

    return Path(extract(str(path), unzipdir=str(factory.mktemp(name))))


def _description(path: Path):
    from fmpy import read_model_description

    return read_model_description(str(path), validate=False)


def _archive(path: Path, name: str):
    """The session fixtures `<name>_path` (the archive, which must exist) and `<name>_dir` (the
    archive extracted once)."""

    @pytest.fixture(scope="session", name=f"{name}_path")
    def archive_path() -> Path:
        return _existing(path)

    @pytest.fixture(scope="session", name=f"{name}_dir")
    def archive_dir(tmp_path_factory) -> Path:
        return _extract(_existing(path), tmp_path_factory, name)

    return archive_path, archive_dir


fmu_path, fmu_dir = _archive(FMU, "fmu")
fmu3_path, fmu3_dir = _archive(FMU3, "fmu3")
controller3_path, controller3_dir = _archive(CONTROLLER3, "controller3")
controller2_path, controller2_dir = _archive(CONTROLLER2, "controller2")


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return _description(fmu_path)


@pytest.fixture(scope="session")
def md3(fmu3_path):
    return _description(fmu3_path)
