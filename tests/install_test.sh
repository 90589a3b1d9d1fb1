#!/usr/bin/env bash
# `cmake --install` gives a usable renderer: installs the build into a temporary prefix and
# renders an installed scene with the installed binary (ctest install.usable).
# Usage: tests/install_test.sh BUILD_DIR
set -euo pipefail
build="${1:?build directory}"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
ears="$prefix/bin/ears"
[ -x "$ears" ] || { echo "no executable at $ears" >&2; exit 1; }
scene="$prefix/share/ears/scenes/cornell-spheres.xml"
[ -f "$scene" ] || { echo "no installed scene at $scene" >&2; exit 1; }
ls "$prefix"/share/doc/*/README.md >/dev/null
"$ears" "$scene" --res 16x16 --spp 2 -q -o "$prefix/out/image.exr"
[ -s "$prefix/out/image.exr" ] && [ -s "$prefix/out/image.json" ] || {
  echo "the installed ears wrote no image" >&2; exit 1; }
echo "installed renderer works ($ears)"
