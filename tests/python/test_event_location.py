"""docs/model.md section 7 row 13: contact onsets and losses are located inside fmi2DoStep, so their
times do not depend on the communication step (1e-9 s), and neither does the state at the end
(to the solver tolerance). Default parameters, drive.Omega = 857 rad/s, start x = 0.9 c:
a run with many impacts that settles into rub."""

import numpy as np
import pytest

from rotor_tools.fmpy_log import LogCapture, simulate
from rotor_tools.nominal import C
from rotor_tools.slave import Slave

STOP = 0.05
RTOL = 1e-10
START = {"rotor.x": 0.9 * C}
STATES = ["rotor.x", "rotor.y", "rotor.vx", "rotor.vy", "rotor.theta"]
EVENT_TOL = 1e-9   # s, docs/model.md row 13
# Two integrations that share no step differ by their global errors, which grow across the
# ~24 impacts: measured 1.3e-8 (1e-2 s) and 2.1e-8 (variable) at rtol 1e-10, 2e-6 / 7e-6 at
# 1e-8 and 2.7e-10 at 1e-12, i.e. ~200 rtol. Bound: 1000 rtol.
STATE_RTOL = 1000 * RTOL


def _fixed_step_run(fmu_dir, md, h, rtol=RTOL):
    capture = LogCapture()
    res = simulate(fmu_dir, capture, model_description=md, validate=False, start_time=0.0,
                   stop_time=STOP, output_interval=h, relative_tolerance=rtol,
                   start_values=START, output=STATES + ["contact.count"])
    assert res["time"][-1] == pytest.approx(STOP, abs=1e-12)
    final = np.array([res[n][-1] for n in STATES])
    return capture.events(), final, int(res["contact.count"][-1])


def _variable_step_run(fmu_dir, md):
    """Irregular steps (log-uniform 1e-5 .. 4e-3 s, fixed seed) driven through FMU2Slave."""
    slave = Slave(fmu_dir, md, "variable", logging_on=True)
    rng = np.random.default_rng(20240613)
    try:
        slave.start(START, tolerance=RTOL, stop_time=STOP)
        n_steps = 0
        while STOP - slave.time > 1e-12:
            h = min(10 ** rng.uniform(-5, np.log10(4e-3)), STOP - slave.time)
            slave.step(h)
            n_steps += 1
        final = slave.get(STATES)
        count = int(slave.get(["contact.count"])[0])
    finally:
        slave.close()
    return slave.logger.events(), final, count, n_steps


@pytest.fixture(scope="module")
def runs(fmu_dir, model_description):
    coarse = _fixed_step_run(fmu_dir, model_description, 1e-2)
    fine = _fixed_step_run(fmu_dir, model_description, 1e-4)
    events, final, count, n_steps = _variable_step_run(fmu_dir, model_description)
    assert n_steps > 30
    return {"1e-2": coarse, "1e-4": fine, "variable": (events, final, count)}


def test_many_contacts_logged(runs):
    events, _, count = runs["1e-4"]
    onsets = [t for kind, t in events if kind == "onset"]
    assert count >= 5 and len(onsets) == count, (count, events)
    # events alternate onset/loss, in time order
    kinds = [kind for kind, _ in events]
    assert kinds[0] == "onset" and all(a != b for a, b in zip(kinds, kinds[1:])), kinds
    times = [t for _, t in events]
    assert times == sorted(times)


@pytest.mark.parametrize("other", ["1e-2", "variable"])
def test_event_times_independent_of_communication_step(runs, other):
    ref_events, _, ref_count = runs["1e-4"]
    events, _, count = runs[other]
    assert count == ref_count
    assert [k for k, _ in events] == [k for k, _ in ref_events]
    diff = np.abs(np.array([t for _, t in events]) - np.array([t for _, t in ref_events]))
    print(f"{other}: {len(events)} events, max |Δt| = {diff.max():.3e} s")
    assert diff.max() <= EVENT_TOL


@pytest.mark.parametrize("other", ["1e-2", "variable"])
def test_final_state_independent_of_communication_step(runs, other):
    _, ref, _ = runs["1e-4"]
    _, final, _ = runs[other]
    # positions against c, velocities against the largest velocity, θ against itself
    scale = np.array([C, C, max(abs(ref[2]), abs(ref[3])), max(abs(ref[2]), abs(ref[3])),
                      abs(ref[4])])
    rel = np.abs(final - ref) / scale
    print(f"{other}: final state relative differences {rel}")
    assert rel.max() <= STATE_RTOL, rel


def test_step_independence_converges_with_tolerance(fmu_dir, model_description):
    """The differences above are the integrator's: at rtol 1e-12 the 1e-2 s and 1e-4 s runs
    agree to 1e-11 s in every event time (measured 1.0e-12) and 1e-9 in the final state
    (measured 2.7e-10), i.e. they shrink with the tolerance instead of hiding a step effect."""
    ev_a, final_a, _ = _fixed_step_run(fmu_dir, model_description, 1e-4, rtol=1e-12)
    ev_b, final_b, _ = _fixed_step_run(fmu_dir, model_description, 1e-2, rtol=1e-12)
    assert [k for k, _ in ev_a] == [k for k, _ in ev_b]
    assert np.abs(np.array([t for _, t in ev_a]) - np.array([t for _, t in ev_b])).max() <= 1e-11
    v = max(abs(final_a[2]), abs(final_a[3]))
    scale = np.array([C, C, v, v, abs(final_a[4])])
    assert (np.abs(final_a - final_b) / scale).max() <= 1e-9
