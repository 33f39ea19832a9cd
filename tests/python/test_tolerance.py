"""Issue 10 item 3: the tolerance an importer passes to fmi2SetupExperiment only tightens
solver.rtol (the FMU integrates with the smaller of the two), never loosens it. OMSimulator
passes 1e-4 by default; with that value taken as is, the contacts would be located about four
orders of magnitude more coarsely than solver.rtol = 1e-8 asks for. Start: the rotor pressed
into the bearing (rotor.x = c + 0.1 µm), so the run begins in contact and bounces."""

import numpy as np
import pytest

from rotor_tools.fmpy_log import LogCapture, simulate
from rotor_tools.nominal import C

STOP = 0.02
START = {"rotor.x": C + 1e-7}
STATES = ["rotor.x", "rotor.y", "rotor.vx", "rotor.vy"]
POSITION_TOL = 1e-9  # m (the brief: contact onsets and positions to 1e-9 m)
ONSET_TOL = 1e-9  # s


def _run(fmu_dir, md, tolerance):
    capture = LogCapture()
    res = simulate(fmu_dir, capture, model_description=md, validate=False, start_time=0.0,
                   stop_time=STOP, output_interval=1e-4, relative_tolerance=tolerance,
                   start_values=START, output=STATES + ["contact.count", "contact.active"])
    return res, capture


@pytest.fixture(scope="module")
def runs(fmu_dir, model_description):
    return {tol: _run(fmu_dir, model_description, tol) for tol in (None, 1e-4)}


def test_the_run_starts_in_contact_and_has_contacts(runs):
    res, capture = runs[None]
    assert res["contact.active"][0]
    assert res["contact.count"][-1] >= 2, res["contact.count"][-1]
    assert len([e for e in capture.events() if e[0] == "onset"]) >= 2


def test_a_loose_experiment_tolerance_gives_the_same_trajectory(runs):
    (ref, ref_log), (loose, loose_log) = runs[None], runs[1e-4]
    ref_onsets = [t for kind, t in ref_log.events() if kind == "onset"]
    onsets = [t for kind, t in loose_log.events() if kind == "onset"]
    assert len(onsets) == len(ref_onsets)
    assert np.max(np.abs(np.array(onsets) - np.array(ref_onsets))) <= ONSET_TOL
    for name in ["rotor.x", "rotor.y"]:
        diff = np.max(np.abs(loose[name] - ref[name]))
        assert diff <= POSITION_TOL, (name, diff)
    assert np.array_equal(loose["contact.count"], ref["contact.count"])


def test_the_tolerance_in_use_is_logged_at_initialization(runs):
    for tolerance, (_, capture) in runs.items():
        messages = [m for _, category, m in capture.records
                    if category == "logEvents" and m.startswith("fmi2ExitInitializationMode")]
        assert len(messages) == 1, capture.records[:5]
        assert "relative tolerance 1e-8" in messages[0], messages
        if tolerance is not None:
            assert "does not loosen" in messages[0], messages
