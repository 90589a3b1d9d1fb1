#!/usr/bin/env bash
# Builds the project with sanitizers and runs the test suite under them.
#
#   scripts/sanitize.sh                    # AddressSanitizer + UndefinedBehaviorSanitizer
#   scripts/sanitize.sh thread             # ThreadSanitizer
#   scripts/sanitize.sh address,undefined -R Loader   # extra arguments go to ctest
#
# The build goes to build-<sanitizers> (RelWithDebInfo: optimised, with line numbers in the
# reports). Any report fails the test that triggered it (-fno-sanitize-recover=all).
# ThreadSanitizer runs against a oneTBB built with it (scripts/tsan-tbb.sh, once): Debian's
# libtbb is not instrumented, and TSan would report each of its task hand-offs as a race.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sanitizers="${1:-address,undefined}"
shift || true
build="$root/build-${sanitizers//,/-}"
"$root/scripts/install-deps.sh"
tbb=()
if [[ ",$sanitizers," == *",thread,"* ]]; then
  prefix="$("$root/scripts/tsan-tbb.sh")"
  tbb=(-DTBB_DIR="$prefix/lib/cmake/TBB")
  export LD_LIBRARY_PATH="$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEARS_SANITIZE="$sanitizers" \
  -DEARS_BUILD_BENCH=OFF "${tbb[@]}" > /dev/null
cmake --build "$build" -j"$(nproc)"
# Embree and TBB allocate memory they free only at exit; leaks are not what this looks for.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:suppressions=$root/tests/tsan.supp}"
cd "$build"
ctest -j"$(nproc)" --output-on-failure "$@"
