#!/usr/bin/env bash
# How many of the CGAL demo meshes that `ipack info` refuses `ipack repair`
# makes usable (issue 14, section 2). The meshes are those of Debian's
# libcgal-demo package (data/meshes/*.off|ply|stl in its data.tar.gz, as
# data/fetch_cgal_meshes.sh extracts them) with fewer than 30,000 faces. For
# each: `ipack info`; if refused, `ipack repair IN OUT` and `ipack info OUT`.
# Prints one line per refused mesh and a table per defect (the first defect
# `ipack info` names): refused, made usable, still refused.
#
# usage: bench/repair_bench.sh [path/to/ipack | build dir] [work dir]
#   work dir (default: a temporary one, removed) keeps the repaired meshes and
#   the per-mesh logs when given.
# needs: apt-get (the package archive), dpkg, tar, timeout.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$root/bench/bench_lib.sh"
ipack="$(resolve_ipack "${1:-}")"
max_faces=30000
per_mesh_seconds=600  # a repair that takes longer counts as failed

if [[ -n "${2:-}" ]]; then
  work="$2"; mkdir -p "$work"
else
  work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fi
if [[ ! -d "$work/data/meshes" ]]; then
  ( cd "$work" && apt-get download libcgal-demo > /dev/null 2>&1 ) || {
    echo "repair_bench: 'apt-get download libcgal-demo' failed (no package archive?)" >&2; exit 2; }
  dpkg -x "$work"/libcgal-demo_*.deb "$work/pkg"
  tar xzf "$work/pkg/usr/share/doc/libcgal-dev/data.tar.gz" -C "$work" --wildcards \
    'data/meshes/*.off' 'data/meshes/*.ply' 'data/meshes/*.stl'
fi
mkdir -p "$work/repaired" "$work/logs"

total=0 clean=0 refused=0 usable=0 off_total=0 off_refused=0 off_usable=0
declare -A refused_by usable_by left_by
for mesh in "$work"/data/meshes/*.{off,ply,stl}; do
  [[ -f "$mesh" ]] || continue
  name="$(basename "$mesh")"
  report="$("$ipack" info "$mesh" 2>/dev/null)" && rc=0 || rc=$?
  faces="$(echo "$report" | awk '/^  faces/ {print $2}')"
  # Unreadable files (no face count) are not meshes of the set.
  [[ -n "$faces" ]] && (( faces < max_faces )) || continue
  total=$((total + 1))
  is_off=0; [[ "$name" == *.off ]] && is_off=1
  off_total=$((off_total + is_off))
  if (( rc == 0 )); then clean=$((clean + 1)); continue; fi
  refused=$((refused + 1))
  off_refused=$((off_refused + is_off))
  defect="$(echo "$report" | grep -o '\[[a-z-]*\]$' | tr -d '[]')"
  refused_by[$defect]=$(( ${refused_by[$defect]:-0} + 1 ))
  out="$work/repaired/${name%.*}.off"
  start="$(now)"
  if timeout "$per_mesh_seconds" "$ipack" repair "$mesh" "$out" > "$work/logs/$name.repair" 2>&1 &&
     "$ipack" info "$out" > "$work/logs/$name.info" 2>&1; then
    usable=$((usable + 1))
    off_usable=$((off_usable + is_off))
    usable_by[$defect]=$(( ${usable_by[$defect]:-0} + 1 ))
    verdict="usable ($(grep -o 'volume.*' "$work/logs/$name.repair" | tail -1))"
  else
    left="$(grep -o 'cannot be repaired: .*' "$work/logs/$name.repair" | head -1 | cut -c 21-)" || true
    [[ -n "$left" ]] || left="$(tail -1 "$work/logs/$name.repair")"
    left_by[$defect]=$(( ${left_by[$defect]:-0} + 1 ))
    verdict="refused: $left"
  fi
  printf '%-28s %6d faces  %-26s %7.1f s  %s\n' "$name" "$faces" "$defect" "$(elapsed "$start")" "$verdict"
done

echo
echo "repair_bench: $total meshes under $max_faces faces, $clean pass ipack info, $refused refused;"
echo "repair_bench: ipack repair makes $usable of the $refused usable (pass ipack info afterwards)"
echo "repair_bench: .off files only: $off_total meshes, $off_refused refused, $off_usable made usable"
printf '%-26s %8s %8s %8s\n' "first defect" refused usable left
for d in "${!refused_by[@]}"; do
  printf '%-26s %8d %8d %8d\n' "$d" "${refused_by[$d]}" "${usable_by[$d]:-0}" "${left_by[$d]:-0}"
done | sort
