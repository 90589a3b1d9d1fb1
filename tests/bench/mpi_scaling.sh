#!/usr/bin/env bash
# One rank x two threads against two ranks x one thread on this machine (issue 13): rays/s,
# equal-time relMSE against a reference and the communication per learning iteration, for
# classic RR and EARS-RRS. Needs the MPI build (-DEARS_MPI=ON).
#
#   tests/bench/mpi_scaling.sh SCENE REFERENCE.exr [seconds=30] [seeds=7,8] [-- render options]
#
# Renders go one after another (the two layouts never share the CPU), alternating which
# layout goes first per seed. Prints a Markdown table; the renders stay in out/bench/mpi/.
# REPORT_ONLY=1 prints the table of renders already there.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
scene="$1"
reference="$2"
seconds="${3:-30}"
seeds="${4:-7,8}"
shift $(( $# < 4 ? $# : 4 ))
[ "${1:-}" = "--" ] && shift
extra=("$@")
ears="$root/build/ears"
error="$root/build/tests/bench/image_error"
[ -x "$error" ] || { echo "build the benchmarks first (cmake --build build)" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
name="$(basename "$scene" .xml)"
out="$root/out/bench/mpi/$name"
mkdir -p "$out"

render() {  # layout method seed
  local layout="$1" method="$2" seed="$3" stem="$out/${1}_${2}_s${3}"
  if [ "$layout" = 1x2 ]; then
    "$ears" "$scene" --rrs "$method" --time "$seconds" --seed "$seed" --threads 2 -q \
        -o "$stem.exr" "${extra[@]}" > "$stem.log" 2>&1
  else
    mpirun --oversubscribe -np 2 "$ears" "$scene" --rrs "$method" --time "$seconds" \
        --seed "$seed" --threads 1 -q -o "$stem.exr" "${extra[@]}" > "$stem.log" 2>&1
  fi
  "$error" "$stem.exr" "$reference" > "$stem.error.json"
}

# REPORT_ONLY=1: summarise renders already in out/bench/mpi/<scene>/ (e.g. after adding
# seeds in a second run) without rendering.
i=0
[ "${REPORT_ONLY:-0}" = 1 ] && seeds_to_render="" || seeds_to_render="${seeds//,/ }"
for seed in $seeds_to_render; do
  for method in classic ears-rrs; do
    if [ $((i % 2)) -eq 0 ]; then order=(1x2 2x1); else order=(2x1 1x2); fi
    for layout in "${order[@]}"; do render "$layout" "$method" "$seed"; done
    i=$((i + 1))
  done
done

/usr/bin/env python3 - "$out" "$seeds" <<'PY'
import json, sys, statistics
out, seeds = sys.argv[1], sys.argv[2].split(",")
def load(layout, method, seed):
    stem = f"{out}/{layout}_{method}_s{seed}"
    j = json.load(open(stem + ".json"))
    e = json.load(open(stem + ".error.json"))
    its = j.get("iterations", [])
    comm = [(i.get("communication_bytes", 0), i.get("communication_seconds", 0)) for i in its]
    return {"rays": j["rays_per_second"], "relmse": e["relmse"], "seconds": j["wall_seconds"],
            "spp": j["spp"]["mean"], "iterations": len(its),
            "bytes": statistics.mean(c[0] for c in comm) if comm else 0,
            "ms": 1e3 * statistics.mean(c[1] for c in comm) if comm else 0,
            "total_comm": j.get("processes", {}).get("communication", {}),
            "first_bytes": comm[0][0] if comm else 0, "last_bytes": comm[-1][0] if comm else 0,
            "nodes": j.get("cache", {}).get("nodes", 0),
            "cache_bytes": j.get("cache", {}).get("memory_bytes", 0)}
print("| method | layout | rays/s (M) | spp | relMSE (mean of seeds) | efficiency vs 1x2 | iterations | exchange per iteration |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
for method in ["classic", "ears-rrs"]:
    rows = {l: [load(l, method, s) for s in seeds] for l in ["1x2", "2x1"]}
    base = statistics.mean(r["relmse"] * r["seconds"] for r in rows["1x2"])
    for layout in ["1x2", "2x1"]:
        rs = rows[layout]
        eff = base / statistics.mean(r["relmse"] * r["seconds"] for r in rs)
        comm = "-"
        if layout == "2x1":
            if method == "classic":
                t = rs[0]["total_comm"]
                comm = f"{t.get('bytes_sent', 0) / 1e6:.2f} MB once, {1e3 * t.get('seconds', 0):.0f} ms"
            else:
                comm = f"{statistics.mean(r['bytes'] for r in rs) / 1e6:.2f} MB, {statistics.mean(r['ms'] for r in rs):.1f} ms"
        print(f"| {method} | {layout} | {statistics.mean(r['rays'] for r in rs) / 1e6:.2f} | "
              f"{statistics.mean(r['spp'] for r in rs):.0f} | "
              f"{statistics.mean(r['relmse'] for r in rs):.5f} | {eff:.2f}x | "
              f"{statistics.mean(r['iterations'] for r in rs):.0f} | {comm} |")
r = load("2x1", "ears-rrs", seeds[0])
print(f"\nears-rrs on 2 ranks, seed {seeds[0]}: exchange {r['first_bytes'] / 1e6:.2f} MB in the first "
      f"iteration, {r['last_bytes'] / 1e6:.2f} MB in the last; final cache {r['nodes']} nodes, "
      f"{r['cache_bytes'] / 2**20:.1f} MiB")
PY
