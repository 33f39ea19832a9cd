#!/usr/bin/env python3
"""Builds out/closed-loop/RotorWithController.fmu, the FMU container of the closed loop.

Entry point of rotor_tools.closed_loop.container (same as `python -m rotor_tools.closed_loop.container`); --help shows the usage."""

from rotor_tools.closed_loop.container import main

if __name__ == "__main__":
    main()
