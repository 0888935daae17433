#!/usr/bin/env bash
# `ipack grow` (one object, free rotation, no barrier) in a sphere and in a torus container,
# against the analytic optimum where one exists (bench/analytic_bounds.py).
#   bench/grow_bench.sh [IPACK_OR_BUILD_DIR]      (default build/bin/ipack)
# Environment: RUNS=N seeds per scene (default 3; the table shows medians), OUT (default
# out/bench/grow). Every result is re-checked by `ipack validate`; exit 1 if one fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/bench/bench_lib.sh"
ipack=$(resolve_ipack "${1:-}")
state=${TREE_STATE:-$(tree_state)}  # at start: the tree may move during a long run
runs=${RUNS:-3}
out=${OUT:-$root/out/bench/grow}
mkdir -p "$out"

# Radius 1, fine tessellation: its faces are within 0.11 % of the true sphere.
"$ipack" shapes sphere --radius 1 --segments 96 --rings 48 --out "$out/sphere.off" > /dev/null
"$ipack" shapes cube --size 1 --out "$out/cube.off" > /dev/null
"$ipack" shapes box --size 1 0.6 0.4 --out "$out/box.off" > /dev/null
"$ipack" shapes tetrahedron --size 1 --out "$out/tetrahedron.off" > /dev/null
# The same shapes at edge 2 (final scales below 1): growth should be scale-invariant.
"$ipack" shapes cube --size 2 --out "$out/cube_edge2.off" > /dev/null
"$ipack" shapes tetrahedron --size 2 --out "$out/tetrahedron_edge2.off" > /dev/null
"$ipack" shapes l-piece --size 1 --index 0 --out "$out/l_piece.off" > /dev/null
"$ipack" shapes torus --major 1 --minor 0.25 --out "$out/torus.off" > /dev/null
torus_container=$root/data/scenes/torus_container.off

scenes=(
  "cube-in-sphere $out/sphere.off $out/cube.off"
  "cube-edge2-in-sphere $out/sphere.off $out/cube_edge2.off"
  "box-1x0.6x0.4-in-sphere $out/sphere.off $out/box.off"
  "tetrahedron-in-sphere $out/sphere.off $out/tetrahedron.off"
  "tetrahedron-edge2-in-sphere $out/sphere.off $out/tetrahedron_edge2.off"
  "l-piece-in-sphere $out/sphere.off $out/l_piece.off"
  "torus-in-sphere $out/sphere.off $out/torus.off"
  "cube-in-torus $torus_container $out/cube.off"
)

failed=0
rows=()
for entry in "${scenes[@]}"; do
  read -r name container object <<< "$entry"
  scales=() secs=() walls=() iters=() certified=0 notes=""
  for ((seed = 1; seed <= runs; ++seed)); do
    dir=$out/$name/seed$seed
    rm -rf "$dir"
    mkdir -p "$dir"
    cmd=("$ipack" grow --container "$container" --object "$object" --seed "$seed" --out "$dir/result")
    printf '%q ' "${cmd[@]}" > "$dir/command.txt"
    start=$(now)
    rc=0
    "${cmd[@]}" > "$dir/stdout.txt" 2> "$dir/stderr.txt" || rc=$?
    walls+=("$(elapsed "$start")")
    if [ "$rc" != 0 ]; then
      echo "grow_bench: $name seed $seed: ipack grow exited $rc (log $dir/stderr.txt)" >&2
      notes+="seed $seed: grow exit $rc; "
      failed=1
      continue
    fi
    scales+=("$(awk '$1 == "scale" { print $2 }' "$dir/stdout.txt")")
    secs+=("$(awk '$1 == "seconds" { print $2 }' "$dir/stdout.txt")")
    iters+=("$(awk '$1 == "iterations" { print $2 }' "$dir/stdout.txt")")
    vrc=$(validate_rc "$ipack" "$dir/result/layout.json" "$dir/validate.txt")
    if [ "$vrc" = 0 ]; then
      certified=$((certified + 1))
    else
      echo "grow_bench: $name seed $seed: NOT certified (validate exit $vrc): $ipack validate $dir/result/layout.json" >&2
      notes+="seed $seed: validate exit $vrc; "
      failed=1
    fi
  done
  ref="no closed form"
  if [ "$container" = "$out/sphere.off" ]; then
    read -r rho r_in big_r lower upper < <(python3 "$root/bench/analytic_bounds.py" "$container" "$object")
    ref=$(printf 'true sphere %.4f; faceted sphere in [%.4f, %.4f]' "$upper" "$lower" "$upper")
    m=$(printf '%s\n' "${scales[@]:-}" | median)
    gap=$(awk -v s="$m" -v u="$upper" 'BEGIN { printf "%.2f %%", 100 * (1 - s / u) }')
    ref+="; median short of the true sphere by $gap"
  fi
  range=$(printf '%s\n' "${scales[@]:-}" | sort -g | awk 'NR == 1 { lo = $1 } { hi = $1 } END { printf "%.4f–%.4f", lo, hi }')
  rows+=("$(printf '| %s | %.4f (%s) | %s | %.3f s | %.3f s | %d/%d | %s | %s |' "$name" \
    "$(printf '%s\n' "${scales[@]:-}" | median)" "$range" "$(printf '%s\n' "${iters[@]:-}" | median)" \
    "$(printf '%s\n' "${secs[@]:-}" | median)" "$(printf '%s\n' "${walls[@]}" | median)" \
    "$certified" "$runs" "$ref" "${notes:-}")")
done

echo "ipack $ipack, $state, $(date -u '+%Y-%m-%d %H:%M UTC'), RUNS=$runs (seeds 1..$runs)"
echo
echo "| scene | scale, median (range) | iterations | solver time (median) | process wall (median) | certified (validate) | analytic optimum | notes |"
echo "|---|---|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
exit "$failed"
