#!/usr/bin/env python3
"""Controller-in-the-loop in Python on out/RotorAuxBearing.fmu, optionally vs. the container.

Entry point of rotor_tools.closed_loop.run (same as `python -m rotor_tools.closed_loop.run`); --help shows the usage."""

from rotor_tools.closed_loop.run import main

if __name__ == "__main__":
    main()
