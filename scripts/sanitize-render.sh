#!/usr/bin/env bash
# The renderer under AddressSanitizer + UndefinedBehaviorSanitizer (llvmpipe runs there).
# Without arguments: the chosen cases of label sanitize-render (one or more per method, the
# CLI, the prepared scene) in CI's sanitizer tree (build-sanitize), as scripts/test.sh runs
# them. With --all: every renderer test, in a tree of its own (build-sanitize-render); too
# long for every CI run. Usage: bash scripts/sanitize-render.sh [--all]
source "$(dirname "$0")/common.sh"
if [[ ${1:-} == --all ]]; then
  build="$SHADOWKIT_ROOT/build-sanitize-render"
  configure_and_build "$build" "${SANITIZE_RENDER_BUILD_ARGS[@]}" --
  (export "${SANITIZE_ENV[@]}"
    run_ctest --test-dir "$build" --output-on-failure -j "$JOBS" -LE fuzz --timeout 3600)
else
  build="$SHADOWKIT_ROOT/build-sanitize"
  configure_and_build "$build" "${SANITIZE_BUILD_ARGS[@]}" -- tests_sanitize-render
  (export "${SANITIZE_ENV[@]}"
    run_ctest --test-dir "$build" --output-on-failure -j "$JOBS" -L sanitize-render --timeout 900)
fi
