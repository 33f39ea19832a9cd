"""The Dask engine survives a worker's death (docs/ensembles.md, "Running on a cluster"): a real
`dask scheduler` and two `dask worker` processes on localhost, a few hundred short cases through
--scheduler, one worker SIGKILLed while it runs a batch. The scheduler runs the lost batch again
on the other worker; the store holds every case exactly once, and the rows equal those of a
LocalCluster run of the same file, row for row."""

import os
import signal
import socket
import subprocess
import sys
import threading
import time

import pytest

from rotor_tools.ensemble import engine, spec as spec_mod, store

FILE = """
model = "RotorAuxBearing"
count = 300
seed = 99
outputs = ["contact.count", "contact.Nmax", "energy.friction", "rotor.x", "rotor.y"]

[run]
stop = 0.02
step = 1e-4
fail = 0.002

[base]
"gravity" = 9.81
"drive.Omega" = 1285.30
"race.motion" = "fixed"

[draw."rotor.theta"]
uniform = [0.0, 6.283185307179586]

[draw."contact.mu"]
normal = [0.015, 0.002]
"""
BATCH = 4


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port, process, timeout=60):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            pytest.fail(f"the scheduler exited with {process.returncode}")
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    pytest.fail(f"no scheduler on port {port} after {timeout} s")


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two single-threaded workers without nannies (a SIGKILL kills the worker
    itself), stopped in the end whatever happened."""
    port = free_port()
    processes = {}
    logs = []

    def start(name, *args):
        log = open(tmp_path / f"{name}.log", "w")
        logs.append(log)
        processes[name] = subprocess.Popen([sys.executable, "-m", "dask", *args],
                                           stdout=log, stderr=subprocess.STDOUT)

    try:
        start("scheduler", "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard",
              "--dashboard-address", "127.0.0.1:0")
        wait_for_port(port, processes["scheduler"])
        for name in ("w0", "w1"):
            start(name, "worker", f"tcp://127.0.0.1:{port}", "--host", "127.0.0.1", "--nthreads", "1",
                  "--no-nanny", "--no-dashboard", "--dashboard-address", "127.0.0.1:0", "--name", name)
        yield f"tcp://127.0.0.1:{port}", processes
    finally:
        for name in ("w0", "w1", "scheduler"):
            p = processes.get(name)
            if p is not None and p.poll() is None:
                p.terminate()
        for p in processes.values():
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        for log in logs:
            log.close()


def rows_of(directory):
    return sorted(store.read(directory)[1], key=lambda r: int(r["case"]))


def test_a_killed_worker_loses_no_case_and_duplicates_none(cluster, model_description, fmu_path, tmp_path):
    from distributed import Client

    spec = spec_mod.parse(FILE, model_description)
    # The reference: the same file on a LocalCluster (before the external workers compute, so
    # that no more than two workers run at a time).
    reference = tmp_path / "localcluster"
    engine.run_dask(spec, fmu_path, reference, workers=2, batch=BATCH, progress=False)

    address, processes = cluster
    out = tmp_path / "scheduler"
    client = Client(address, timeout="60s")
    try:
        client.wait_for_workers(2, timeout=60)
        w0 = next(addr for addr, info in client.scheduler_info()["workers"].items()
                  if info["name"] == "w0")
        outcome = {}

        def run():
            try:
                outcome["result"] = engine.run_dask(spec, fmu_path, out, client=client, batch=BATCH,
                                                    progress=False)
            except BaseException as e:  # noqa: BLE001: re-raised in the test's thread
                outcome["error"] = e

        runner = threading.Thread(target=run)
        runner.start()
        # Kill w0 once a fifth of the cases are in and while it is running a batch.
        deadline = time.monotonic() + 120
        killed_at = None
        while time.monotonic() < deadline and runner.is_alive():
            done = len(store.read(out)[1]) if (out / "cases.csv").exists() else 0
            if done >= spec.total // 5 and client.processing(workers=[w0]).get(w0):
                os.kill(processes["w0"].pid, signal.SIGKILL)
                killed_at = done
                break
            time.sleep(0.05)
        runner.join(timeout=180)
        assert not runner.is_alive(), "the run did not finish after the worker died"
        if "error" in outcome:
            raise outcome["error"]
    finally:
        client.close()

    assert killed_at is not None and killed_at < spec.total, "w0 was not killed mid-run"
    assert processes["w0"].wait(timeout=10) == -signal.SIGKILL
    rows = store.read(out)[1]
    cases = [int(r["case"]) for r in rows]
    assert len(cases) == len(set(cases)) == spec.total  # every case exactly once
    assert sorted(cases) == list(range(spec.total))
    assert all(r["error"] == "" for r in rows)
    assert rows_of(out) == rows_of(reference)  # row for row, field for field
