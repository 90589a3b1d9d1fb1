#!/usr/bin/env bash
# The standing cross-check against Blender Cycles: renders every twin-scene case in
# tests/cycles/cases/ with this renderer and with Cycles and compares them block by block
# (tests/cycles/twin_check.py; docs/media.md has the method and the current table).
#
#   scripts/cycles-check.sh                 # every case, 8 seeds x 1024 spp (about an hour)
#   scripts/cycles-check.sh --quick         # two cases at 32x32 (about a minute; run by ctest)
#   scripts/cycles-check.sh tests/cycles/cases/inset-fog.json --spp 2048
#
# Other options go to twin_check.py (--seeds, --spp, --res, --block, --alpha, --floor,
# --out; default out/cycles-check). Exits 77 (ctest: skipped) when Blender is not installed:
# add it with scripts/install-deps.sh --with-blender.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
blender="${BLENDER:-$(command -v blender || true)}"
if [ -z "$blender" ]; then
  echo "cycles-check: skipped: blender is not installed (scripts/install-deps.sh --with-blender)"
  exit 77
fi
ears="${EARS_BINARY:-$root/build/ears}"
if [ ! -x "$ears" ]; then "$root/scripts/build.sh" --target ears; fi

cases=()
options=()
quick=0
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    *.json) cases+=("$1") ;;
    *) options+=("$1") ;;
  esac
  shift
done
if [ $quick -eq 1 ]; then
  [ ${#cases[@]} -gt 0 ] || cases=("$root/tests/cycles/cases/surfaces.json"
                                   "$root/tests/cycles/cases/inset-fog.json")
  options=(--res 32 --seeds 4 --spp 256 "${options[@]}")
elif [ ${#cases[@]} -eq 0 ]; then
  # Files starting with "_" are bases that other cases extend.
  for f in "$root"/tests/cycles/cases/[!_]*.json; do cases+=("$f"); done
fi
out="$root/out/cycles-check"
for ((i = 0; i < ${#options[@]}; i++)); do
  if [ "${options[$i]}" = "--out" ]; then out="${options[$((i + 1))]}"; fi
done

rm -f "$out/summary.md"
set +e
"$blender" -b --factory-startup --python-exit-code 2 \
  --python "$root/tests/cycles/twin_check.py" -- --ears "$ears" --out "$out" \
  "${options[@]}" "${cases[@]}" 2>&1 | grep -E "^cycles-check|^    block|rror"
status=${PIPESTATUS[0]}
set -e
if [ -f "$out/summary.md" ]; then echo; cat "$out/summary.md"; fi
exit "$status"
