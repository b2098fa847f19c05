#!/usr/bin/env bash
# Fresh Debian 12 machine -> installed dependencies, a warning-free build, every test, and the
# input-parsing tests again under AddressSanitizer + UndefinedBehaviorSanitizer.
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

echo "== sanitizer build (ASan + UBSan) and the input-parsing tests"
# Only what those tests need (target tests_parse: their executables and the CLI).
configure_and_build "$SHADOWKIT_ROOT/build-sanitize" -DSHADOWKIT_SANITIZE=ON \
  -DSHADOWKIT_BUILD_RENDERER=OFF -DSHADOWKIT_BUILD_BENCHMARKS=OFF -- tests_parse
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  run_ctest --test-dir "$SHADOWKIT_ROOT/build-sanitize" --output-on-failure -j "$JOBS" -L parse --timeout 900
