#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, AddressSanitizer and UBSan, and
# fuzzes each reader in turn.
#
#   scripts/fuzz.sh                         # every target, 10^6 executions each
#   scripts/fuzz.sh -runs=10000000 obj_reader ply_reader
#   scripts/fuzz.sh -max_total_time=600 xml_loader
#
# Arguments starting with '-' go to libFuzzer; the others name targets. Each target's
# corpus grows in out/fuzz/corpus/<target> (seeded from tests/fuzz/corpus/<target> and,
# when ../shared exists, the third-party scenes' files of that kind, read only). A crash,
# sanitizer report, timeout (10 s per input) or out-of-memory (2 GB) input lands
# in out/fuzz/findings/<target>/; copy it to tests/fuzz/crashes/<target>/ once fixed, so
# ctest replays it forever. The summary line of each run (executions, coverage) goes to
# out/fuzz/<target>.log.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"
out="$root/out/fuzz"
all=(xml_loader obj_reader ply_reader serialized_reader vol_reader vdb_reader image_reader)
flags=()
targets=()
for arg in "$@"; do
  if [[ "$arg" == -* ]]; then flags+=("$arg"); else targets+=("$arg"); fi
done
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
[ ${#flags[@]} -gt 0 ] || flags=(-runs=1000000)
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "unknown fuzz target: $t (have: ${all[*]})" >&2; exit 2; }
done

command -v clang++ > /dev/null || { echo "scripts/fuzz.sh needs clang (apt-get install clang)" >&2; exit 1; }
"$root/scripts/install-deps.sh"
CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEARS_FUZZ=ON \
  -DEARS_BUILD_BENCH=OFF > /dev/null
cmake --build "$build" -j"$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}")

# Third-party seeds by file kind (never copied into the project).
shared_seeds() {
  local shared="$root/../shared/scenes"
  [ -d "$shared" ] || return 0
  case "$1" in
    xml_loader) find "$shared" -name '*.xml' ;;
    obj_reader) find "$shared" -name '*.obj' -size -2M ;;
    ply_reader) find "$shared" -name '*.ply' -size -2M ;;
    serialized_reader) find "$shared" -name '*.serialized' -size -2M ;;
    vol_reader) find "$shared" -name '*.vol' -size -8M ;;
    vdb_reader) find "$shared" -name '*.vdb' -size -8M ;;
    *) ;;
  esac
}

# Allocations above 2 GB return null (std::bad_alloc, which the readers turn into an input
# error as a normal build does) where the sanitizer allows it. ASan's operator new still
# aborts on a failed allocation, so targets whose library sizes buffers from the file
# (vdb_reader: OpenVDB) replace it with one that throws (tests/fuzz/throwing_allocation.h).
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:allocator_may_return_null=1:max_allocation_size_mb=2048}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for t in "${targets[@]}"; do
  corpus="$out/corpus/$t"
  findings="$out/findings/$t"
  seeds="$out/seeds/$t"
  mkdir -p "$corpus" "$findings" "$seeds"
  while IFS= read -r f; do cp -n "$f" "$seeds/" 2>/dev/null || true; done < <(shared_seeds "$t")
  dict=()
  [ "$t" = xml_loader ] && dict=(-dict="$root/tests/fuzz/mitsuba.dict")
  echo "== $t"
  if ! "$build/tests/fuzz/fuzz_$t" "$corpus" "$root/tests/fuzz/corpus/$t" "$seeds" \
      -artifact_prefix="$findings/" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -print_final_stats=1 "${dict[@]}" "${flags[@]}" > "$out/$t.log" 2>&1; then
    status=1
    echo "   FINDING: see $out/$t.log and $findings/"
  fi
  grep -E "^#[0-9]+.*(DONE|cov:)" "$out/$t.log" | tail -1
  grep -E "stat::number_of_executed_units|stat::new_units_added" "$out/$t.log" || true
done
exit $status
