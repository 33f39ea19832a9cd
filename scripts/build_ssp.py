#!/usr/bin/env python3
"""Builds out/ssp/RotorWithController.ssp, the SSP archive of the closed loop.

Entry point of rotor_tools.closed_loop.ssp (same as `python -m rotor_tools.closed_loop.ssp`); --help shows the usage."""

from rotor_tools.closed_loop.ssp import main

if __name__ == "__main__":
    main()
