#!/usr/bin/env bash
# Fresh Debian 12 machine -> installed dependencies, a warning-free build, every test, and the
# input-parsing tests, the renderer's chosen cases and a short fuzzing run under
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

echo "== sanitizer build (clang, ASan + UBSan): parsing tests, the renderer's chosen cases, fuzzing"
# Only what those tests need: tests_parse and tests_sanitize-render (their executables and
# the CLI) and the libFuzzer harnesses, from one compile of libgeom and libshadow. The
# renderer's whole suite under the sanitizers: scripts/sanitize-render.sh --all.
configure_and_build "$SHADOWKIT_ROOT/build-sanitize" "${SANITIZE_BUILD_ARGS[@]}" -- \
  tests_parse tests_sanitize-render fuzzers
(export "${SANITIZE_ENV[@]}"
  run_ctest --test-dir "$SHADOWKIT_ROOT/build-sanitize" --output-on-failure -j "$JOBS" \
    -L '^(parse|sanitize-render)$' --timeout 900)
# The kept findings, then a short run of every harness, seeded so that CI retraces the runs
# made before landing; longer, unseeded runs: scripts/fuzz.sh 600.
SHADOWKIT_FUZZ_NO_BUILD=1 FUZZ_SEED=1 bash "$SHADOWKIT_ROOT/scripts/fuzz.sh" 10
