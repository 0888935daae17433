#!/usr/bin/env bash
# Issue 12 §1-2: the hole detectors compared, and the feasibility screen's savings.
#   bench/holes_bench.sh [BUILD_DIR] [detectors|screen|all]   (default build, all)
# detectors: engine/combinatorial/hole_detection.h's three detectors (exact probes, the free-space
#   field's maxima, Delaunay circumspheres) by bench/holes_bench.cpp on each fig10a layout and on a
#   ~1,000-bunny jittered grid (bench/make_grid_layout.py, certified by `ipack validate` first):
#   holes found, the largest (exact), seconds.
# screen: hole filling alone (holes_bench --fill 4) on each fig10a layout with the bunnies missing
#   to make 40, the feasibility screen off and on (same seed): certified count, trials made / saved.
# fig10a layouts: $LAYOUTS (space-separated layout.json files; BENCHMARKS.md used checkpoints of
#   `ipack pack` copied after growth and after relaxation), else the final layouts of
#   `ipack pack` on fig10a, seeds 1-3, --threads 1 --work-limit $WORK (20+ min each when loaded).
# Environment: LAYOUTS, WORK (default 15000), OUT (default out/bench/holes), GRID_N (11), GRID_EMPTY (0.25).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/bench/bench_lib.sh"
build=${1:-$root/build}
what=${2:-all}
ipack=$(resolve_ipack "$build")
out=${OUT:-$root/out/bench/holes}
work=${WORK:-15000}
mkdir -p "$out"
cmake --build "$build" --target holes_bench -j2 > "$out/build.log"
tool=$build/bin/holes_bench
[ -x "$tool" ] || tool=$build/holes_bench

bunny=$root/data/cgal/bunny00.off
[ -f "$bunny" ] || "$root/data/fetch_cgal_meshes.sh" "$ipack" >&2
# Fig. 10a's container as bench/pack_bench.sh makes it: 25 bunnies are 45 % of the cube.
v=$("$ipack" info "$bunny" | awk '$1 == "volume" { print $2 }')
side=$(python3 -c "print(repr((25 * $v / 0.45) ** (1 / 3)))")
"$ipack" shapes box --size "$side" "$side" "$side" --out "$out/fig10a_container.off" > /dev/null

# The fig10a layouts: $LAYOUTS, or `ipack pack` runs (seeds 1-3).
fig10a_layouts() {
  if [ -n "${LAYOUTS:-}" ]; then
    echo "$LAYOUTS"
    return
  fi
  local seed list=()
  for seed in 1 2 3; do
    local dir=$out/fig10a/seed$seed
    mkdir -p "$dir"
    [ -f "$dir/report.json" ] || nice -n 10 "$ipack" pack --container "$out/fig10a_container.off" --object "$bunny:40" \
      --seed "$seed" --threads 1 --work-limit "$work" --quiet --out "$dir" || true
    list+=("$dir/layout.json")
  done
  echo "${list[@]}"
}

detectors() {
  echo "| layout | objects | detector | holes (r ≥ min) | largest empty ball (exact) | seconds | notes |"
  echo "|---|---|---|---|---|---|---|"
  local layouts
  read -r -a layouts <<< "$(fig10a_layouts)"
  local grid=$out/grid
  python3 "$root/bench/make_grid_layout.py" "$bunny" "$grid" "${GRID_N:-11}" "${GRID_EMPTY:-0.25}" 1 > "$grid.txt"
  local rc
  rc=$(validate_rc "$ipack" "$grid/layout.json" "$grid/validate.txt")
  [ "$rc" = 0 ] || { echo "holes_bench: the grid layout is not certified (validate exit $rc)" >&2; exit 1; }
  layouts+=("$grid/layout.json")
  for layout in "${layouts[@]}"; do
    local rows=$out/$(echo "$layout" | tr '/' '_').holes.jsonl
    nice -n 10 "$tool" "$layout" > "$rows" || true
    python3 - "$rows" <<'PY'
import json, sys
for line in open(sys.argv[1]):
    r = json.loads(line)
    notes = ''
    if r['detector'] == 'field':
        notes = 'h %.3g, %d voxels, %.1f MB; build %.2f s, maxima + exact climb %.2f s; one object moved %.4f s, %d voxels' % (
            r['voxel_size'], r['voxels'], r['memory_mb'], r['build_seconds'], r['find_seconds'], r['move_seconds'],
            r['move_voxels_visited'])
    if r['detector'] == 'probes':
        notes = '%d probes' % r['probes']
    print('| %s | %d | %s | %d | %.4f | %.2f | %s |' % (r['layout'], r['objects'], r['detector'], r['holes'],
          r['largest'], r['seconds'], notes))
PY
  done
}

screen() {
  echo "| layout | screen | full size before → after | full-size coverage | trials made | trials saved | pairs rejected | seconds |"
  echo "|---|---|---|---|---|---|---|---|"
  local layouts seed=0
  read -r -a layouts <<< "$(fig10a_layouts)"
  for layout in "${layouts[@]}"; do
    seed=$((seed + 1))
    local n
    n=$(python3 -c "import json, sys; print(40 - len(json.load(open(sys.argv[1]))['items']))" "$layout")
    for on in 0 1; do
      nice -n 10 "$tool" "$layout" --fill 4 --extra "$n" --screen "$on" --seed "$seed" | python3 -c "
import json, re, sys
r = json.loads(sys.stdin.read())
m = re.search(r'rejected (\d+) shape-hole pairs, saved (\d+) trials, (\d+) trials made', r['screen_line'])
rej, saved, made = m.groups() if m else ('-', '-', '-')
print('| %s | %d | %d → %d | %.4f | %s | %s | %s | %.1f |' % (r['layout'], r['screen'], r['full_size_before'],
      r['full_size_after'], r['full_size_coverage'], made, saved, rej, r['seconds']))"
    done
  done
}

case $what in
  detectors) detectors ;;
  screen) screen ;;
  all) detectors; echo; screen ;;
  *) echo "holes_bench: unknown part '$what' (detectors, screen, all)" >&2; exit 2 ;;
esac
