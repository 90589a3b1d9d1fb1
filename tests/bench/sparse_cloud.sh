#!/usr/bin/env bash
# The large sparse volume: generates a cloudscape with `ears generate-cloud --clouds`
# (at 2048 voxels across: ~1.3 * 10^8 active voxels in a 2048 x 1024 x 1433 box that would
# take 12 GB densely), renders it in the framing of scenes/cloud.xml, and prints the
# generation time and memory, the grid's load time and memory (from the renderer's log),
# the render's peak resident memory and its rays/s. See docs/performance.md.
# Usage: tests/bench/sparse_cloud.sh [resolution 2048] [clouds 16] [seconds 20] [ears binary]
set -euo pipefail
res="${1:-2048}"
clouds="${2:-16}"
seconds="${3:-20}"
ears="${4:-build/ears}"
[ -x "$ears" ] || { echo "not an executable: $ears (build first)" >&2; exit 1; }
dir=out/bench/sparse
mkdir -p "$dir"
vdb="$dir/cloudscape-$res-$clouds.vdb"
scene="$dir/cloudscape-$res-$clouds.xml"
if [ ! -f "$vdb" ]; then
  /usr/bin/time -v "$ears" generate-cloud --resolution "$res" --clouds "$clouds" "$vdb" \
      2>"$dir/generate.time"
  grep -E "Elapsed|Maximum resident" "$dir/generate.time"
fi
ls -l "$vdb"
# The cloud scene with the generated grid in place of cloud.vdb.
sed "s#value=\"cloud.vdb\"#value=\"$(realpath "$vdb")\"#" scenes/cloud.xml >"$scene"
grep -q "$(realpath "$vdb")" "$scene" || { echo "could not substitute the grid in $scene" >&2; exit 1; }
/usr/bin/time -v "$ears" "$scene" --res 128x128 --time "$seconds" -o "$dir/cloudscape.exr" \
    >"$dir/render.log" 2>&1 || { cat "$dir/render.log" >&2; exit 1; }
grep -E "active voxels|loaded .* in" "$dir/render.log" | sed 's/^.*info: //'
grep -E "Maximum resident" "$dir/render.log"
python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); print("rays/s", round(j["rays_per_second"]), "spp", j["spp"]["mean"])' "$dir/cloudscape.json"
