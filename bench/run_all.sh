#!/usr/bin/env bash
# Every issue-3 benchmark in sequence (about 20 minutes on 2 cores): pack scenes, grow scenes,
# per-iteration cost, profile. The binary is copied first, so a rebuild during the run does
# not change what is measured; the uncommitted source diff (if any) is kept beside it.
#   bench/run_all.sh [IPACK_OR_BUILD_DIR]     -> out/bench/results.md
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/bench/bench_lib.sh"
src=$(resolve_ipack "${1:-}")
out=$root/out/bench
mkdir -p "$out"
cp "$src" "$out/ipack"
export TREE_STATE
TREE_STATE=$(tree_state)
git -C "$root" diff HEAD -- geometry vdb engine apps CMakeLists.txt > "$out/source.diff"
status=0
{
  echo "# bench/run_all.sh $*, $TREE_STATE, started $(date -u '+%Y-%m-%d %H:%M UTC')"
  for step in pack_bench grow_bench iteration_bench profile; do
    echo
    echo "## $step"
    start=$(now)
    "$root/bench/$step.sh" "$out/ipack" 2> "$out/$step.stderr.txt" || { echo "($step exited $?)"; status=1; }
    echo
    echo "($step took $(elapsed "$start") s)"
  done
} | tee "$out/results.md"
exit "$status"
