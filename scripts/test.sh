#!/usr/bin/env bash
# Everything CI checks: formatting, lints, the Rust tests, the FMU build and the Python tests.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

step() { printf '\n[test] %s\n' "$*"; }

step "cargo fmt --all --check"
cargo fmt --all --check
step "cargo clippy --workspace --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings
# Release: the numerical tests are heavy; optimised code repays its longer compile.
step "cargo test --workspace --release"
cargo test --workspace --release
step "scripts/build-fmu.sh"
./scripts/build-fmu.sh
step "scripts/build-container.py, scripts/build_ssp.py (closed loop: out/closed-loop/, out/ssp/)"
"$PY" scripts/build-container.py
"$PY" scripts/build_ssp.py
step "pytest tests/python"
"$PY" -m pytest tests/python -q
