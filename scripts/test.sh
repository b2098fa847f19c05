#!/usr/bin/env bash
# Fresh Debian 12 machine -> installed dependencies, a warning-free build, every test, and the
# input-parsing tests, a subset of the renderer's and a short fuzzing run under
# AddressSanitizer + UndefinedBehaviorSanitizer.
source "$(dirname "$0")/common.sh"
bash "$SHADOWKIT_ROOT/scripts/install-deps.sh"
if ! bash "$SHADOWKIT_ROOT/scripts/install-gltf-validator.sh"; then
  # The npm registry can be out of reach (a proxy, no network); the validator tests then
  # skip with a message, and fail under CI=true, where every test must run.
  echo "shadowkit: WARNING: could not install gltf-validator from npm; its tests will be skipped (failed under CI=true)" >&2
  export SHADOWKIT_ALLOW_MISSING_GLTF_VALIDATOR=1
fi

echo "== release build and all tests"
configure_and_build "$SHADOWKIT_ROOT/build" -DSHADOWKIT_WERROR=ON --
run_ctest --test-dir "$SHADOWKIT_ROOT/build" --output-on-failure -j "$JOBS" --timeout 600

echo "== sanitizer build (clang, ASan + UBSan): parsing tests, renderer subset, fuzzing"
# Only what those tests need: tests_parse (their executables and the CLI), the renderer's
# sanitize-render cases, and the libFuzzer harnesses, all from one compile of libgeom.
configure_and_build "$SHADOWKIT_ROOT/build-sanitize" "${SANITIZE_BUILD_ARGS[@]}" -- \
  tests_parse tests_sanitize-render fuzzers
# Mesa (llvmpipe) keeps allocations past exit that LeakSanitizer reports: suppressed by
# library name, never shadowkit's own.
export LSAN_OPTIONS=suppressions=$SHADOWKIT_ROOT/tests/sanitize/lsan.supp:print_suppressions=0
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  run_ctest --test-dir "$SHADOWKIT_ROOT/build-sanitize" --output-on-failure -j "$JOBS" -L parse --timeout 900
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  run_ctest --test-dir "$SHADOWKIT_ROOT/build-sanitize" --output-on-failure -j "$JOBS" \
  -L sanitize-render --timeout 900
# The kept findings, then a short run of every harness; longer runs: scripts/fuzz.sh 600.
SHADOWKIT_FUZZ_NO_BUILD=1 bash "$SHADOWKIT_ROOT/scripts/fuzz.sh" 10
