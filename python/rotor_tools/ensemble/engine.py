"""The runners of an ensemble (docs/ensembles.md, "Running on a cluster"): both append the rows
of case.run_case() to a store.Store, so the case procedure and the row format live in one place.

- run_serial(): the cases one after another in this process, on one FMU2Slave.
- run_dask(): a Dask cluster, a LocalCluster of this machine by default (one single-threaded
  worker process per core) or the cluster of a scheduler address. The cases go out in batches
  (one task per `batch` cases). The FMU archive's bytes travel in a worker plugin
  (ArchivePlugin) that the scheduler keeps and hands to every worker as it joins: nothing
  assumes a shared file system. Each worker thread writes them to a temporary directory and
  keeps the loaded Model for all later batches (worker_model).
  Before the first task every worker is probed (check_workers): one lacking this package gets
  its sources (ship_package); one lacking fmpy, numpy or the FMU's binary of its platform is
  named in one error, and nothing runs. Results stream back with as_completed and are appended
  as they arrive. A worker that dies takes its running task with it: the scheduler runs it
  again elsewhere, and the store's dedupe by case index keeps every case exactly once. A batch
  whose workers keep dying (KilledWorker) is split into one task per case; a case whose own
  task is killed too is run once more at the end, alone, and if that kills its workers as well
  it becomes a row with that error.
"""

from __future__ import annotations

import atexit
import hashlib
import os
import shutil
import sys
import tempfile
import threading
import time
import zipfile
from pathlib import Path

from distributed.diagnostics.plugin import WorkerPlugin

from .case import Model, failed_row, run_case
from .store import Store

DEFAULT_BATCH = 16


class EngineError(RuntimeError):
    pass


class Progress:
    """The progress line on stderr: cases done/total, failed, cases/s (at most one a second)."""

    def __init__(self, total, done, stream=None, every=1.0):
        self.total, self.done, self.failed = total, done, 0
        self.start_done = done
        self.stream = sys.stderr if stream is None else stream
        self.every = every
        self.t0 = time.perf_counter()
        self.last = -1e9

    def add(self, appended):
        """Counts the rows the store appended (a row that arrived twice counts once)."""
        self.done += len(appended)
        self.failed += sum(1 for r in appended if r.get("error"))
        now = time.perf_counter()
        if now - self.last >= self.every or self.done >= self.total:
            self.last = now
            self.line(now)

    def rate(self, now=None):
        elapsed = (now or time.perf_counter()) - self.t0
        return (self.done - self.start_done) / elapsed if elapsed > 0 else 0.0

    def line(self, now=None):
        if self.stream is not False:
            print(f"[rotor-ensemble] {self.done}/{self.total} cases, {self.failed} failed, "
                  f"{self.rate(now):.1f} cases/s", file=self.stream, flush=True)


def batches(indices, size):
    size = max(1, int(size))
    return [indices[k:k + size] for k in range(0, len(indices), size)]


def platform_tag(system: str, machine: str) -> str:
    """fmpy's platform name of the FMI 2.0 binaries/ folder for a (system, machine) pair."""
    bits = "64" if machine.lower() in ("x86_64", "amd64", "aarch64", "arm64") else "32"
    return {"Linux": "linux", "Darwin": "darwin", "Windows": "win"}.get(system, system.lower()) + bits


def archive_platforms(fmu_path, model_identifier) -> set[str]:
    """The platforms the archive has a Co-Simulation binary for (binaries/<tag>/<id>.<ext>)."""
    with zipfile.ZipFile(fmu_path) as z:
        names = z.namelist()
    tags = set()
    for name in names:
        parts = name.split("/")
        if len(parts) == 3 and parts[0] == "binaries" and parts[2].split(".")[0] == model_identifier:
            tags.add(parts[1])
    return tags


# --------------------------------------------------------------------------- worker side

# (archive digest, thread) -> (directory, Model): one instance per worker thread, so that a
# worker started with more than one thread never shares an FMU2Slave between two tasks.
_MODELS = {}
_LOCK = threading.Lock()


def _worker():
    try:
        from distributed import get_worker

        return get_worker()
    except Exception:  # noqa: BLE001: not on a worker (the serial runner, a test)
        return None


@atexit.register
def _cleanup():
    for directory, model in _MODELS.values():
        try:
            model.close()
        except Exception:  # noqa: BLE001: the process is ending
            pass
        shutil.rmtree(directory, ignore_errors=True)
    _MODELS.clear()


