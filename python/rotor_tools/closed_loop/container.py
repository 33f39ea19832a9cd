"""Builds out/closed-loop/RotorWithController.fmu: an FMU container (fmucontainer of
fmu-manipulation-toolbox) of out/RotorAuxBearing.fmu and out/AmbController.fmu wired as in
system.LINKS, with the rotor's start values of the closed loop (amb.active = false, gravity,
resting position) and the recorded rotor outputs exposed under their own names.

Usage: python -m rotor_tools.closed_loop.container [--step 5e-5] [--sequential]
       [--out out/closed-loop/RotorWithController.fmu] [--set AmbController.kd=1500 ...]
       [--drive speed|torque]
       (also scripts/build-container.py)

The container is a fixed-step master: by default it steps both FMUs in parallel from the
outputs of the previous communication point (Jacobi); --sequential steps them one after the
other in the order [AmbController, RotorAuxBearing] (Gauss-Seidel)."""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

from ..fmi import model_defaults
from ..paths import CONTAINER_FMU, CONTROLLER_FMU, ROTOR_FMU, require
from .system import COMMUNICATION_STEP, links, recorded, rotor_start_values

# Controller outputs the torque-mode container exposes besides the rotor's (prefixed, since
# the rotor has a drive.torque too).
CONTROLLER_RECORDED = ["drive.torque", "controller.powered"]


def description(step: float, sequential: bool, starts: dict, drive: str = "speed") -> dict:
    """The container.json of fmucontainer; starts: extra {(FMU, name): value}; drive: speed
    (system.LINKS) or torque (system.TORQUE_LINKS, the joint power failure)."""
    rotor, ctrl = ROTOR_FMU.name, CONTROLLER_FMU.name
    files = {"RotorAuxBearing": rotor, "AmbController": ctrl}
    rotor_values = rotor_start_values(model_defaults(ROTOR_FMU), drive=drive,
                                      controller_defaults=model_defaults(CONTROLLER_FMU))
    start = [[rotor, name, value] for name, value in rotor_values.items()]
    for (fmu, name), value in starts.items():
        start.append([files[fmu], name, value])
    return {
        "name": "RotorWithController.fmu",
        "step_size": step,
        "sequential": sequential,
        "mt": False,
        "auto_link": False,
        "auto_input": False,
        "auto_output": False,
        "auto_parameter": False,
        "fmu": [ctrl, rotor],  # the sequential order: controller first
        "link": [[files[a], pa, files[b], pb] for a, pa, b, pb in links(drive)],
        "output": [[rotor, name, name] for name in recorded(drive)]
        + ([[ctrl, name, f"controller.{name}" if not name.startswith("controller.") else name]
            for name in CONTROLLER_RECORDED] if drive == "torque" else []),
        "start": start,
    }


def build(step=COMMUNICATION_STEP, sequential=False, out: Path = CONTAINER_FMU, starts=None,
          drive: str = "speed") -> Path:
    """Runs fmucontainer in a scratch directory next to out and moves the container to out."""
    out = Path(out).resolve()
    require(ROTOR_FMU, CONTROLLER_FMU)
    work = out.parent / (out.stem + ".build")
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    for fmu in (ROTOR_FMU, CONTROLLER_FMU):
        shutil.copy(fmu, work / fmu.name)
    spec = description(step, sequential, starts or {}, drive)
    spec["name"] = out.name
    (work / "container.json").write_text(json.dumps(spec, indent=2))
    fmucontainer = Path(sys.executable).with_name("fmucontainer")
    command = [str(fmucontainer), "-container", "container.json", "-fmu-directory", str(work)]
    result = subprocess.run(command, cwd=work, capture_output=True, text=True)
    if result.returncode != 0 or not (work / out.name).is_file():
        raise SystemExit(
            f"fmucontainer failed ({result.returncode}):\n{result.stdout}\n{result.stderr}"
        )
    shutil.move(str(work / out.name), out)
    shutil.rmtree(work)
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--step", type=float, default=COMMUNICATION_STEP, help="container step size (s)")
    ap.add_argument("--sequential", action="store_true", help="Gauss-Seidel instead of Jacobi")
    ap.add_argument("--out", type=Path, default=CONTAINER_FMU)
    ap.add_argument("--drive", choices=("speed", "torque"), default="speed",
                    help="torque: the rotor in torque mode, driven by the controller's speed loop "
                         "(the joint power failure of AMB and drive at tFail)")
    ap.add_argument("--set", action="append", default=[], metavar="FMU.NAME=VALUE",
                    help="extra start value, e.g. AmbController.kd=1500")
    args = ap.parse_args(argv)
    starts = {}
    for item in args.set:
        key, value = item.split("=", 1)
        fmu, name = key.split(".", 1)
        starts[(fmu, name)] = float(value)
    out = build(args.step, args.sequential, args.out, starts, args.drive)
    print(f"[build-container] wrote {out} (step {args.step} s, "
          f"{'sequential' if args.sequential else 'parallel'} scheduling)")


if __name__ == "__main__":
    main()
