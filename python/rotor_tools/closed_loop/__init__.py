"""The closed loop RotorAuxBearing + AmbController (docs/closed-loop.md): the system, a Python
controller-in-the-loop master, the FMU-container variant and the figures both are judged by.

The system:
    RotorAuxBearing  amb.active = false, gravity = 9.81, rotor.y(0) = -(c + static penetration)
    rotor.x -> AmbController.sensor.x      AmbController.amb.Fx -> rotor amb.Fx
    rotor.y -> AmbController.sensor.y      AmbController.amb.Fy -> rotor amb.Fy
                                           AmbController.drive.Omega -> rotor drive.Omega

The current-driven system (docs/closed-loop.md, "The current-driven loop"), system.PLANAR_CURRENT:
    RotorAuxBearing  amb.actuator = currents, amb.active (start true), gravity, at rest
    rotor.x, rotor.y -> AmbController.sensor.x, .y   AmbController.amb.ix, .iy -> rotor amb.ix, amb.iy
    AmbController.drive.Omega -> rotor drive.Omega   AmbController.controller.powered -> rotor amb.active
    (AmbController: controller.command = current)

The two-plane system (docs/closed-loop.md, "Two planes"), system.TWO_PLANES:
    RotorTwoBearings  ambA.active = ambB.active = false, gravity = 9.81, at rest on both bearings
    ambA.x, ambA.y -> ControllerA.sensor.x, .y    ControllerA.amb.Fx, .Fy -> ambA.Fx, ambA.Fy
    ambB.x, ambB.y -> ControllerB.sensor.x, .y    ControllerB.amb.Fx, .Fy -> ambB.Fx, ambB.Fy
                                                  ControllerA.drive.Omega -> drive.Omega

Modules: system (links, recorded outputs, start values: the Loop of each system), controller (the law in Python),
master (the Python loop and the container run), metrics (the figures and the summary of a run, the
exponential fit of a free decay), linear (the linearised loop's modes, sampled and continuous); the command
lines: run (Python loop, plot), two_planes (the two-plane loop's runs), container (fmucontainer),
ssp (SSP archive, fmpy's SSP master), study (communication step). This package re-exports the first four, e.g.
`from rotor_tools import closed_loop as cl; cl.run_python_loop(5e-5, 0.1)`.
"""

from ..fmi import model_defaults
from ..paths import CONTAINER_FMU, CONTROLLER_FMU, ROTOR_FMU, SSP
from .controller import PidAxis, PythonController
from .master import max_difference, run_container, run_loop, run_python_loop
from .metrics import Figures, Summary, figures, summary
from .system import (COMMUNICATION_STEP, GRAVITY, LINKS, PLANAR, PLANAR_CURRENT, RECORDED, STOP_TIME,
                     TORQUE_LINKS, TORQUE_RECORDED, TWO_PLANES, Loop, Plane, links, recorded,
                     resting_position, rotor_start_values)

__all__ = [
    "CONTAINER_FMU", "CONTROLLER_FMU", "ROTOR_FMU", "SSP", "COMMUNICATION_STEP", "GRAVITY",
    "LINKS", "RECORDED", "STOP_TIME", "TORQUE_LINKS", "TORQUE_RECORDED", "links", "recorded",
    "Figures", "PidAxis", "PythonController", "figures", "max_difference", "model_defaults",
    "resting_position", "rotor_start_values", "run_container", "run_python_loop", "Summary",
    "summary", "Loop", "Plane", "PLANAR", "PLANAR_CURRENT", "TWO_PLANES", "run_loop",
]