def worker_model(fmu_bytes: bytes, digest: str) -> Model:
    """This thread's Model of the archive: written to a temporary directory and instantiated on
    the first call, the same instance afterwards. A worker lacking fmpy or the platform binary
    raises EngineError naming the worker and what is missing."""
    key = (digest, threading.get_ident())
    with _LOCK:
        cached = _MODELS.get(key)
        if cached is not None:
            return cached[1]
        worker = _worker()
        where = worker.address if worker is not None else "this process"
        try:
            from fmpy import extract, platform, read_model_description
        except ImportError as e:
            raise EngineError(f"worker {where}: cannot import fmpy ({e}): install fmpy there") from None
        # On a worker, under its local directory (Dask removes it when the worker ends).
        directory = Path(tempfile.mkdtemp(prefix="rotor-ensemble-",
                                          dir=worker.local_directory if worker is not None else None))
        archive = directory / "model.fmu"
        archive.write_bytes(fmu_bytes)
        md = read_model_description(str(archive), validate=False)
        ident = md.coSimulation.modelIdentifier
        if platform not in archive_platforms(archive, ident):
            shutil.rmtree(directory, ignore_errors=True)
            raise EngineError(f"worker {where}: the FMU has no binaries/{platform}/ "
                              f"(its platforms: {', '.join(sorted(archive_platforms(archive, ident))) or 'none'})")
        unzip = extract(str(archive), unzipdir=str(directory / "fmu"))
        model = Model(unzip, md)
        _MODELS[key] = (directory, model)
        return model


_ARCHIVES = {}  # per worker process: archive digest -> its bytes (ArchivePlugin)


class ArchivePlugin(WorkerPlugin):
    """A Dask worker plugin that hands the FMU archive's bytes to every worker, present and
    future (a worker restarted by its nanny included): the scheduler keeps the plugin and runs
    setup() on each worker as it joins. The tasks then carry only the digest, depend on no data,
    and the scheduler spreads them over all workers (a data dependency would pin them to the
    workers that hold it)."""

    def __init__(self, data: bytes, digest: str):
        self.data = data
        self.digest = digest
        self.name = f"rotor-ensemble-fmu-{digest[:16]}"

    def setup(self, worker=None):
        _ARCHIVES[self.digest] = self.data


def archive(digest: str) -> bytes:
    data = _ARCHIVES.get(digest)
    if data is None:
        worker = _worker()
        where = worker.address if worker is not None else "this process"
        raise EngineError(f"worker {where}: the FMU archive {digest[:16]} did not reach it")
    return data


def run_batch(fmu_bytes, digest: str, spec, indices) -> list[dict]:
    """One task: the rows of the cases `indices` (run_case never raises), on the archive's bytes
    given or, when None, delivered by ArchivePlugin. Anything else that fails is raised as one
    EngineError of one line with a short traceback, which the worker can always send back (a
    deep one, say of a RecursionError, may not pickle)."""
    try:
        model = worker_model(archive(digest) if fmu_bytes is None else fmu_bytes, digest)
        return [run_case(model, spec, i) for i in indices]
    except EngineError:
        raise
    except BaseException as e:  # noqa: BLE001
        worker = _worker()
        where = worker.address if worker is not None else "this process"
        raise EngineError(f"worker {where}: {type(e).__name__}: {e}") from None


# Evaluated on each worker with the builtin eval (pickled by name, so it runs even where this
# package is missing): what the worker lacks and its platform.
PROBE = ("{'missing': [m for m in ('fmpy', 'numpy', 'rotor_tools') "
         "if __import__('importlib.util').util.find_spec(m) is None], "
         "'system': __import__('platform').system(), 'machine': __import__('platform').machine(), "
         "'python': __import__('sys').version.split()[0]}")


def probe(client) -> dict:
    """{worker address: {missing, system, machine, python}} of every worker of the cluster."""
    return client.run(eval, PROBE)


def ship_package(client):
    """Uploads this package's sources (rotor_tools/, a zip) to the scheduler and every worker,
    present and future, with Client.upload_file: the zip goes first on their sys.path. Only
    done when a worker lacks rotor_tools, so that a worker needs no more than fmpy and numpy."""
    import rotor_tools

    source = Path(rotor_tools.__file__).parent
    files = sorted(p for p in source.rglob("*.py") if "__pycache__" not in p.parts)
    digest = hashlib.sha256(b"".join(p.read_bytes() for p in files)).hexdigest()[:12]
    with tempfile.TemporaryDirectory(prefix="rotor-ensemble-ship-") as tmp:
        archive = Path(tmp) / f"rotor_tools-{digest}.zip"
        with zipfile.ZipFile(archive, "w", zipfile.ZIP_DEFLATED) as z:
            for p in files:
                z.write(p, str(Path("rotor_tools") / p.relative_to(source)))
        client.upload_file(str(archive), load=True)


