#!/usr/bin/env bash
# Equal-time relMSE of all RRS methods on the EARS Cornell box (when ../shared is present)
# and on the project's hard-indirect scene, against long references (cached in out/bench/).
# Usage: tests/bench/equal_time.sh [seconds per method, default 30] [reference spp, default 4096]
# Results: out/bench/<scene>_compare.{csv,json}; the table is printed. See docs/performance.md.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
ears="$root/build/ears"
seconds="${1:-30}"
refspp="${2:-4096}"
methods="none,classic,adrr,adrrs,ears-rr,ears-rrs"
mkdir -p "$root/out/bench"

run() {  # name scene resolution
  local name="$1" scene="$2" res="$3"
  local ref="$root/out/bench/${name}_ref.exr"
  if [ ! -f "$ref" ]; then
    echo "== reference for $name ($refspp spp, classic RR)"
    "$ears" reference "$scene" --res "$res" --spp "$refspp" -o "$ref" -q
  fi
  echo "== $name: $seconds s per method at $res"
  "$ears" compare "$scene" --res "$res" --reference "$ref" --time "$seconds" \
    --methods "$methods" --baseline classic -o "$root/out/bench/${name}_compare" -q
}

cbox="$root/../shared/scenes/ears-cbox/cbox.xml"
if [ -f "$cbox" ]; then run cbox "$cbox" 256x256; else echo "skipping the EARS Cornell box: $cbox not found"; fi
run indirect-room "$root/scenes/indirect-room.xml" 160x120
