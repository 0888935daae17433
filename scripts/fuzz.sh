#!/usr/bin/env bash
# Builds the libFuzzer harnesses of the file readers (tests/fuzz/, clang,
# ASan + UBSan, in build-fuzz/) and runs each for SECONDS (default 30), one
# after another, one process each. Fails if any harness finds a crash, leak,
# timeout or out-of-memory; the input that did it is left in
# build-fuzz/artifacts/<harness>/ and the log in build-fuzz/logs/<harness>.log.
#
# Usage: scripts/fuzz.sh [SECONDS] [HARNESS...]   (harnesses: see tests/fuzz/CMakeLists.txt)
# Installs clang-14 and libclang-rt-14-dev (libFuzzer) when missing, unless
# IPACK_FUZZ_NO_INSTALL=1. Corpora found so far are kept in build-fuzz/corpus/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
[ $# -gt 0 ] && shift
all=(off obj stl_ascii stl_binary ply_ascii ply_binary 3mf layout scene)
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=("${all[@]}")

fuzzer_lib=/usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a
if ! command -v clang++-14 >/dev/null || ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  if [ "${IPACK_FUZZ_NO_INSTALL:-0}" = 1 ]; then
    echo "fuzz: clang++-14 or libFuzzer ($fuzzer_lib) missing" >&2
    exit 1
  fi
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends clang-14 libclang-rt-14-dev
fi

build_start=$(date +%s)
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(pwd)}"
# -O1 -g with assertions on: the speed of a fuzz build without hiding bugs
# behind NDEBUG (Eigen's and libstdc++'s checks stay in).
cmake -S . -B build-fuzz -G Ninja -DIPACK_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1" "${launcher[@]}" >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build build-fuzz -j2 --target "${targets[@]}"
echo "fuzz: build took $(( $(date +%s) - build_start )) s"

mkdir -p build-fuzz/logs
# Third-party leaks only, each documented in the file.
export LSAN_OPTIONS="suppressions=$(pwd)/tests/sanitizers/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
failed=()
summary=build-fuzz/summary.txt
: > "$summary"
for h in "${harnesses[@]}"; do
  dict=tests/fuzz/dict/$h.dict
  [ -f "$dict" ] || dict=tests/fuzz/dict/${h%_*}.dict  # ply_ascii and ply_binary share ply.dict
  corpus=build-fuzz/corpus/$h
  artifacts=build-fuzz/artifacts/$h
  mkdir -p "$corpus" "$artifacts"
  seeds=(tests/fuzz/corpus/"$h")
  [ -d tests/fuzz/regressions/"$h" ] && seeds+=(tests/fuzz/regressions/"$h")
  args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384
        -print_final_stats=1 -artifact_prefix="$artifacts/")
  [ -f "$dict" ] && args+=(-dict="$dict")
  log=build-fuzz/logs/$h.log
  start=$(date +%s)
  set +e
  build-fuzz/bin/fuzz_"$h" "${args[@]}" "$corpus" "${seeds[@]}" >"$log" 2>&1
  rc=$?
  set -e
  took=$(( $(date +%s) - start ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  line="$h: ${took} s, ${execs:-?} executions, corpus $(ls "$corpus" | wc -l) files, exit $rc"
  echo "fuzz: $line" | tee -a "$summary"
  if [ $rc -ne 0 ]; then
    failed+=("$h")
    grep -E "ERROR|SUMMARY|runtime error|Test unit written|abort" "$log" | head -20 >&2 || true
  fi
done
# The last line is the plain "N passed, N failed" summary that CI reads.
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (inputs in build-fuzz/artifacts/, logs in build-fuzz/logs/)" >&2
  echo "fuzz: $(( ${#harnesses[@]} - ${#failed[@]} )) passed, ${#failed[@]} failed"
  exit 1
fi
echo "fuzz: ${#harnesses[@]} harnesses, ${seconds} s each, no crash, leak or timeout"
echo "fuzz: ${#harnesses[@]} passed, 0 failed"
