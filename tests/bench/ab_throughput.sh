#!/usr/bin/env bash
# A/B comparison of the rendering speed (rays per second) of two renderer binaries on one
# scene, in one run: alternates short renders of the two in ABBA order (base first in odd
# rounds, new first in even ones) so that the machine's drift hits both alike, and prints
# every round's rays/s, the per-round ratios new/base and their geometric mean with a
# standard error. Extra arguments go to both renders (e.g. --rrs ears-rrs).
# See docs/performance.md.
# Usage: tests/bench/ab_throughput.sh BASE_EARS NEW_EARS SCENE [seconds, 8] [rounds, 6]
#        [-- extra render options]
# e.g.   git worktree add /tmp/base <commit> && cmake -S /tmp/base -B /tmp/base/build
#        -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/base/build --target ears
#        tests/bench/ab_throughput.sh /tmp/base/build/ears build/ears scenes/cloud.xml
set -euo pipefail
base="${1:?base ears binary}"
new="${2:?new ears binary}"
scene="${3:?scene file}"
shift 3
seconds=8
rounds=6
if [ $# -gt 0 ] && [ "$1" != "--" ]; then seconds="$1"; shift; fi
if [ $# -gt 0 ] && [ "$1" != "--" ]; then rounds="$1"; shift; fi
if [ $# -gt 0 ] && [ "$1" = "--" ]; then shift; fi
extra=("$@")
[ -f "$scene" ] || { echo "scene not found: $scene" >&2; exit 1; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "rounds must be a positive integer: $rounds" >&2; exit 1; }
for bin in "$base" "$new"; do
  [ -x "$bin" ] || { echo "not an executable: $bin" >&2; exit 1; }
done

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rays() {  # binary -> rays per second of one render
  if ! "$1" "$scene" --res 128x128 --time "$seconds" -q -o "$work/ab.exr" "${extra[@]}" \
      >"$work/log" 2>&1; then
    echo "render with $1 failed:" >&2
    cat "$work/log" >&2
    exit 1
  fi
  python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["rays_per_second"])' "$work/ab.json"
}

results=()
for ((r = 1; r <= rounds; ++r)); do
  if ((r % 2)); then
    a="$(rays "$base")"
    b="$(rays "$new")"
  else
    b="$(rays "$new")"
    a="$(rays "$base")"
  fi
  printf 'round %2d  base %.3f M rays/s  new %.3f M rays/s\n' "$r" "$(python3 -c "print($a / 1e6)")" \
    "$(python3 -c "print($b / 1e6)")"
  results+=("$a $b")
done
printf '%s\n' "${results[@]}" | python3 -c '
import math, sys
pairs = [tuple(map(float, line.split())) for line in sys.stdin if line.strip()]
n = len(pairs)
logs = [math.log(b / a) for a, b in pairs]
mean = sum(logs) / n
se = math.sqrt(sum((x - mean) ** 2 for x in logs) / (n - 1) / n) if n > 1 else float("nan")
print(f"mean base {sum(a for a, _ in pairs) / n / 1e6:.3f} M rays/s  new {sum(b for _, b in pairs) / n / 1e6:.3f} M rays/s  "
      f"ratio new/base {math.exp(mean):.3f}x (geometric mean; x/ {math.exp(se):.3f} standard error)")
'
