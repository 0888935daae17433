#!/usr/bin/env bash
# Builds ipack and its whole test suite with AddressSanitizer + UBSan (GCC,
# -O1 -g, in build-asan/) and runs every test (ctest). Any sanitizer report
# fails the test that triggered it: UBSan does not recover, ASan aborts, and
# LeakSanitizer reports at exit. Extra ctest arguments are passed on
# (e.g. -R 'geometry:'). Takes long on 2 cores: see RELIABILITY.md.
#
# Usage: scripts/check-sanitizers.sh [CTEST_ARGS...]
set -euo pipefail
cd "$(dirname "$0")/.."
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(pwd)}"
sanitize="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# RelWithDebInfo at -O1 keeps NDEBUG: the configuration that ships, with sanitizers.
start=$(date +%s)
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$sanitize" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" "${launcher[@]}" >/dev/null
cmake --build build-asan -j2
echo "check-sanitizers: build took $(( $(date +%s) - start )) s"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}"
export LSAN_OPTIONS="suppressions=$(pwd)/tests/sanitizers/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"  # third-party only, documented there
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
start=$(date +%s)
ctest --test-dir build-asan --output-on-failure -j2 --timeout 3000 "$@"
echo "check-sanitizers: tests took $(( $(date +%s) - start )) s"
