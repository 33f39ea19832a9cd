#!/usr/bin/env python3
"""Runs the two-plane closed loop (RotorTwoBearings + one AmbController per AMB plane).

Entry point of rotor_tools.closed_loop.two_planes (same as `python -m rotor_tools.closed_loop.two_planes`); --help shows the usage."""

from rotor_tools.closed_loop.two_planes import main

if __name__ == "__main__":
    main()
