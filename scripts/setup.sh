# Shared setup for scripts/demo.sh and scripts/test.sh. Source it; it is idempotent:
# - installs the Debian packages the build and the tests need, only when missing
#   (one `apt-get update` first, run as root);
# - creates .venv and installs requirements-test.txt and the rotor_tools package (python/, editable)
#   into it, again only when requirements-test.txt or python/pyproject.toml changed;
# - installs requirements-build.txt (ziglang, cargo-zigbuild: the glibc 2.17 build of the shipped
#   libraries) into it, only when that file changed.
# After sourcing: ROOT is the repository root, PY the venv's python; Python's bytecode caches go
# to out/pycache (PYTHONPYCACHEPREFIX), not next to the sources.

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

setup_log() { printf '[setup] %s\n' "$*"; }

# libclang-dev: bindgen (fmi-sys); python3-venv: the test venv; binutils: nm for the export check
# and objdump for the glibc version check (scripts/build-fmu.sh, tests/python/test_portable_binary.py).
APT_PACKAGES=(libclang-dev python3 python3-venv binutils)
missing=()
for pkg in "${APT_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$pkg")
    fi
done
if ((${#missing[@]})); then
    if [ "$(id -u)" -ne 0 ]; then
        echo "[setup] missing Debian packages: ${missing[*]} (run as root to install them)" >&2
        exit 1
    fi
    setup_log "installing Debian packages: ${missing[*]}"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
else
    setup_log "Debian packages present: ${APT_PACKAGES[*]}"
fi

if ! command -v cargo >/dev/null 2>&1; then
    echo "[setup] cargo not found: install a Rust toolchain (1.85 or newer) first" >&2
    exit 1
fi

VENV="$ROOT/.venv"
PY="$VENV/bin/python"
if [ ! -x "$PY" ]; then
    setup_log "creating $VENV"
    python3 -m venv "$VENV"
fi
STAMP="$VENV/.requirements-test.sha256"
want="$(cat requirements-test.txt python/pyproject.toml | sha256sum | cut -d' ' -f1)"
if [ "$(cat "$STAMP" 2>/dev/null || true)" != "$want" ]; then
    setup_log "installing requirements-test.txt and python/ (rotor_tools, editable) into $VENV"
    "$PY" -m pip install --quiet --disable-pip-version-check -r requirements-test.txt
    mkdir -p out/python-build  # setuptools' egg-info (python/pyproject.toml: egg_base)
    "$PY" -m pip install --quiet --disable-pip-version-check -e python/
    echo "$want" >"$STAMP"
else
    setup_log "Python packages up to date in $VENV"
fi
# The build tools of the shipped libraries (scripts/build-fmu.sh), in their own stamp so that a
# change of one requirements file does not reinstall the other's packages.
BUILD_STAMP="$VENV/.requirements-build.sha256"
want="$(sha256sum requirements-build.txt | cut -d' ' -f1)"
if [ "$(cat "$BUILD_STAMP" 2>/dev/null || true)" != "$want" ]; then
    setup_log "installing requirements-build.txt (ziglang, cargo-zigbuild) into $VENV"
    "$PY" -m pip install --quiet --disable-pip-version-check -r requirements-build.txt
    echo "$want" >"$BUILD_STAMP"
else
    setup_log "build tools up to date in $VENV (ziglang, cargo-zigbuild)"
fi
# Every crate of the lock file, once: the header crate's build script reads `cargo metadata
# --offline` (fmi/headers/src/lib.rs), which fails on a fresh machine until the whole workspace's
# crates are in cargo's cache, e.g. when only one package is built with `cargo test -p`.
if ! cargo metadata --format-version 1 --offline --locked >/dev/null 2>&1; then
    setup_log "fetching the crates of Cargo.lock"
    cargo fetch --locked
fi
export PATH="$VENV/bin:$PATH"
# cargo-zigbuild runs `python3 -m ziglang` (or a `zig` on PATH): point it at the venv's python,
# where requirements-build.txt installed the ziglang package.
export CARGO_ZIGBUILD_PYTHON_PATH="$PY"
export PYTHONPYCACHEPREFIX="$ROOT/out/pycache"
