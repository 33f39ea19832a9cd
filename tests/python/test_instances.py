"""docs/fmi-conformance.md, instantiation: many instances in one process, on different threads, with no global
mutable state. Two FMU2Slave instances of the same extracted archive must give bit-identical
outputs to one instance alone, stepped alternately or on two Python threads (fmpy's ctypes
calls release the GIL, so the threads really run the FMU concurrently)."""

import threading

import numpy as np

from rotor_tools.fmi import real_outputs
from rotor_tools.nominal import C
from rotor_tools.slave import Slave

H = 2e-4
N_STEPS = 150  # 0.03 s: several impacts from x0 = 0.9 c
CASES = [  # two different trajectories, so a shared state would show
    {"rotor.x": 0.9 * C},
    {"rotor.y": -0.8 * C, "rotor.vx": 0.05},
]


def _new(fmu_dir, md, name, start):
    slave = Slave(fmu_dir, md, name)
    slave.start(start, tolerance=1e-9, stop_time=N_STEPS * H)
    return slave


def _record(slave, names):
    return slave.get(names)


def _alone(fmu_dir, md, start, names):
    slave = _new(fmu_dir, md, "alone", start)
    rows = [_record(slave, names)]
    for _ in range(N_STEPS):
        slave.step(H)
        rows.append(_record(slave, names))
    slave.close()
    return np.array(rows)


def _names(md):
    return real_outputs(md) + ["contact.count", "contact.active"]


def test_two_instances_stepped_alternately(fmu_dir, model_description):
    names = _names(model_description)
    reference = [_alone(fmu_dir, model_description, s, names) for s in CASES]
    assert reference[0][-1, names.index("contact.count")] >= 2
    slaves = [_new(fmu_dir, model_description, f"alt{i}", s) for i, s in enumerate(CASES)]
    rows = [[_record(s, names)] for s in slaves]
    for _ in range(N_STEPS):
        for s, r in zip(slaves, rows):
            s.step(H)
            r.append(_record(s, names))
    for s in slaves:
        s.close()
    for ref, got in zip(reference, rows):
        np.testing.assert_array_equal(np.array(got), ref)  # bit-identical


def test_two_instances_on_two_threads(fmu_dir, model_description):
    names = _names(model_description)
    reference = [_alone(fmu_dir, model_description, s, names) for s in CASES]
    results = [None, None]
    errors = []
    barrier = threading.Barrier(2)

    def work(i):
        try:
            slave = _new(fmu_dir, model_description, f"thread{i}", CASES[i])
            barrier.wait()
            rows = [_record(slave, names)]
            for _ in range(N_STEPS):
                slave.step(H)
                rows.append(_record(slave, names))
            slave.close()
            results[i] = np.array(rows)
        except Exception as exc:  # surfaced in the main thread
            errors.append(exc)
            barrier.abort()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join(timeout=60)
    assert not errors, errors
    for ref, got in zip(reference, results):
        np.testing.assert_array_equal(got, ref)
