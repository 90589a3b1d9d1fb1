#!/usr/bin/env bash
# Installs missing dependencies, builds, and renders the default scene to out/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/build.sh" --target ears
cd "$root"
./build/ears scenes/cornell-spheres.xml -o out/cornell-spheres.exr "$@"
