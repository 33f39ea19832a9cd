#!/usr/bin/env bash
# Sets up the machine (Debian packages, .venv), builds the FMU, runs the demo (the default
# experiment through fmpy: out/default-run.csv and out/default-run.png), then rebuilds the FMU so
# that its documentation/index.html embeds the plot of out/default-run.csv.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

./scripts/build-fmu.sh
echo "[demo] $PY scripts/demo.py"
"$PY" scripts/demo.py "$@"
echo "[demo] rebuilding the FMU with the default run plotted in its documentation"
./scripts/build-fmu.sh out/default-run.csv
echo "[demo] closed loop: builds the FMU container and the SSP archive, then simulates the Python loop and the container and summarises them (docs/closed-loop.md; out/closed-loop/, out/ssp/)"
"$PY" scripts/build-container.py
"$PY" scripts/build_ssp.py
echo "[demo] the current-driven loop beside it: the rotor's AMB as an actuator (amb.actuator = currents) driven by the controller's current commands (controller.command = current), as a second container and SSP (docs/closed-loop.md, \"The current-driven loop\")"
"$PY" scripts/build-container.py --system current
"$PY" scripts/build_ssp.py --system current
"$PY" scripts/closed_loop_python.py --container --current
echo "[demo] two-plane closed loop: RotorTwoBearings with one AmbController per AMB plane, as an FMU container and an SSP archive, simulated by the Python loop, the container and fmpy's SSP master (docs/closed-loop.md, \"Two planes\")"
"$PY" scripts/build-container.py --system two-planes
"$PY" scripts/build_ssp.py --system two-planes
"$PY" scripts/closed_loop_two_planes.py --container --ssp
