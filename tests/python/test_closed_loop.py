"""The closed loop RotorAuxBearing + AmbController (docs/closed-loop.md), on short horizons:
the controller FMU's archive and checks, levitation, touchdown after tFail, the Python loop
against the FMU container (the SSP archive: test_ssp.py)."""

import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from rotor_tools import closed_loop as cl
from rotor_tools.closed_loop import container

H = 5e-5  # the system's default communication step
C = 3e-4  # clearance (rotor default)


@pytest.fixture(scope="module", autouse=True)
def fmus():
    for fmu in (cl.ROTOR_FMU, cl.CONTROLLER_FMU):
        if not fmu.is_file():
            pytest.fail(f"{fmu} is missing: run scripts/build-fmu.sh")


def test_controller_archive_and_checks():
    from fmpy import read_model_description

    with zipfile.ZipFile(cl.CONTROLLER_FMU) as z:
        names = set(z.namelist())
        html = z.read("documentation/index.html").decode()
    assert {"modelDescription.xml", "binaries/linux64/AmbController.so",
            "documentation/index.html", "documentation/licenses/LICENSE.txt"} <= names
    md = read_model_description(str(cl.CONTROLLER_FMU), validate=True)
    assert md.coSimulation.modelIdentifier == "AmbController"
    for v in md.modelVariables:
        assert f"<code>{v.name}</code>" in html, v.name
    fmpy_validate = subprocess.run([str(Path(sys.executable).with_name("fmpy")), "validate",
                                    str(cl.CONTROLLER_FMU)], capture_output=True, text=True)
    assert fmpy_validate.returncode == 0 and "No problems found" in fmpy_validate.stdout, fmpy_validate.stdout
    fmutool = Path(sys.executable).with_name("fmutool")
    check = subprocess.run([str(fmutool), "-input", str(cl.CONTROLLER_FMU), "-check"],
                           capture_output=True, text=True)
    out = check.stdout + check.stderr
    assert check.returncode == 0 and "compliant with FMI-2.0" in out and "ERROR" not in out, out


def test_levitation_lifts_off_and_centres():
    """From rest on the bearing (y = -(c + static penetration)) the rotor lifts off within
    1 ms and is centred to 0.01 c over [0.08 s, 0.1 s] (before the speed ramp)."""
    r = cl.run_python_loop(H, 0.1)
    f = cl.figures(r, cl.model_defaults(cl.CONTROLLER_FMU), C, t_centred=0.08)
    assert r["rotor.y"][0] < -C and r["contact.active"][0] == 1.0
    assert f.lift_off_time < 1e-3
    assert f.contacts_before_fail == 0
    assert f.centred_radius < 0.01
    weight = 3.36 * 9.81
    assert abs(r["amb.forceY"][-1] - weight) < 0.01 * weight, "the integral carries the weight"


def test_power_loss_drops_the_spinning_rotor_into_the_bearing():
    """tFail = 0.05 s at Omega = 857 rad/s: the force drops to 0, the rotor touches down
    (contact onsets, a normal force of the order of its impact) and whirls in contact."""
    ctrl = {"tFail": 0.05, "drive.OmegaStart": 857.0, "drive.OmegaEnd": 857.0}
    r = cl.run_python_loop(H, 0.12, controller=ctrl)
    f = cl.figures(r, dict(cl.model_defaults(cl.CONTROLLER_FMU), **ctrl), C, t_centred=0.04)
    after = r["time"] > 0.05 + H
    assert np.all(r["amb.forceX"][after] == 0.0) and np.all(r["amb.forceY"][after] == 0.0)
    assert f.contacts_before_fail == 0
    assert f.contacts_after_fail >= 1 and 0.05 < f.touchdown_time < 0.06
    assert f.nmax_after_fail > 3.36 * 9.81
    in_contact = after & (r["contact.active"] > 0.5)
    assert np.any(r["whirl.ratio"][in_contact] != 0.0)


def test_python_loop_and_container_agree(tmp_path):
    """The FMU container (fmucontainer, parallel scheduling) against the Python loop, 0.15 s.
    Same scheme (jacobi): the same arithmetic, so equal to 1e-9 m (the time grids differ by
    round-off). Python's own scheme (gauss-seidel, no delay): the container's controller sees
    positions one step older; the difference is first order in h (0.54 c, 0.26 c, 0.13 c at
    h = 1e-4, 5e-5, 2.5e-5 over the lift-off, docs/communication-step.md), so at h = 5e-5 it
    stays below 0.3 c, and both centre: at 0.15 s they differ by < 0.01 c."""
    built = container.build(step=H, out=tmp_path / "RotorWithController.fmu")
    rc = cl.run_container(H, 0.15, container_fmu=built)
    rj = cl.run_python_loop(H, 0.15, scheme="jacobi")
    rg = cl.run_python_loop(H, 0.15, scheme="gauss-seidel")
    assert len(rc) == len(rj) == len(rg) == 3001
    for name in ("rotor.x", "rotor.y"):
        assert cl.max_difference(rj, rc, name) < 1e-9, name
    assert cl.max_difference(rj, rc, "amb.forceY") < 1e-6
    dr = np.hypot(rg["rotor.x"] - rc["rotor.x"], rg["rotor.y"] - rc["rotor.y"]) / C
    assert dr.max() < 0.3
    assert dr[-1] < 0.01
