#!/usr/bin/env bash
# Builds and packages the FMUs of the workspace, each as an FMI 2.0 archive
# (out/RotorAuxBearing.fmu, out/AmbController.fmu, out/RotorTwoBearings.fmu) and an FMI 3.0
# archive of the same shared library (out/fmi3/<model>.fmu; docs/fmi3.md).
# - `cargo build --workspace --release`: the development build (target/release/), which the Rust
#   tests load;
# - `cargo zigbuild --target x86_64-unknown-linux-gnu.2.17`: the SHIPPED libraries
#   (target/x86_64-unknown-linux-gnu/release/), linked by zig against glibc 2.17 symbol versions
#   (the manylinux2014 baseline), so that they load on RHEL/Rocky 8, Ubuntu 20.04 and newer
#   (the Debian 12 build needs GLIBC_2.34). Each is checked with objdump -T to need no GLIBC
#   version above 2.17 and with nm to export only fmi2* and fmi3* symbols, then packaged by fmu/packager/
#   (package-fmu) with its modelDescription.xml (FMI 2.0, and FMI 3.0 for the fmi3 archive) and
#   documentation.
# zig and cargo-zigbuild come from requirements-build.txt, installed into .venv by setup.sh.
# Usage: scripts/build-fmu.sh [PLOT_CSV]   (a CSV of the rotor's default run to plot in its
#        documentation; default: out/default-run.csv when it exists)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

echo "[build-fmu] cargo build --workspace --release"
cargo build --workspace --release

SHIPPED_TARGET=x86_64-unknown-linux-gnu
GLIBC_BASELINE=2.17
# bindgen (fmi-sys's build script) parses the FMI headers with the system libclang. cargo-zigbuild
# passes it zig's include directories as `-Xclang -c-isystem` after `-nostdinc`, which Debian 12's
# libclang does not act on ('stddef.h' file not found); the same directories as plain -isystem
# (absolute: the build script runs in the crate's folder) do work.
zig_include_args() {
    "$PY" -m ziglang cc -target "x86_64-linux-gnu.$GLIBC_BASELINE" -x c -E -v /dev/null 2>&1 >/dev/null |
        sed -n '/#include <...> search starts here:/,/End of search list./p' | sed '1d;$d' |
        while read -r dir; do printf -- '-isystem %s ' "$(realpath "$dir")"; done
}
echo "[build-fmu] cargo zigbuild --release --target $SHIPPED_TARGET.$GLIBC_BASELINE (the shipped libraries)"
BINDGEN_EXTRA_CLANG_ARGS="$(zig_include_args)" \
    cargo zigbuild --release --target "$SHIPPED_TARGET.$GLIBC_BASELINE" \
    -p rotor_aux_bearing_fmu -p amb_controller_fmu -p rotor_two_bearings_fmu
SHIPPED="target/$SHIPPED_TARGET/release"

# The library must load with glibc 2.17: no symbol may carry a newer GLIBC_x.y version.
check_glibc() {
    local lib="$1" newer
    newer="$(objdump -T "$lib" | awk -v base="$GLIBC_BASELINE" '
        match($0, /GLIBC_[0-9]+\.[0-9]+(\.[0-9]+)?/) {
            split(substr($0, RSTART + 6, RLENGTH - 6), v, ".")
            split(base, b, ".")
            if (v[1] > b[1] || (v[1] == b[1] && v[2] > b[2])) print
        }')"
    if [ -n "$newer" ]; then
        echo "[build-fmu] $lib needs glibc newer than $GLIBC_BASELINE:" >&2
        echo "$newer" >&2
        exit 1
    fi
    local highest
    highest="$(objdump -T "$lib" | grep -o 'GLIBC_[0-9.]*' | sort -uV | tail -1)"
    echo "[build-fmu] $lib needs at most ${highest:-no GLIBC version} (baseline GLIBC_$GLIBC_BASELINE)"
}

# An FMU must not export anything that could clash with the importer's symbols.
check_exports() {
    local lib="$1"
    if [ ! -f "$lib" ]; then
        echo "[build-fmu] $lib was not built" >&2
        exit 1
    fi
    local foreign count
    foreign="$(nm -D --defined-only "$lib" | awk 'NF >= 3 {print $3}' | grep -v '^fmi[23]' || true)"
    if [ -n "$foreign" ]; then
        echo "[build-fmu] $lib exports symbols other than fmi2* and fmi3*:" >&2
        echo "$foreign" >&2
        exit 1
    fi
    local count2 count3
    count2="$(nm -D --defined-only "$lib" | awk 'NF >= 3' | grep -c ' fmi2' || true)"
    count3="$(nm -D --defined-only "$lib" | awk 'NF >= 3' | grep -c ' fmi3' || true)"
    echo "[build-fmu] $lib exports $count2 fmi2* and $count3 fmi3* symbols and nothing else"
    # (package-fmu checks that every function each modelDescription.xml promises is there)
}

PLOT_CSV="${1:-out/default-run.csv}"
plot_args=()
if [ -f "$PLOT_CSV" ]; then
    plot_args=(--plot-csv "$PLOT_CSV")
fi
mkdir -p out out/fmi3

# model identifier, shared library, extra packager arguments
package() {
    local model="$1" lib="$2"
    shift 2
    check_glibc "$lib"
    check_exports "$lib"
    cargo run --release --quiet -p fmu_packager --bin package-fmu -- \
        --model "$model" --lib "$lib" --out "out/$model.fmu" --out3 "out/fmi3/$model.fmu" "$@"
    echo "[build-fmu] FMU: $ROOT/out/$model.fmu (FMI 2.0), $ROOT/out/fmi3/$model.fmu (FMI 3.0)"
}
package RotorAuxBearing "$SHIPPED/librotor_aux_bearing_fmu.so" "${plot_args[@]}"
package AmbController "$SHIPPED/libamb_controller_fmu.so"
package RotorTwoBearings "$SHIPPED/librotor_two_bearings_fmu.so"
