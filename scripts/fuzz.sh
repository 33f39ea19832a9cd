#!/usr/bin/env bash
# Runs the call-sequence fuzz test (fmu/rotor_aux_bearing/tests/fmi2_fuzz.rs) on the release cdylib for a while.
#   scripts/fuzz.sh [seconds]        default 600; FUZZ_SEED, FUZZ_KEEP_GOING, FUZZ_LENIENT pass on
# Long steps (1 s, 1e300 s: seconds of CPU each) are included here, not in the normal suite.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds="${1:-${FUZZ_SECONDS:-600}}"
export FUZZ_SECONDS="$seconds" FUZZ_LONG_STEPS=1
start=$(date +%s)
cargo test --release -p rotor_aux_bearing_fmu --test fmi2_fuzz -- --nocapture
echo "[fuzz] ${seconds} s requested, $(( $(date +%s) - start )) s wall time including the build"