def check_workers(client, fmu_path, model_identifier):
    """Every worker of the cluster can run the FMU, after shipping rotor_tools to workers that
    lack it: one EngineError naming each worker and what it lacks otherwise (fmpy, numpy, the
    FMU's binary of its platform)."""
    have = archive_platforms(fmu_path, model_identifier)
    infos = probe(client)
    if any("rotor_tools" in info["missing"] for info in infos.values()):
        ship_package(client)
        infos = probe(client)
    problems = []
    for address, info in sorted(infos.items()):
        lacks = list(info["missing"])
        tag = platform_tag(info["system"], info["machine"])
        if tag not in have:
            lacks.append(f"the FMU's {tag} binary (the archive has: {', '.join(sorted(have)) or 'none'})")
        if lacks:
            problems.append(f"worker {address} (Python {info['python']}) lacks {', '.join(lacks)}")
    if problems:
        raise EngineError("; ".join(problems))


# --------------------------------------------------------------------------- runners

def _todo(spec, store):
    return [i for i in range(spec.total) if i not in store.done]


def run_serial(spec, fmu_path, out, batch=DEFAULT_BATCH, progress=None) -> dict:
    """The cases in this process, one Model for all (the reference the Dask engine must equal)."""
    store = Store(out, spec)
    todo = _todo(spec, store)
    bar = Progress(spec.total, spec.total - len(todo), progress)
    data = Path(fmu_path).read_bytes()
    digest = hashlib.sha256(data).hexdigest()
    t0 = time.perf_counter()
    for chunk in batches(todo, batch):
        rows = run_batch(data, digest, spec, chunk)
        bar.add(store.append(rows))
    return {"total": spec.total, "ran": len(todo), "failed": bar.failed,
            "seconds": time.perf_counter() - t0}


def connect(scheduler=None, workers=None):
    """A Client of the cluster at `scheduler`, else of a new LocalCluster (`workers` processes,
    default one per core, one thread each). Returns (client, cluster or None)."""
    from distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=":0")
    return Client(cluster), cluster


def run_dask(spec, fmu_path, out, scheduler=None, workers=None, batch=DEFAULT_BATCH,
             progress=None, client=None) -> dict:
    """The cases on a Dask cluster (see the module's doc); `client` reuses a connected Client."""
    from distributed import KilledWorker, as_completed
    from fmpy import read_model_description

    store = Store(out, spec)
    todo = _todo(spec, store)
    bar = Progress(spec.total, spec.total - len(todo), progress)
    t0 = time.perf_counter()
    if not todo:
        return {"total": spec.total, "ran": 0, "failed": 0, "seconds": 0.0}
    own = client is None
    cluster = None
    if own:
        client, cluster = connect(scheduler, workers)
    try:
        md = read_model_description(str(fmu_path), validate=False)
        check_workers(client, fmu_path, md.coSimulation.modelIdentifier)
        data = Path(fmu_path).read_bytes()
        digest = hashlib.sha256(data).hexdigest()
        client.register_plugin(ArchivePlugin(data, digest))
        run_id = hashlib.sha256(f"{spec.fingerprint}{time.time_ns()}".encode()).hexdigest()[:12]
        cases = {}  # future key -> its case indices
        serial_no = iter(range(10 ** 12))

        def submit(chunk):
            key = f"rotor-ensemble-{run_id}-{next(serial_no)}"
            cases[key] = list(chunk)
            return client.submit(run_batch, None, digest, spec, chunk, key=key, pure=False)

        futures = [submit(chunk) for chunk in batches(todo, batch)]
        suspects = []  # cases whose one-case task was on a worker that died too often
        try:
            queue = as_completed(futures)
            for future in queue:
                chunk = cases.pop(future.key)
                try:
                    rows = future.result()
                except KilledWorker:
                    # The task's workers died more often than the scheduler's allowed-failures: a
                    # case crashed the process (a segfault is no exception), or the task only
                    # waited on a worker that another task crashed. Its cases run again one per
                    # task; a one-case task that is killed again is a suspect.
                    if len(chunk) > 1:
                        for i in chunk:
                            retry = submit([i])
                            futures.append(retry)
                            queue.add(retry)
                    else:
                        suspects.append(chunk[0])
                    continue
                except Exception as e:  # noqa: BLE001: a task that failed as a whole
                    raise EngineError(f"a batch failed: {e}") from e
                bar.add(store.append(rows))
                future.release()
            # The suspects at the end, one task at a time with nothing else running: a case whose
            # lone task still kills its workers is the culprit, and its row says so (the run, and
            # a rerun, get past it); the others run as usual.
            for i in sorted(suspects):
                future = submit([i])
                futures.append(future)
                cases.pop(future.key)
                try:
                    rows = future.result()
                except KilledWorker as e:
                    rows = [failed_row(spec, i, f"the worker died running this case alone ({e})")]
                except Exception as e:  # noqa: BLE001
                    raise EngineError(f"a batch failed: {e}") from e
                bar.add(store.append(rows))
                future.release()
        finally:
            client.cancel(futures)
    finally:
        if own:
            client.close()
            if cluster is not None:
                cluster.close()
    return {"total": spec.total, "ran": len(todo), "failed": bar.failed,
            "seconds": time.perf_counter() - t0}
