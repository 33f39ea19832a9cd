#!/usr/bin/env python3
"""Communication-step study of the closed loop (docs/communication-step.md).

Entry point of rotor_tools.closed_loop.study (same as `python -m rotor_tools.closed_loop.study`); --help shows the usage."""

from rotor_tools.closed_loop.study import main

if __name__ == "__main__":
    main()
