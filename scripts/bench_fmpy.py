#!/usr/bin/env python3
"""Cost of one co-simulation step of out/RotorAuxBearing.fmu through fmpy.

Entry point of rotor_tools.bench (same as `python -m rotor_tools.bench`); --help shows the usage."""

from rotor_tools.bench import main

if __name__ == "__main__":
    main()
