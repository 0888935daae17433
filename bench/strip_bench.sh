#!/usr/bin/env bash
# Strip packing (issue 13 §2): the 21 items of strip21 (7 shapes x 3, bench/strip21_scene.py)
# in a 4 x 4 footprint, as low as possible, against sparrow-3d's height-over-time points
# measured on this machine kind with 2 workers (4.12 at 5 s, 3.56 at 20 s, 3.24 at 60 s).
#   bench/strip_bench.sh [IPACK_OR_BUILD_DIR]      (default build/bin/ipack)
# Environment: SEEDS (default "1 2 3"; the table shows medians), LIMITS (seconds, default
# "5 20 60"), THREADS (default 2, as the peer's 2 workers), OUT (default out/bench/strip).
# Each run is a separate `ipack pack --minimize-height --time-limit L` (the clock includes
# loading the meshes); every layout is re-checked by `ipack validate`, exit 1 if one fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/bench/bench_lib.sh"
ipack=$(resolve_ipack "${1:-}")
state=${TREE_STATE:-$(tree_state)}
seeds=${SEEDS:-1 2 3}
limits=${LIMITS:-5 20 60}
threads=${THREADS:-2}
out=${OUT:-$root/out/bench/strip}
mkdir -p "$out"
python3 "$root/bench/strip21_scene.py" "$out/meshes" > /dev/null
objects=()
for shape in box tetra octa hexprism lshape sphere torus; do objects+=(--object "$out/meshes/$shape.off:3"); done

declare -A peer=([5]=4.12 [20]=3.56 [60]=3.24)
echo "strip21, footprint 4 x 4, --threads $threads, $state, $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-8s %-6s %-8s %-8s %-9s %s\n' limit seed height density certified command
failed=0
for limit in $limits; do
  heights=()
  for seed in $seeds; do
    dir="$out/t${limit}_s$seed"
    cmd=("$ipack" pack --minimize-height --footprint 4 4 "${objects[@]}" --threads "$threads" --time-limit "$limit"
         --seed "$seed" --quiet --out "$dir")
    "${cmd[@]}" > "$dir.log" 2>&1 || true
    rc=$(validate_rc "$ipack" "$dir/layout.json" "$dir.validate")
    [ "$rc" = 0 ] || failed=1
    h=$(json_get "$dir/report.json" height)
    d=$(json_get "$dir/report.json" density)
    heights+=("$h")
    printf '%-8s %-6s %-8.4f %-8.4f %-9s %s\n' "$limit" "$seed" "$h" "$d" "$([ "$rc" = 0 ] && echo yes || echo NO)" \
      "ipack pack --minimize-height --footprint 4 4 --object MESHES/{box,tetra,octa,hexprism,lshape,sphere,torus}.off:3 --threads $threads --time-limit $limit --seed $seed"
  done
  m=$(printf '%s\n' "${heights[@]}" | median)
  printf 'median at %s s: height %.4f, density %.4f (peer sparrow-3d: %s)\n' "$limit" "$m" \
    "$(awk -v h="$m" 'BEGIN { printf "%.4f", 20.5843 / (16 * h) }')" "${peer[$limit]:-n/a}"
done
exit $failed
