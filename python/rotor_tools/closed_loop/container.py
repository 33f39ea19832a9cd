"""Builds out/closed-loop/RotorWithController.fmu: an FMU container (fmucontainer of
fmu-manipulation-toolbox) of out/RotorAuxBearing.fmu and out/AmbController.fmu wired as in
system.LINKS, with the rotor's start values of the closed loop (amb.active = false, gravity,
resting position) and the recorded rotor outputs exposed under their own names.
With --system two-planes: out/closed-loop/RotorTwoBearingsWithControllers.fmu, of
out/RotorTwoBearings.fmu and two AmbController instances (ControllerA.fmu, ControllerB.fmu)
wired as system.TWO_PLANES.links(), with each controller's plane gains.
With --system current: out/closed-loop/RotorWithCurrentController.fmu, the current-driven loop
(system.PLANAR_CURRENT: the rotor's amb.actuator = currents, the controller's
controller.command = current, amb.ix/amb.iy and controller.powered -> amb.active linked).

Usage: python -m rotor_tools.closed_loop.container [--system planar|current|two-planes] [--step 5e-5]
       [--sequential] [--out out/closed-loop/RotorWithController.fmu]
       [--set AmbController.kd=1500 ...] [--drive speed|torque]
       (also scripts/build-container.py)

The container is a fixed-step master: by default it steps both FMUs in parallel from the
outputs of the previous communication point (Jacobi); --sequential steps them one after the
other in the order [controllers, plant] (Gauss-Seidel)."""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

from ..fmi import model_defaults
from ..paths import require
from .system import (COMMUNICATION_STEP, PLANAR, SYSTEMS, Loop, links, recorded,
                     rotor_start_values)

# Controller outputs the torque-mode container exposes besides the rotor's (prefixed, since
# the rotor has a drive.torque too).
CONTROLLER_RECORDED = ["drive.torque", "controller.powered"]


def _files(loop: Loop) -> dict[str, str]:
    """Component -> the file name of its FMU inside the container: the plant's own; a controller
    under its component name when the loop has several (fmucontainer names an embedded FMU by its
    file, so each instance is a copy of AmbController.fmu under its own name)."""
    files = {loop.plant: loop.plant_fmu.name}
    for name in loop.controllers:
        files[name] = loop.controller_fmu.name if len(loop.planes) == 1 else f"{name}.fmu"
    return files


def description(step: float, sequential: bool, starts: dict, drive: str = "speed",
                loop: Loop = PLANAR) -> dict:
    """The container.json of fmucontainer; starts: extra {(component, name): value}; drive:
    speed (the loop's links) or torque (planar only: system.TORQUE_LINKS, the joint power
    failure)."""
    if drive != "speed" and loop is not PLANAR:
        raise ValueError(f"drive {drive!r}: the {loop.name} loop has the speed drive only")
    files = _files(loop)
    rotor = files[loop.plant]
    controller_defaults = model_defaults(loop.controller_fmu)
    if loop is PLANAR:
        rotor_values = rotor_start_values(model_defaults(loop.plant_fmu), drive=drive,
                                          controller_defaults=controller_defaults)
        system_links, outputs = links(drive), recorded(drive)
    else:
        rotor_values = loop.plant_starts(model_defaults(loop.plant_fmu))
        system_links, outputs = loop.links(), list(loop.recorded)
    start = [[rotor, name, value] for name, value in rotor_values.items()]
    for name in loop.controllers:
        start += [[files[name], k, v] for k, v in loop.controller_starts(controller_defaults).items()]
    for (fmu, name), value in starts.items():
        start.append([files[fmu], name, value])
    ctrl = files[loop.drive]
    return {
        "name": f"{loop.name}.fmu",
        "step_size": step,
        "sequential": sequential,
        "mt": False,
        "auto_link": False,
        "auto_input": False,
        "auto_output": False,
        "auto_parameter": False,
        "fmu": [files[name] for name in loop.controllers] + [rotor],  # sequential: controllers first
        "link": [[files[a], pa, files[b], pb] for a, pa, b, pb in system_links],
        "output": [[rotor, name, name] for name in outputs]
        + ([[ctrl, name, f"controller.{name}" if not name.startswith("controller.") else name]
            for name in CONTROLLER_RECORDED] if drive == "torque" else []),
        "start": start,
    }


def build(step=COMMUNICATION_STEP, sequential=False, out: Path | None = None, starts=None,
          drive: str = "speed", loop: Loop = PLANAR) -> Path:
    """Runs fmucontainer in a scratch directory next to out (default: the loop's container)
    and moves the container to out."""
    out = Path(loop.container_fmu if out is None else out).resolve()
    require(loop.plant_fmu, loop.controller_fmu)
    work = out.parent / (out.stem + ".build")
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    for component, name in _files(loop).items():
        shutil.copy(loop.components[component], work / name)
    spec = description(step, sequential, starts or {}, drive, loop)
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
    ap.add_argument("--system", choices=list(SYSTEMS), default="planar",
                    help="planar: RotorAuxBearing + AmbController (out/closed-loop/RotorWithController.fmu); "
                         "current: the same pair current-driven (out/closed-loop/RotorWithCurrentController.fmu); "
                         "two-planes: RotorTwoBearings + one AmbController per AMB plane "
                         "(out/closed-loop/RotorTwoBearingsWithControllers.fmu)")
    ap.add_argument("--out", type=Path, default=None, help="default: the system's container")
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
    out = build(args.step, args.sequential, args.out, starts, args.drive, SYSTEMS[args.system])
    print(f"[build-container] wrote {out} (step {args.step} s, "
          f"{'sequential' if args.sequential else 'parallel'} scheduling)")


if __name__ == "__main__":
    main()
