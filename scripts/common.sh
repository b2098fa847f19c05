# Shared by demo.sh and test.sh: configure and build shadowkit with the Debian packages.
# Usage: source scripts/common.sh; configure_and_build BUILD_DIR [cmake args...] -- [targets...]
set -euo pipefail

SHADOWKIT_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
JOBS=${JOBS:-$(nproc)}
# The sanitizer builds (ASan + UBSan, clang for libFuzzer). CI's (scripts/test.sh): one tree
# for the parsing tests, the renderer's chosen cases (label sanitize-render) and the fuzz
# harnesses, so that libgeom's CGAL units compile once; scripts/sanitize-render.sh --all
# runs the renderer's whole suite in a tree of its own.
SANITIZE_BUILD_ARGS=(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
  -DSHADOWKIT_FUZZ=ON -DSHADOWKIT_WERROR=ON -DSHADOWKIT_BUILD_BENCHMARKS=OFF)
SANITIZE_RENDER_BUILD_ARGS=(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
  -DSHADOWKIT_SANITIZE=ON -DSHADOWKIT_WERROR=ON -DSHADOWKIT_BUILD_BENCHMARKS=OFF)
# Mesa (llvmpipe) keeps allocations past exit that LeakSanitizer reports: suppressed by
# library name, never shadowkit's own.
SANITIZE_ENV=(ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
  "LSAN_OPTIONS=suppressions=$SHADOWKIT_ROOT/tests/sanitize/lsan.supp:print_suppressions=0")

configure_and_build() {
  local build_dir=$1
  shift
  local cmake_args=()
  while (($# > 0)) && [[ $1 != "--" ]]; do
    cmake_args+=("$1")
    shift
  done
  (($# > 0)) && shift
  cmake -S "$SHADOWKIT_ROOT" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}"
  if (($# > 0)); then
    local targets=()
    for t in "$@"; do targets+=(--target "$t"); done
    cmake --build "$build_dir" -j "$JOBS" "${targets[@]}"
  else
    cmake --build "$build_dir" -j "$JOBS"
  fi
}

# Runs ctest with the given arguments, then prints how many tests ran and how many were
# skipped (in CI a skip is a failure: tests/support/skip.hpp). Returns ctest's status.
run_ctest() {
  local log
  log=$(mktemp)
  local status=0
  ctest "$@" 2>&1 | tee "$log" || status=$?
  local ran skipped
  ran=$(grep -cE '^ *[0-9]+/[0-9]+ Test +#[0-9]+:' "$log" || true)
  skipped=$(grep -c '\*\*\*Skipped' "$log" || true)
  echo "shadowkit: ctest $*: $ran tests ran, $skipped skipped"
  rm -f "$log"
  return "$status"
}
