#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install, build, pack the shipped
# default scene, certify it, and say where the result is.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=out/demo
build/bin/ipack pack data/scenes/demo.json --out "$out"
build/bin/ipack validate "$out/layout.json"
build/bin/ipack render "$out/layout.json" --out "$out/layout.png"
build/bin/ipack view "$out/layout.json" --out "$out/view.html"
echo
echo "result: $(pwd)/$out  (layout.json, packed.ply, packed.3mf, report.json, layout.png, view.html: open it in a browser)"
