#!/usr/bin/env bash
# Builds and packages both FMUs of the workspace: out/RotorAuxBearing.fmu and
# out/AmbController.fmu. One `cargo build --workspace --release` builds both shared libraries
# (the thin crates under fmus/); each is checked to export only fmi2* symbols and packaged by
# fmu/ (package-fmu) with its modelDescription.xml and documentation.
# Usage: scripts/build-fmu.sh [PLOT_CSV]   (a CSV of the rotor's default run to plot in its
#        documentation; default: out/default-run.csv when it exists)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

echo "[build-fmu] cargo build --workspace --release"
cargo build --workspace --release

# An FMU must not export anything that could clash with the importer's symbols.
check_exports() {
    local lib="$1"
    if [ ! -f "$lib" ]; then
        echo "[build-fmu] $lib was not built" >&2
        exit 1
    fi
    local foreign count
    foreign="$(nm -D --defined-only "$lib" | awk 'NF >= 3 {print $3}' | grep -v '^fmi2' || true)"
    if [ -n "$foreign" ]; then
        echo "[build-fmu] $lib exports symbols other than fmi2*:" >&2
        echo "$foreign" >&2
        exit 1
    fi
    count="$(nm -D --defined-only "$lib" | awk 'NF >= 3' | grep -c ' fmi2' || true)"
    echo "[build-fmu] $lib exports $count fmi2* symbols and nothing else"
}

PLOT_CSV="${1:-out/default-run.csv}"
plot_args=()
if [ -f "$PLOT_CSV" ]; then
    plot_args=(--plot-csv "$PLOT_CSV")
fi
mkdir -p out

# model identifier, shared library, extra packager arguments
package() {
    local model="$1" lib="$2"
    shift 2
    check_exports "$lib"
    cargo run --release --quiet -p fmu_packager --bin package-fmu -- \
        --model "$model" --lib "$lib" --out "out/$model.fmu" "$@"
    echo "[build-fmu] FMU: $ROOT/out/$model.fmu"
}
package RotorAuxBearing target/release/librotor_aux_bearing_fmu.so "${plot_args[@]}"
package AmbController target/release/libamb_controller_fmu.so
