#!/usr/bin/env bash
# memcheck of the real cdylib driven through its C ABI: the `memcheck_workload` test of
# fmu/rotor_aux_bearing/tests/fmi2_stress.rs (instantiate, step through contacts, get/serialize/deserialize/set/free
# FMU states, states left for fmi2FreeInstance, refused bytes, a forced Discard, reset, free in
# every state) for MEMCHECK_INSTANCES instances (default 24), plus the NULL-pointer and
# odd-name tests. Exits non-zero on any leak (definite, indirect, possible) or invalid access;
# scripts/valgrind.supp suppresses only libtest's main-thread handle (alive until exit).
#   scripts/valgrind.sh     ~3 min of valgrind on 2 shared cores, after a ~3 min first build
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }
# Release with debug info (line numbers in reports); its own target dir keeps the normal
# release build untouched.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}/valgrind"
export CARGO_PROFILE_RELEASE_DEBUG=line-tables-only
exe=$(cargo test --release -p rotor_aux_bearing_fmu --test fmi2_stress --no-run --message-format=json 2>/dev/null \
  | sed -n 's/.*"executable":"\([^"]*fmi2_stress[^"]*\)".*/\1/p' | tail -1)
[ -x "$exe" ] || { echo "could not build the fmi2_stress test binary" >&2; exit 2; }
start=$(date +%s)
status=0
for test in memcheck_workload null_for_every_pointer_argument_is_an_error_naming_it \
            null_component_for_every_function huge_and_odd_instance_names_work; do
  echo "[valgrind] $test"
  valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect,possible \
    --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=1 --quiet \
    --suppressions=scripts/valgrind.supp \
    "$exe" --exact "$test" --test-threads=1 -q || status=1
done
echo "[valgrind] $( [ $status = 0 ] && echo clean || echo ERRORS ) in $(( $(date +%s) - start )) s"
exit $status
