"""Cost of one co-simulation step of RotorAuxBearing.fmu through fmpy (FMU2Slave).

The scenario of benches/dostep.rs: default parameters, drive.Omega = 857 rad/s, rotor
released at rotor.x = 0.9 c, 0.2 s simulated with communication steps of 1e-4 s and 1e-5 s.
Per step: fmi2DoStep, then the 20 outputs of docs/interface.md (getReal of the Real outputs,
getInteger of contact.count, getBoolean of the two Booleans), as an fmpy master would.
Prints the median over the runs of the time per step in microseconds, with and without
reading the outputs, and, with --native, the ratio to the native figure of
`cargo bench --bench dostep` (its "µs/(step+get)" column).

Usage:
  python -m rotor_tools.bench [--fmu out/RotorAuxBearing.fmu] [--runs 7] [--steps 1e-4,1e-5]
                              [--native 1.10,0.75]      (also scripts/bench_fmpy.py)
"""

import argparse
import shutil
import statistics
import sys
import time
from pathlib import Path

from .fmi import by_type
from .nominal import C as CLEARANCE
from .paths import ROTOR_FMU

SIMULATED = 0.2
OMEGA = 857.0


def parse_list(text):
    return [float(x) for x in text.split(",") if x.strip()]


class Model:
    """One FMU2Slave of the archive, reset between runs."""

    def __init__(self, fmu_path):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.md = read_model_description(str(fmu_path))
        self.unzipdir = extract(str(fmu_path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        outputs = [
            v
            for v in self.md.modelVariables
            if v.causality == "output" and v.start is None
        ]
        reals, integers, booleans = by_type(outputs)
        self.reals = [v.valueReference for v in reals]
        self.integers = [v.valueReference for v in integers]
        self.booleans = [v.valueReference for v in booleans]
        n = len(self.reals) + len(self.integers) + len(self.booleans)
        if n != 20:
            sys.exit(f"expected the 20 outputs of docs/interface.md, found {n}")
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="bench",
        )
        # One instance for all runs, fmi2Reset between them: fmpy's freeInstance also
        # unloads the shared library, so the slave cannot be instantiated again after it.
        self.slave.instantiate(loggingOn=False)

    def run(self, h, read_outputs):
        """Wall time (s) of the stepping loop of one run over SIMULATED seconds."""
        s = self.slave
        s.reset()
        s.setupExperiment(startTime=0.0)
        s.setReal([self.vr["drive.Omega"], self.vr["rotor.x"]], [OMEGA, 0.9 * CLEARANCE])
        s.enterInitializationMode()
        s.exitInitializationMode()
        n = round(SIMULATED / h)
        reals, integers, booleans = self.reals, self.integers, self.booleans
        t = 0.0
        start = time.perf_counter()
        if read_outputs:
            for _ in range(n):
                s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                s.getReal(reals)
                s.getInteger(integers)
                s.getBoolean(booleans)
                t += h
        else:
            for _ in range(n):
                s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                t += h
        elapsed = time.perf_counter() - start
        s.terminate()
        return elapsed

    def close(self):
        self.slave.freeInstance()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default=str(ROTOR_FMU))
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--steps", default="1e-4,1e-5", help="communication step sizes")
    parser.add_argument(
        "--native",
        default=None,
        help="native µs per step (doStep + outputs), one per step size, for the ratio",
    )
    args = parser.parse_args(argv)
    runs = max(args.runs, 5)
    steps = parse_list(args.steps)
    native = parse_list(args.native) if args.native else None
    if native is not None and len(native) != len(steps):
        sys.exit("--native needs one figure per step size")
    fmu_path = Path(args.fmu)
    if not fmu_path.is_file():
        sys.exit(f"{fmu_path} not found: build it with scripts/build-fmu.sh")

    model = Model(fmu_path)
    try:
        print(f"fmpy FMU2Slave on {fmu_path} ({runs} runs, median)")
        header = f"{'h [s]':>8} {'steps':>7} {'µs/doStep':>11} {'µs/(step+get)':>15}"
        if native is not None:
            header += f" {'native µs':>10} {'ratio':>7}"
        print(header)
        for i, h in enumerate(steps):
            n = round(SIMULATED / h)
            model.run(h, True)  # warm-up
            plain = statistics.median(model.run(h, False) for _ in range(runs))
            full = statistics.median(model.run(h, True) for _ in range(runs))
            line = f"{h:>8.0e} {n:>7} {plain * 1e6 / n:>11.3f} {full * 1e6 / n:>15.3f}"
            if native is not None:
                line += f" {native[i]:>10.3f} {full * 1e6 / n / native[i]:>7.1f}"
            print(line)
    finally:
        model.close()


if __name__ == "__main__":
    main()
