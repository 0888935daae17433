#!/usr/bin/env bash
# Installs ipack's build and test dependencies from Debian 12 packages.
# Idempotent: skips apt-get when every package is already installed.
set -euo pipefail
# What the build links and the tests use, nothing more (README "Dependencies").
packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config ccache
  # the library and the program
  libopenvdb-dev libboost-iostreams-dev libtbb-dev libblosc-dev
  libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev
  libnlopt-dev libcli11-dev nlohmann-json3-dev lib3mf-dev libzip-dev libpng-dev
  # object swapping: LEMON's network simplex for the assignment (header + static lib)
  liblemon-dev
  # ipack view: three.js r111, inlined into its pages (run time)
  libjs-three
  # the tests (GMP above serves their brute-force exact check too)
  catch2 libopenmesh-dev
  # the viewer test opens ipack view's pages in headless Chromium (label "browser")
  chromium
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
