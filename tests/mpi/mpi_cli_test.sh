#!/usr/bin/env bash
# The MPI renderer from the command line (ctest mpi.command_line, -DEARS_MPI=ON):
#   tests/mpi/mpi_cli_test.sh build/ears mpirun
# 1. two ranks render one image; rank 0 writes it and the JSON records both ranks;
# 2. a scene error on one rank only ends the job with exit 2 and one message naming it, and
#    a bad option (on every rank) with one message;
# 3. a rank killed mid-render ends the job non-zero within seconds, not a hang;
# 4. checkpoints on two ranks are written by rank 0, for a plain and a learning method;
# 5. Ctrl-C (SIGINT to mpirun) writes the image rendered so far.
set -uo pipefail
ears="$1"
mpirun="${2:-mpirun}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
scene="$root/scenes/cornell-spheres.xml"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
run() { "$mpirun" --oversubscribe "$@"; }
fail() { echo "FAIL: $*" >&2; exit 1; }
field() { /usr/bin/env python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# 1. Two ranks, one image.
run -np 2 "$ears" "$scene" --res 32x32 --spp 8 --threads 1 -q -o "$work/two.exr" \
    > "$work/two.log" 2>&1 || { cat "$work/two.log"; fail "two-rank render exited $?"; }
for f in two.exr two.png two.json; do [ -s "$work/$f" ] || fail "rank 0 did not write $f"; done
[ "$(field "$work/two.json" "j['processes']['ranks']")" = 2 ] || fail "JSON does not record 2 ranks"
[ "$(field "$work/two.json" "len(j['processes']['per_rank'])")" = 2 ] || fail "no per-rank figures"
[ "$(field "$work/two.json" "j['spp']['min']")" = 8.0 ] || fail "the ranks did not render 8 spp in all"
grep -q "2 MPI ranks x 1 threads" "$work/two.log" || { cat "$work/two.log"; fail "summary without ranks"; }
echo "ok: two ranks render one image"

# 2. Rank 1 alone gets a broken scene (MPMD launch): exit 2, its message names it, no hang.
printf '<scene version="3.0.0"><shape type="sphere"><float name="radius" value="oops"/></shape></scene>\n' \
    > "$work/broken.xml"
timeout 60 "$mpirun" --oversubscribe -np 1 "$ears" "$scene" --spp 1 -q -o "$work/b.exr" : \
    -np 1 "$ears" "$work/broken.xml" --spp 1 -q -o "$work/b.exr" > "$work/broken.log" 2>&1
status=$?
[ $status -eq 2 ] || { cat "$work/broken.log"; fail "a scene error on rank 1 exited $status, expected 2"; }
grep -q "error: rank 1: .*broken.xml" "$work/broken.log" || { cat "$work/broken.log"; fail "the error does not name rank 1"; }
echo "ok: a set-up error on one rank ends the job with exit 2"
# A bad option fails on every rank alike: one message (rank 0's), exit 2.
timeout 60 "$mpirun" --oversubscribe -np 2 "$ears" "$scene" --spp 1 --rrs nonsense -q \
    -o "$work/o.exr" > "$work/option.log" 2>&1
status=$?
[ $status -eq 2 ] || { cat "$work/option.log"; fail "a bad --rrs on two ranks exited $status, expected 2"; }
[ "$(grep -c '^error:' "$work/option.log")" = 1 ] || { cat "$work/option.log"; fail "expected one error line"; }
echo "ok: a bad option on every rank gives one message and exit 2"

# 3. A rank that dies mid-render: the job ends non-zero, promptly.
"$mpirun" --oversubscribe -np 2 "$ears" "$scene" --res 64x64 --time 60 --threads 1 -q \
    -o "$work/k.exr" > "$work/killed.log" 2>&1 &
job=$!
victim=""
for _ in $(seq 100); do
  sleep 0.1
  for pid in $(pgrep -f "$work/k.exr" || true); do
    if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then
      victim=$pid
    fi
  done
  [ -n "$victim" ] && break
done
[ -n "$victim" ] || fail "rank 1 never started"
sleep 1
kill -KILL "$victim"
start=$(date +%s)
wait $job
status=$?
took=$(( $(date +%s) - start ))
[ $status -ne 0 ] || fail "a killed rank left the job exiting 0"
[ $took -le 20 ] || fail "the job took ${took} s to end after a rank died"
grep -q "rank 1" "$work/killed.log" || { cat "$work/killed.log"; fail "nothing names the rank that died"; }
echo "ok: a rank killed mid-render ends the job (exit $status, ${took} s)"

# 4. Checkpoints on two ranks: rank 0 writes each, for classic and EARS-RRS.
for method in classic ears-rrs; do
  run -np 2 "$ears" "$scene" --res 32x32 --time 3 --checkpoints 1,2 --rrs $method --threads 1 -q \
      -o "$work/ck_$method.exr" > "$work/ck.log" 2>&1 || { cat "$work/ck.log"; fail "checkpoint render exited $?"; }
  for t in 1 2; do
    [ -s "$work/ck_${method}_t$t.exr" ] || fail "$method: no checkpoint image at $t s"
    spp=$(field "$work/ck_${method}_t$t.json" "j['spp']")
    [ "$spp" -gt 0 ] || fail "$method: checkpoint at $t s has $spp spp"
  done
done
echo "ok: checkpoints on two ranks"

# 5. SIGINT to mpirun writes what the ranks have rendered.
# (mpirun itself in the background, not a shell function: $! must be mpirun's pid)
"$mpirun" --oversubscribe -np 2 "$ears" "$scene" --res 32x32 --time 60 --threads 1 -q \
    -o "$work/int.exr" > "$work/int.log" 2>&1 &
job=$!
sleep 3
kill -INT $job
wait $job
status=$?
[ -s "$work/int.exr" ] || { cat "$work/int.log"; fail "SIGINT wrote no image (exit $status)"; }
[ "$(field "$work/int.json" "j['interrupted']")" = True ] || fail "the JSON does not say interrupted"
[ "$(field "$work/int.json" "j['processes']['ranks']")" = 2 ] || fail "interrupted JSON lacks the ranks"
echo "ok: SIGINT to mpirun writes the image rendered so far (exit $status)"
