"""rotor-ensemble (also `python -m rotor_tools.ensemble`): docs/ensembles.md's Python engine.

  rotor-ensemble run FILE --out DIR [--fmu PATH] [--scheduler ADDR] [--workers N] [--batch N]
  rotor-ensemble stats DIR [--plots]
  rotor-ensemble compare DIR_A DIR_B [--plots OUT]
  rotor-ensemble bench [--fmu PATH] [--cases N] [--repeats N] [--stop S] [--batch N]

run: a LocalCluster of N single-threaded worker processes (default: one per core), or the
cluster of --scheduler; --workers 0 runs the cases serially in this process."""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from .. import fmpy_log  # noqa: F401  (the process-wide FMI logger before any instance)
from ..paths import OUT, ROTOR_FMU
from . import engine, spec as spec_mod, stats
from .store import StoreError


def archive_of(file) -> Path:
    """The archive an ensemble file's model runs on: out/MODEL.fmu (scripts/build-fmu.sh)."""
    try:
        text = Path(file).read_text(encoding="utf-8")
    except OSError as e:
        raise spec_mod.SpecError(f"{file}: {e.strerror}") from None
    return OUT / f"{spec_mod.model_of(text)}.fmu"


def _spec(file, fmu):
    from fmpy import read_model_description

    fmu = Path(fmu)
    if not fmu.is_file():
        raise engine.EngineError(f"{fmu} not found: build it with scripts/build-fmu.sh or pass --fmu")
    md = read_model_description(str(fmu), validate=False)
    return spec_mod.load(file, md)


def cmd_run(args):
    if args.fmu is None:
        args.fmu = str(archive_of(args.file))
    spec = _spec(args.file, args.fmu)
    if args.workers == 0 and not args.scheduler:
        result = engine.run_serial(spec, args.fmu, args.out, batch=args.batch)
    else:
        result = engine.run_dask(spec, args.fmu, args.out, scheduler=args.scheduler,
                                 workers=args.workers, batch=args.batch)
    print(f"{args.out}: {result['ran']} cases run ({result['failed']} failed) of {result['total']}, "
          f"{result['seconds']:.1f} s")


def cmd_stats(args):
    result = stats.summary(args.dir)
    print(stats.table(result))
    stats.write_json(result, Path(args.dir) / "stats.json")
    if args.plots:
        for path in stats.plots(args.dir):
            print(f"wrote {path}")


def cmd_compare(args):
    print(stats.compare_table(args.dir_a, args.dir_b))
    if args.plots:
        for path in stats.compare_plots(args.dir_a, args.dir_b, args.plots):
            print(f"wrote {path}")


def cmd_bench(args):
    from distributed import Client, LocalCluster, get_task_stream
    from fmpy import read_model_description

    md = read_model_description(str(args.fmu), validate=False)
    # The contract's example (rotating race, gravity, the AMB failing at 10 ms) over --stop s.
    text = spec_mod.drop_file(args.cases, seed=1, stop=args.stop, fail=0.01, race="rotating")
    spec = spec_mod.parse(text, md)
    n = spec.total
    print(f"bench: {n} cases of {args.stop} s (step 1e-4 s, rotating race), batch {args.batch}, "
          f"median of {args.repeats} repeats")
    # The figures are wall times: other processes on the machine show in them.
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")

    def timed(run):
        with tempfile.TemporaryDirectory(prefix="rotor-ensemble-bench-") as out:
            t0 = time.perf_counter()
            run(out)
            return time.perf_counter() - t0

    serial = statistics.median(
        timed(lambda out: engine.run_serial(spec, args.fmu, out, batch=args.batch, progress=False))
        for _ in range(args.repeats))
    print(f"serial in-process: {serial:.2f} s, {n / serial:.1f} cases/s per core")
    rates = {}
    for workers in (1, 2):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0")
        client = Client(cluster)
        try:
            # warm-up: ships the archive and loads the model on every worker
            timed(lambda out: engine.run_dask(spec, args.fmu, out, client=client,
                                              batch=args.batch, progress=False))
            walls, busy = [], []
            for _ in range(args.repeats):
                with get_task_stream(client) as stream:
                    walls.append(timed(lambda out: engine.run_dask(spec, args.fmu, out, client=client,
                                                                   batch=args.batch, progress=False)))
                busy.append(sum(s["stop"] - s["start"] for task in stream.data
                                for s in task["startstops"] if s["action"] == "compute"))
            wall, busy = statistics.median(walls), statistics.median(busy)
        finally:
            client.close()
            cluster.close()
        rates[workers] = n / wall
        overhead = (wall * workers - serial) / n
        # The workers' time in the tasks: above the serial time, the cores were shared (with
        # each other, the client and scheduler, or other processes), not spent by Dask.
        print(f"dask, {workers} worker{'s' if workers > 1 else ''}: {wall:.2f} s, {n / wall:.1f} cases/s, "
              f"{n / wall / workers:.1f} cases/s per core, overhead {overhead * 1e3:.1f} ms per case; "
              f"in the tasks {busy * 1e3 / n:.1f} ms per case (serial {serial * 1e3 / n:.1f})")
    print(f"scaling 1 -> 2 workers: x{rates[2] / rates[1]:.2f}")


def parser():
    p = argparse.ArgumentParser(prog="rotor-ensemble", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run an ensemble file's cases into a store")
    r.add_argument("file")
    r.add_argument("--out", required=True, help="the store's directory")
    r.add_argument("--fmu", help="the archive (default: out/MODEL.fmu of the file's model)")
    r.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    r.add_argument("--workers", type=int, help="LocalCluster workers (default: cores; 0: serial)")
    r.add_argument("--batch", type=int, default=engine.DEFAULT_BATCH, help="cases per task")
    r.set_defaults(func=cmd_run)
    s = sub.add_parser("stats", help="statistics of a store (and DIR/stats.json)")
    s.add_argument("dir")
    s.add_argument("--plots", action="store_true", help="figures into DIR/plots/")
    s.set_defaults(func=cmd_stats)
    c = sub.add_parser("compare", help="two stores side by side")
    c.add_argument("dir_a")
    c.add_argument("dir_b")
    c.add_argument("--plots", metavar="OUT", help="overlaid ECDFs into OUT/")
    c.set_defaults(func=cmd_compare)
    b = sub.add_parser("bench", help="cases/s of the serial runner and the Dask engine")
    b.add_argument("--fmu", default=str(ROTOR_FMU))
    b.add_argument("--cases", type=int, default=256)
    b.add_argument("--repeats", type=int, default=3)
    b.add_argument("--stop", type=float, default=0.2)
    b.add_argument("--batch", type=int, default=engine.DEFAULT_BATCH)
    b.set_defaults(func=cmd_bench)
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        args.func(args)
    except (spec_mod.SpecError, StoreError, engine.EngineError) as e:
        print(f"rotor-ensemble: error: {e}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
