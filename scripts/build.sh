#!/usr/bin/env bash
# Installs missing dependencies and builds the Release configuration into build/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# EARS_MPI=ON in the environment also installs Open MPI and builds the MPI renderer.
deps=()
if [ "${EARS_MPI:-}" = ON ]; then deps+=(--with-mpi); fi
"$root/scripts/install-deps.sh" "${deps[@]}"
jobs="$(nproc 2>/dev/null || echo 2)"
# EARS_WERROR=ON in the environment (CI) turns warnings into errors.
if [ ! -f "$root/build/CMakeCache.txt" ] || [ -n "${EARS_WERROR:-}" ] || [ -n "${EARS_MPI:-}" ]; then
  cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release \
      ${EARS_WERROR:+-DEARS_WERROR="$EARS_WERROR"} ${EARS_MPI:+-DEARS_MPI="$EARS_MPI"}
fi
cmake --build "$root/build" -j "$jobs" "$@"
