#!/usr/bin/env bash
# Large pack (issue 12 §5): COUNT copies each of six real CGAL demo meshes (default 100 each,
# 600 candidates), normalized to one bounding-box diagonal (bench/make_mixed_scene.py), in a box
# where the candidates hold 60 % of the volume, so that 40 % coverage means two thirds of
# them (400 objects of average volume). Default flags except --seed, --time-limit, --threads.
#   bench/large_bench.sh [IPACK_OR_BUILD_DIR]      (default build/bin/ipack)
# Environment: TIME_LIMIT (default 900), THREADS (default 2), SEED (default 1), COUNT (default 100),
# WORK_LIMIT (optional --work-limit), OUT (default out/bench/large), MESHES (default below),
# EXTRA_ARGS (further `ipack pack` flags: a finding about the defaults, not a result).
# Prints: the command, certified coverage and counts, peak RSS (report.json), the stages and
# full-size count / grown coverage over time (from the -v progress lines), and the pipeline
# the scene chose (report.json "pipeline").
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/bench/bench_lib.sh"
ipack=$(resolve_ipack "${1:-}")
state=${TREE_STATE:-$(tree_state)}
out=${OUT:-$root/out/bench/large}
count=${COUNT:-100}
cgal=$root/data/cgal
[ -f "$cgal/bunny00.off" ] || cgal=/work/main/data/cgal
read -r -a meshes <<< "${MESHES:-bunny00 bear elephant homer pinion triceratops}"
paths=()
for m in "${meshes[@]}"; do paths+=("$cgal/$m.off"); done
mkdir -p "$out"
python3 "$root/bench/make_mixed_scene.py" "$out/scene" "${paths[@]}" --count "$count" --box-fill 0.6 > "$out/scene.txt"
rm -rf "$out/result"
cmd=("$ipack" pack "$out/scene/mixed_box.json" --seed "${SEED:-1}" --time-limit "${TIME_LIMIT:-900}"
     --threads "${THREADS:-2}" --out "$out/result" -v)
[ -n "${WORK_LIMIT:-}" ] && cmd+=(--work-limit "$WORK_LIMIT")
read -r -a extra <<< "${EXTRA_ARGS:-}"
cmd+=("${extra[@]}")
printf '%q ' "${cmd[@]}" > "$out/command.txt"
echo "large_bench: ${cmd[*]}" >&2
rc=0
"${cmd[@]}" > "$out/stdout.txt" 2> "$out/stderr.txt" || rc=$?
report=$out/result/report.json
[ -f "$report" ] || { echo "large_bench: ipack pack exited $rc without a report (log $out/stderr.txt)" >&2; exit 1; }
vrc=$(validate_rc "$ipack" "$out/result/layout.json" "$out/validate.txt")
echo "ipack $ipack, $state, $(date -u '+%Y-%m-%d %H:%M UTC'); $(cat "$out/scene.txt")"
echo
echo '```'
cat "$out/command.txt"; echo
echo '```'
python3 - "$report" "$out/stderr.txt" "$vrc" <<'PY'
import json, re, sys
r = json.load(open(sys.argv[1]))
c = r["counts"]
print(f"\ncertified {r['certified']} (validate exit {sys.argv[3]}), coverage {100 * r['coverage']:.2f} %, "
      f"{c['placed']} placed of {c['candidates']} candidates ({c['selected']} selected, "
      f"{c['dropped_below_full_size']} dropped below full size), {r['seconds']:.0f} s, "
      f"peak RSS {r['peak_rss_bytes'] / 2**30:.2f} GB, pipeline {r.get('pipeline', {}).get('path', 'growth')}\n")
print("| stage | seconds | full size before → after | full-size coverage after |")
print("|---|---|---|---|")
for s in r["stages"]:
    fs = s.get("full_size", [0, 0]); fc = s.get("full_size_coverage", [0, 0])
    print(f"| {s['stage']} | {s['seconds']:.1f} | {fs[0]} → {fs[1]} | {100 * fc[1]:.2f} % |")
# "[  153.2 s, ...] stage ...   full size   44/64   (44 in play)  coverage  66.11 %"
line = re.compile(r"^\[\s*([\d.]+) s.*full size\s+(\d+)/(\d+).*coverage\s+([\d.]+) %")
series, next_t = [], 0.0
for l in open(sys.argv[2]):
    # A fill newcomer's growth among its neighbours reports that local scene's counts.
    m = None if "fill growth" in l else line.match(l)
    if m and float(m.group(1)) >= next_t:
        series.append(m.groups()); next_t = float(m.group(1)) + 60.0
print("\n| time | full size / in play | coverage (grown) |")
print("|---|---|---|")
for t, f, n, cov in series:
    print(f"| {float(t):.0f} s | {f} / {n} | {cov} % |")
PY
