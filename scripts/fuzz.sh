#!/usr/bin/env bash
# Fuzzes every reader and validate + repair with libFuzzer (tests/fuzz) in the sanitizer
# build: replays the kept findings, then runs each harness SECONDS (default 10) from seeds
# picked at run time among the corpus's small files, JOBS harnesses at a time.
# Usage: scripts/fuzz.sh [SECONDS [HARNESS...]]   (harnesses: obj ply off stl gltf prepared
# validate_repair). SHADOWKIT_FUZZ_NO_BUILD=1 uses the build as it is (scripts/test.sh);
# FUZZ_SEED=N fixes libFuzzer's seed, so that a short run retraces the same inputs (CI).
# A finding fails the run and is left in build-sanitize/fuzz/<harness>/ (crash-*, leak-*,
# timeout-*, oom-*): fix it and keep the input in tests/fuzz/regressions/<harness>/.
source "$(dirname "$0")/common.sh"
seconds=${1:-10}
(($# > 0)) && shift
harnesses=("$@")
((${#harnesses[@]} > 0)) || harnesses=(obj ply off stl gltf prepared validate_repair)
build=$SHADOWKIT_ROOT/build-sanitize
corpus=${SHADOWKIT_CORPUS:-$SHADOWKIT_ROOT/../shared/corpus}
work=$build/fuzz

if [[ ${SHADOWKIT_FUZZ_NO_BUILD:-0} != 1 ]]; then
  configure_and_build "$build" "${SANITIZE_BUILD_ARGS[@]}" -- fuzzers shadowkit
fi
run_ctest --test-dir "$build" --output-on-failure -L fuzz

# Up to 16 corpus files under 64 KiB whose names end in one of the given extensions.
small_files() {
  [[ -d $corpus ]] || return 0
  local names=()
  for ext in "$@"; do names+=(-o -iname "*.$ext"); done
  find "$corpus" -type f -size -64k \( "${names[@]:1}" \) | sort | head -n 16
}

seed() {
  local harness=$1 dir=$2
  case $harness in
    obj | ply | off | stl) small_files "$harness" | xargs -r cp -t "$dir" ;;
    gltf) small_files gltf glb | xargs -r cp -t "$dir" ;;
    prepared)
      local n=0
      for f in $(small_files glb obj | head -n 6); do
        "$build/tools/shadowkit" prep "$f" -o "$dir/prepared-$((n++)).glb" >/dev/null 2>&1 || true
      done
      ;;
    validate_repair)
      # A tetrahedron, and an open box with a duplicate face (decode() in the harness).
      printf '\x01\x00\x00\x00\x00\x0a\x00\x00\x00\x0a\x00\x00\x00\x0a\x00\x02\x01\x00\x01\x03\x00\x03\x02\x01\x02\x03' >"$dir/tetrahedron"
      printf '\x05\x00\x00\x00\x00\x08\x00\x00\x08\x08\x00\x00\x08\x00\x00\x00\x08\x08\x00\x08\x08\x08\x08\x00\x08\x08\x00\x01\x02\x00\x02\x03\x00\x01\x05\x00\x05\x04\x00\x01\x02\x01\x02\x06\x01\x06\x05' >"$dir/open-box"
      ;;
  esac
  [[ -d $corpus ]] || echo "shadowkit: no corpus at $corpus: $harness starts from generated seeds only"
}

run_harness() {
  local harness=$1 dir=$work/$1
  rm -rf "$dir/seeds" && mkdir -p "$dir/seeds" "$dir/corpus"
  seed "$harness" "$dir/seeds"
  # Leaks are findings; UBSan aborts (-fno-sanitize-recover) and prints where.
  UBSAN_OPTIONS=print_stacktrace=1 nice -n "${FUZZ_NICE:-0}" "$build/tests/fuzz/fuzz_$harness" \
    -max_total_time="$seconds" ${FUZZ_SEED:+-seed=$FUZZ_SEED} -timeout=30 -rss_limit_mb=3072 \
    -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$dir/" "$dir/corpus" "$dir/seeds" >"$dir/log" 2>&1
}

status=0
pids=()
for harness in "${harnesses[@]}"; do
  run_harness "$harness" &
  pids+=($!)
  if ((${#pids[@]} >= JOBS)); then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid" || status=1; done

for harness in "${harnesses[@]}"; do
  log=$work/$harness/log
  runs=$(grep -oE '^stat::number_of_executed_units: [0-9]+' "$log" | grep -oE '[0-9]+$' || echo '?')
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -n 1 || true)
  echo "shadowkit: fuzz_$harness: $runs runs in ${seconds}s, ${cov:-no coverage line}"
  for finding in "$work/$harness"/{crash,leak,timeout,oom}-*; do
    [[ -e $finding ]] || continue
    echo "shadowkit: fuzz_$harness FINDING $finding (log: $log)" >&2
    status=1
  done
done
exit "$status"
