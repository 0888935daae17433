#!/usr/bin/env bash
# Cost of one growth iteration of `ipack pack` against the object count: N copies of
# data/scenes/sphere.off in a cube box sized so that exactly N are selected at r = 0.3
# (box volume (N + 1/2) v / 0.3), one iteration per barrier, timings from `-v`.
#   bench/iteration_bench.sh [IPACK_OR_BUILD_DIR] [N ...]     (default build/bin/ipack, N = 10 50 200)
# Environment: OUT (default out/bench/iterations); TIME_LIMIT_<N> seconds per run (defaults
# below: enough for a few iterations at N = 10 and 50, two at N = 200).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/bench/bench_lib.sh"
ipack=$(resolve_ipack "${1:-}")
state=${TREE_STATE:-$(tree_state)}  # at start: the tree may move during a long run
shift || true
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(10 50 200)
out=${OUT:-$root/out/bench/iterations}
mkdir -p "$out"
sphere=$root/data/scenes/sphere.off
v=$("$ipack" info "$sphere" | awk '$1 == "volume" { print $2 }')

default_limit() { if [ "$1" -le 10 ]; then echo 15; elif [ "$1" -le 50 ]; then echo 40; else echo 70; fi; }

rows=()
failed=0
for n in "${counts[@]}"; do
  dir=$out/n$n
  rm -rf "$dir"
  mkdir -p "$dir"
  side=$(python3 -c "print(repr(((($n) + 0.5) * $v / 0.3) ** (1 / 3)))")
  "$ipack" shapes box --size "$side" "$side" "$side" --out "$dir/container.off" > /dev/null
  limit_var=TIME_LIMIT_$n
  limit=${!limit_var:-$(default_limit "$n")}
  cmd=("$ipack" pack --container "$dir/container.off" --object "$sphere:$n" --iterations 1
       --time-limit "$limit" -v --out "$dir/result")
  printf '%q ' "${cmd[@]}" > "$dir/command.txt"
  echo "iteration_bench: N=$n: ${cmd[*]}" >&2
  rc=0
  /usr/bin/time -f '%M' -o "$dir/maxrss_kb.txt" "${cmd[@]}" > "$dir/stdout.txt" 2> "$dir/stderr.txt" || rc=$?
  if [ "$rc" != 0 ]; then
    echo "iteration_bench: N=$n: ipack pack exited $rc (log $dir/stderr.txt)" >&2
    failed=1
    continue
  fi
  selected=$(json_get "$dir/result/report.json" counts.selected)
  # "... N sites, N tets, N constraints, ... | samples Xs tets Xs cat Xs nlp Xs guard Xs total Xs"
  stats=$(awk '/\| samples/ {
      n++; sites[n] = $1; tets[n] = $3; cons[n] = $5
      for (i = 1; i <= NF; ++i) if ($i ~ /^(samples|tets|cat|nlp|guard|total)$/ && $(i+1) ~ /s$/) {
        v = $(i+1); sub(/s$/, "", v); t[$i, n] = v }
    }
    function med(key,   i, m, a, tmp, j) {
      m = 0; for (i = 1; i <= n; ++i) a[++m] = (key == "sites") ? sites[i] : (key == "ntets") ? tets[i] : (key == "cons") ? cons[i] : t[key, i]
      for (i = 1; i <= m; ++i) for (j = i + 1; j <= m; ++j) if (a[j] + 0 < a[i] + 0) { tmp = a[i]; a[i] = a[j]; a[j] = tmp }
      return (m % 2) ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2
    }
    END { if (n == 0) { print "none"; exit }
      printf "%d %d %d %d %.2f %.2f %.2f %.2f %.2f %.2f\n", n, med("sites"), med("ntets"), med("cons"),
        med("total"), med("samples"), med("tets"), med("cat"), med("nlp"), med("guard") }' "$dir/stderr.txt")
  if [ "$stats" = none ]; then
    echo "iteration_bench: N=$n: no growth iteration finished within $limit s (raise TIME_LIMIT_$n)" >&2
    failed=1
    continue
  fi
  read -r iters sites tets cons total samples ttets cat nlp guard <<< "$stats"
  rss=$(awk '{ printf "%.2f", $1 / 1048576 }' "$dir/maxrss_kb.txt")
  rows+=("$(printf '| %s | %s | %s | %s / %s / %s | %.2f s | %s / %s / %s / %s / %s | %s GB |' \
    "$n" "$selected" "$iters" "$sites" "$tets" "$cons" "$total" "$samples" "$ttets" "$cat" "$nlp" "$guard" "$rss")")
done

echo "ipack $ipack, $state, $(date -u '+%Y-%m-%d %H:%M UTC'), spheres $sphere (volume $v), r = 0.3, --iterations 1"
echo
echo "| objects | selected | iterations timed | sites / tets / constraints (median) | total per iteration (median) | samples / tets / cat / nlp / guard, s (medians) | peak RSS |"
echo "|---|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
exit "$failed"
