#!/usr/bin/env bash
# Times `ipack validate` on 1,000 randomly rotated ellipsoids (2,000 triangles
# each) in a box, clean and with 10 planted overlapping pairs (all must be
# found). Not part of the test run. Usage:
#   bench/validate_bench.sh [BUILD_DIR]      (default: build; RUNS=5 to change the repeat count)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
runs=${RUNS:-3}
ipack="$build/bin/ipack"
[ -x "$ipack" ] || cmake --build "$build" -j2 --target ipack
out="$build/bench/validate"
mkdir -p "$out"
# Eigen and nlohmann-json only: the ground truth does not come from ipack.
c++ -O2 -std=c++20 -I/usr/include/eigen3 -I"$root" "$root/bench/make_validate_scene.cpp" -o "$out/make_validate_scene"
"$out/make_validate_scene" "$out" 10

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }

for scene in clean planted; do
  expect=0; [ "$scene" = planted ] && expect=1
  : > "$out/times_$scene.txt"
  for _ in $(seq "$runs"); do
    start=$(date +%s.%N)
    rc=0
    "$ipack" validate "$out/layout_$scene.json" --json "$out/report_$scene.json" > "$out/summary_$scene.txt" || rc=$?
    end=$(date +%s.%N)
    if [ "$rc" != "$expect" ]; then
      echo "validate_bench: $scene scene exited $rc, expected $expect" >&2
      cat "$out/summary_$scene.txt" >&2
      exit 1
    fi
    awk -v s="$start" -v e="$end" 'BEGIN { print e - s }' >> "$out/times_$scene.txt"
  done
  if [ "$scene" = planted ]; then
    "$out/make_validate_scene" --check "$out/report_planted.json" "$out/planted.txt"
  fi
  printf '%-8s median wall %.2f s over %d runs (%s)\n' "$scene" "$(median < "$out/times_$scene.txt")" "$runs" \
    "$(grep -E '^(CERTIFIED|NOT CERTIFIED)' "$out/summary_$scene.txt")"
done
echo "summaries and reports in $out"
