#!/usr/bin/env bash
# A/B comparison of the learning overhead of two builds, in one run: alternates the two
# builds' rrs_overhead_bench (one round of classic and one method each) in ABBA order
# (base first in odd rounds, new first in even ones), so that the machine's drift hits
# both alike, and prints every round's ratio and the means with the paired difference.
# See docs/performance.md.
# Usage: tests/bench/ab_overhead.sh BASE_BUILD_DIR NEW_BUILD_DIR [seconds, 8] [rounds, 10]
#        [method, ears-rrs] [scene, the EARS Cornell box]
# e.g.   git worktree add /tmp/base <commit> && cmake -S /tmp/base -B /tmp/base/build
#        -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/base/build --target rrs_overhead_bench
#        tests/bench/ab_overhead.sh /tmp/base/build build
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
base="${1:?base build directory}"
new="${2:?new build directory}"
seconds="${3:-8}"
rounds="${4:-10}"
method="${5:-ears-rrs}"
scene="${6:-$root/../shared/scenes/ears-cbox/cbox.xml}"
[ -f "$scene" ] || { echo "scene not found: $scene" >&2; exit 1; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "rounds must be a positive integer: $rounds" >&2; exit 1; }
for dir in "$base" "$new"; do
  [ -x "$dir/tests/bench/rrs_overhead_bench" ] ||
    { echo "no $dir/tests/bench/rrs_overhead_bench (build the target first)" >&2; exit 1; }
done

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
ratio() {  # build dir -> ratio of the method to classic in one round
  local json
  if ! json="$("$1/tests/bench/rrs_overhead_bench" "$scene" --res 256 --time "$seconds" \
      --repeat 1 --methods "classic,$method" 2>"$log")"; then
    echo "rrs_overhead_bench of $1 failed:" >&2
    cat "$log" >&2
    exit 1
  fi
  python3 -c 'import json, sys; print(json.loads(sys.argv[1])["methods"][sys.argv[2]]["ratio_to_classic_median"])' \
    "$json" "$method"
}

results=()
for ((r = 1; r <= rounds; ++r)); do
  if ((r % 2)); then
    a="$(ratio "$base")"
    b="$(ratio "$new")"
  else
    b="$(ratio "$new")"
    a="$(ratio "$base")"
  fi
  printf 'round %2d  base %.4f  new %.4f\n' "$r" "$a" "$b"
  results+=("$a $b")
done
printf '%s\n' "${results[@]}" | python3 -c '
import math, sys
pairs = [tuple(map(float, line.split())) for line in sys.stdin if line.strip()]
n = len(pairs)
base = sum(a for a, _ in pairs) / n
new = sum(b for _, b in pairs) / n
diffs = [b - a for a, b in pairs]
mean = sum(diffs) / n
se = math.sqrt(sum((d - mean) ** 2 for d in diffs) / (n - 1) / n) if n > 1 else float("nan")
print(f"mean base {base:.4f}  new {new:.4f}  paired difference {mean:+.4f} (standard error {se:.4f})")
'
