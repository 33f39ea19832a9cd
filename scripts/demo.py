#!/usr/bin/env python3
"""The FMU's default experiment through fmpy: out/default-run.csv and out/default-run.png.

Entry point of rotor_tools.demo (same as `python -m rotor_tools.demo`); --help shows the usage."""

from rotor_tools.demo import main

if __name__ == "__main__":
    main()
