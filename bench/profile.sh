#!/usr/bin/env bash
# Sampling profile (perf, cpu-clock, DWARF call graphs) of one short `ipack pack` run:
# 50 copies of data/scenes/sphere.off in a box where all 50 are selected at r = 0.3 (the
# 50-object scene of bench/iteration_bench.sh). Prints the top functions by self time, the
# top by inclusive time and the split by shared object.
#   bench/profile.sh [IPACK_OR_BUILD_DIR]      (default build/bin/ipack)
# Environment: TIME_LIMIT (default 25 s), OUT (default out/bench/profile), TOP (default 25).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/bench/bench_lib.sh"
ipack=$(resolve_ipack "${1:-}")
state=${TREE_STATE:-$(tree_state)}  # at start: the tree may move during a long run
out=${OUT:-$root/out/bench/profile}
limit=${TIME_LIMIT:-25}
top=${TOP:-25}
mkdir -p "$out"
command -v perf > /dev/null || { echo "profile: perf not installed (apt-get install linux-perf)" >&2; exit 2; }
# Hardware counters are often missing in VMs; the cpu-clock software event still samples.
perf record -e cpu-clock -o "$out/probe.data" -- true > /dev/null 2>&1 ||
  { echo "profile: perf record does not work here (perf_event_paranoid=$(cat /proc/sys/kernel/perf_event_paranoid))" >&2; exit 2; }

sphere=$root/data/scenes/sphere.off
v=$("$ipack" info "$sphere" | awk '$1 == "volume" { print $2 }')
side=$(python3 -c "print(repr((50.5 * $v / 0.3) ** (1 / 3)))")
"$ipack" shapes box --size "$side" "$side" "$side" --out "$out/container.off" > /dev/null
rm -rf "$out/result"
cmd=("$ipack" pack --container "$out/container.off" --object "$sphere:50" --iterations 1 --time-limit "$limit" -v --out "$out/result")
printf '%q ' "${cmd[@]}" > "$out/command.txt"
perf record -e cpu-clock -F 199 --call-graph dwarf,16384 -o "$out/perf.data" -- "${cmd[@]}" \
  > "$out/stdout.txt" 2> "$out/stderr.txt"

report() { perf report -i "$out/perf.data" --stdio --no-call-graph --percent-limit 0.2 "$@" 2> /dev/null; }
summary=$root/bench/perf_summary.py
echo "perf record -e cpu-clock -F 199 --call-graph dwarf -- ${cmd[*]}"
echo "$state, $(date -u '+%Y-%m-%d %H:%M UTC'), $(grep -c '| samples' "$out/stderr.txt") growth iterations"
echo
echo "### self time, top $top functions (both threads; % of all samples)"
report --no-children --sort dso,symbol | python3 "$summary" "$top"
echo
echo "### inclusive time of ipack functions (DWARF call graphs), top $top"
report --children --sort dso,symbol | python3 "$summary" "$top" ipack-only
echo
echo "### by shared object"
report --no-children --sort dso | grep -v '^#' | grep -v '^$' | head -n 8
echo
echo "### growth iteration timings (-v)"
grep '| samples' "$out/stderr.txt" || true
