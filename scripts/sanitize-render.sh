#!/usr/bin/env bash
# The renderer under AddressSanitizer + UndefinedBehaviorSanitizer (llvmpipe runs there), in
# a build tree of its own (build-sanitize-render): the chosen cases of label sanitize-render
# (one or more per method, the CLI, the prepared scene), or with --all every renderer test.
# Not part of scripts/test.sh: compiling libshadow and its tests under the sanitizers does
# not fit CI's half hour. Usage: bash scripts/sanitize-render.sh [--all]
source "$(dirname "$0")/common.sh"
build="$SHADOWKIT_ROOT/build-sanitize-render"
if [[ ${1:-} == --all ]]; then
  configure_and_build "$build" "${SANITIZE_RENDER_BUILD_ARGS[@]}" --
  (export "${SANITIZE_ENV[@]}"
    run_ctest --test-dir "$build" --output-on-failure -j "$JOBS" -LE fuzz --timeout 3600)
else
  configure_and_build "$build" "${SANITIZE_RENDER_BUILD_ARGS[@]}" -- tests_sanitize-render
  (export "${SANITIZE_ENV[@]}"
    run_ctest --test-dir "$build" --output-on-failure -j "$JOBS" -L sanitize-render --timeout 900)
fi
