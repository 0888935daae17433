#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install, build, run the test suite,
# then a short fuzz of every file reader when clang and libFuzzer are present.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j2 --timeout 600
if command -v clang++-14 >/dev/null && ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  IPACK_FUZZ_NO_INSTALL=1 scripts/fuzz.sh "${IPACK_CI_FUZZ_SECONDS:-10}"
else
  echo "fuzz: skipped (clang++-14 or libFuzzer not installed; apt-get install clang-14 libclang-rt-14-dev, then scripts/fuzz.sh)"
fi
