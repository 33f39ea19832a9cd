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

FILE = spec_mod.drop_file(300, seed=99, stop=0.02, fail=0.002, race="fixed",
                          outputs=("contact.count", "contact.Nmax", "energy.friction", "rotor.x", "rotor.y"))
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


# `python -m dask` with modules hidden: the editable install's finder dropped from sys.meta_path
# (no rotor_tools) and sys.modules[name] = None for each name of argv[1] (import fails).
HIDING = ("import sys; "
          "sys.meta_path[:] = [f for f in sys.meta_path if getattr(f, '__name__', '') != '_EditableFinder'] "
          "if sys.argv[1] != '-' else sys.meta_path; "
          "[sys.modules.__setitem__(m, None) for m in sys.argv.pop(1).split(',') if m not in ('', '-')]; "
          "sys.argv[0] = 'dask'; from dask.cli import run_cli; run_cli()")


class Cluster:
    """A scheduler on a free localhost port and single-threaded workers without nannies (a
    SIGKILL kills the worker itself), all stopped by stop()."""

    def __init__(self, tmp_path, env=None):
        self.tmp_path = tmp_path
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.processes = {}
        self.logs = []
        self.env = {**os.environ, **(env or {})}
        self._start("scheduler", "-", "scheduler", "--host", "127.0.0.1", "--port", str(self.port),
                    "--no-dashboard", "--dashboard-address", "127.0.0.1:0")
        wait_for_port(self.port, self.processes["scheduler"])

    def _start(self, name, hide, *args):
        log = open(self.tmp_path / f"{name}.log", "w")
        self.logs.append(log)
        self.processes[name] = subprocess.Popen([sys.executable, "-c", HIDING, hide, *args],
                                                stdout=log, stderr=subprocess.STDOUT, env=self.env)

    def worker(self, name, hide="-", nanny=False, preload=None):
        """hide: "-" (nothing), "" (rotor_tools) or "fmpy" (rotor_tools and fmpy)."""
        extra = ["--preload", str(preload)] if preload else []
        self._start(name, hide, "worker", self.address, "--host", "127.0.0.1", "--nthreads", "1",
                    "--nanny" if nanny else "--no-nanny", "--no-dashboard",
                    "--dashboard-address", "127.0.0.1:0", "--name", name, *extra)

    def stop(self):
        """The workers first, then the scheduler: SIGTERM, and SIGKILL after 5 s (a worker that
        once fetched data from a peer that died can hang in its close)."""
        order = [n for n in self.processes if n != "scheduler"] + ["scheduler"]
        for name in order:
            p = self.processes[name]
            if p.poll() is None:
                p.terminate()
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        for log in self.logs:
            log.close()


@pytest.fixture
def cluster(tmp_path, request):
    c = Cluster(tmp_path, env=getattr(request, "param", None))
    try:
        yield c
    finally:
        c.stop()


def rows_of(directory):
    return sorted(store.read(directory)[1], key=lambda r: int(r["case"]))


def test_a_killed_worker_loses_no_case_and_duplicates_none(cluster, model_description, fmu_path, tmp_path):
    from distributed import Client

    spec = spec_mod.parse(FILE, model_description)
    # The reference: the same file on a LocalCluster (before the external workers compute, so
    # that no more than two workers run at a time).
    reference = tmp_path / "localcluster"
    engine.run_dask(spec, fmu_path, reference, workers=2, batch=BATCH, progress=False)

    cluster.worker("w0")
    cluster.worker("w1")
    processes = cluster.processes
    out = tmp_path / "scheduler"
    client = Client(cluster.address, timeout="60s")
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


SMALL = FILE.replace("count = 300", "count = 12")


def test_a_worker_needs_only_fmpy_and_numpy_and_one_without_fmpy_is_named(
        cluster, model_description, fmu_path, tmp_path):
    from distributed import Client

    spec = spec_mod.parse(SMALL, model_description)
    reference = tmp_path / "serial"
    engine.run_serial(spec, fmu_path, reference, progress=False)
    cluster.worker("bare", hide="")        # no rotor_tools: the engine ships it
    cluster.worker("nofmpy", hide="fmpy")  # no rotor_tools, no fmpy: refused by name
    client = Client(cluster.address, timeout="60s")
    try:
        client.wait_for_workers(2, timeout=60)
        names = {a: i["name"] for a, i in client.scheduler_info()["workers"].items()}
        before = engine.probe(client)
        assert all("rotor_tools" in info["missing"] for info in before.values())
        with pytest.raises(engine.EngineError) as info:
            engine.run_dask(spec, fmu_path, tmp_path / "refused", client=client, progress=False)
        nofmpy = next(a for a, n in names.items() if n == "nofmpy")
        assert str(info.value) == f"worker {nofmpy} (Python {sys.version.split()[0]}) lacks fmpy"
        # The shipped package stays on the workers; without the worker lacking fmpy the run goes.
        cluster.processes["nofmpy"].terminate()
        cluster.processes["nofmpy"].wait(timeout=20)
        deadline = time.monotonic() + 30
        while len(client.scheduler_info()["workers"]) > 1 and time.monotonic() < deadline:
            time.sleep(0.1)
        out = tmp_path / "bare"
        engine.run_dask(spec, fmu_path, out, client=client, batch=3, progress=False)
    finally:
        client.close()
    assert rows_of(out) == rows_of(reference)


# Run in each worker process (dask worker --preload): case CRASH kills its process with SIGSEGV,
# as a crash inside the FMU would (no exception to catch).
CRASHING = """
import os, signal
import rotor_tools.ensemble.engine as engine

if not hasattr(engine, "_crashing"):  # dask may run a preload more than once in a process
    engine._crashing = engine.run_case

    def run_case(model, spec, i):
        if i == int(os.environ["ROTOR_ENSEMBLE_CRASH_CASE"]):
            os.kill(os.getpid(), signal.SIGSEGV)
        return engine._crashing(model, spec, i)

    engine.run_case = run_case
"""
CRASH = 7


@pytest.mark.parametrize("cluster", [{"DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES": "0",
                                      "ROTOR_ENSEMBLE_CRASH_CASE": str(CRASH)}], indirect=True)
def test_a_case_that_kills_its_worker_is_a_row_with_that_error(cluster, model_description, fmu_path, tmp_path):
    from distributed import Client

    spec = spec_mod.parse(SMALL.replace("count = 12", "count = 16"), model_description)
    reference = tmp_path / "serial"
    engine.run_serial(spec, fmu_path, reference, progress=False)
    preload = tmp_path / "crashing.py"
    preload.write_text(CRASHING)
    cluster.worker("w0", nanny=True, preload=preload)  # the nanny restarts the killed worker
    out = tmp_path / "crash"
    client = Client(cluster.address, timeout="60s")
    try:
        client.wait_for_workers(1, timeout=60)
        result = engine.run_dask(spec, fmu_path, out, client=client, batch=4, progress=False)
    finally:
        client.close()
    rows = rows_of(out)
    assert [int(r["case"]) for r in rows] == list(range(16))
    crashed = rows[CRASH]
    assert crashed["error"].startswith("the worker died running this case alone")
    assert crashed["contact.Nmax"] == "" and crashed["contact.mu"] != ""
    assert result["failed"] == 1
    expected = rows_of(reference)
    assert rows[:CRASH] + rows[CRASH + 1:] == expected[:CRASH] + expected[CRASH + 1:]
