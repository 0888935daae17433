#!/usr/bin/env bash
# Extracts selected closed meshes from Debian's libcgal-demo package into
# data/cgal/ (gitignored), checks each with `ipack info`, and decimates those
# above ~2,000 vertices with `ipack simplify` (Lindstrom-Turk), as the paper
# did. Idempotent: meshes already in data/cgal/ that pass `ipack info` are kept,
# and meshes recorded in data/cgal/SKIPPED.txt (defective) are not retried;
# delete data/cgal/ to start over.
#
# usage: data/fetch_cgal_meshes.sh [path/to/ipack]     (default: build/bin/ipack)
# needs: apt-get (the package archive), dpkg, tar; no root needed.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ipack="${1:-${IPACK:-$here/../build/bin/ipack}}"
out="$here/cgal"
target_vertices=2000
# Closed meshes of the package that pass every check. bull, cow and camel are
# in the list of the issue/paper style but CGAL's copies self-intersect: they
# are tried and reported as skipped.
meshes=(bunny00 elephant knot1 knot2 homer dino armadillo femur hand rotor spool joint
        triceratops cactus bear anchor pinion handle eight bull)

[[ -x "$ipack" ]] || { echo "fetch_cgal_meshes: ipack not found at $ipack (build first or pass its path)" >&2; exit 2; }
mkdir -p "$out"

skiplist="$out/SKIPPED.txt"
touch "$skiplist"
missing=()
for m in "${meshes[@]}"; do
  if [[ -f "$out/$m.off" ]] && "$ipack" info "$out/$m.off" > /dev/null 2>&1; then continue; fi
  if grep -q "^$m.off:" "$skiplist"; then continue; fi
  missing+=("$m")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "fetch_cgal_meshes: nothing to do: $(ls "$out"/*.off 2>/dev/null | wc -l) meshes in $out, $(wc -l < "$skiplist") skipped (see $skiplist)"
  exit 0
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
( cd "$work" && apt-get download libcgal-demo > /dev/null 2>&1 ) || {
  echo "fetch_cgal_meshes: 'apt-get download libcgal-demo' failed (no package archive?)" >&2; exit 2; }
deb="$(ls "$work"/libcgal-demo_*.deb)"
echo "fetch_cgal_meshes: $(basename "$deb")"
dpkg -x "$deb" "$work/pkg"
tarball="$work/pkg/usr/share/doc/libcgal-dev/data.tar.gz"
[[ -f "$tarball" ]] || { echo "fetch_cgal_meshes: $tarball not in the package" >&2; exit 2; }
members=()
for m in "${missing[@]}"; do members+=("data/meshes/$m.off"); done
tar xzf "$tarball" -C "$work" "${members[@]}"

kept=0 skipped=0
skip() {  # name reason
  echo "  skip $1: $2"
  echo "$1: $2" >> "$skiplist"
  skipped=$((skipped + 1))
}
for m in "${missing[@]}"; do
  src="$work/data/meshes/$m.off"
  if ! report="$("$ipack" info "$src" 2>&1)"; then
    skip "$m.off" "$(echo "$report" | grep DEFECT | sed 's/^ *DEFECT: [^:]*: //')"; continue
  fi
  vertices="$(echo "$report" | awk '/^  vertices/ {print $2}')"
  if (( vertices > target_vertices )); then
    if ! "$ipack" simplify "$src" "$work/$m.off" --vertices "$target_vertices" > /dev/null 2>"$work/err"; then
      skip "$m.off" "simplify failed: $(head -1 "$work/err")"; continue
    fi
    if ! "$ipack" info "$work/$m.off" > "$work/report" 2>&1; then
      skip "$m.off" "decimated to $target_vertices vertices, it is defective: $(grep DEFECT "$work/report" | sed 's/^ *DEFECT: [^:]*: //')"; continue
    fi
    mv "$work/$m.off" "$out/$m.off"
    echo "  $m.off: $vertices -> $(awk '/^  vertices/ {print $2}' "$work/report") vertices"
  else
    cp "$src" "$out/$m.off"
    echo "  $m.off: $vertices vertices (kept as is)"
  fi
  kept=$((kept + 1))
done
echo "fetch_cgal_meshes: $kept new meshes in $out, $skipped skipped"
