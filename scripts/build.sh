#!/usr/bin/env bash
# Installs missing dependencies and builds the Release configuration into build/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
jobs="$(nproc 2>/dev/null || echo 2)"
# EARS_WERROR=ON in the environment (CI) turns warnings into errors.
if [ ! -f "$root/build/CMakeCache.txt" ] || [ -n "${EARS_WERROR:-}" ]; then
  cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release \
      ${EARS_WERROR:+-DEARS_WERROR="$EARS_WERROR"}
fi
cmake --build "$root/build" -j "$jobs" "$@"
