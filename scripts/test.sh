#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install, build, run the test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j2 --timeout 600
