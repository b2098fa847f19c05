#!/usr/bin/env bash
# Issue 20's adaptive-shadow-map measurement: for every sample scene (its default camera and
# light) and every glTF corpus model (--ground), the mask pixels that differ from rt's for
# `asm` (at --asm-memory, by default the memory of sm's 2048 map for the light: 16 MiB, a
# point light's cube 96) and for `sm` with
# a 2048 map, at 1280x1024; prints one row per scene, the ratio asm/sm and the share of the
# frame asm gets wrong. The goal: asm at most a quarter of sm everywhere (the last column),
# and at most 0.2% of the frame where the cap allows.
# Usage: scripts/asm-quality.sh [BUILD_DIR] [-- extra asm flags...]
#   env: SIZE (1280x1024), CORPUS (/work/shared/corpus/gltf or $SHADOWKIT_CORPUS),
#        SCENES ("cubes cage tree corridor robots knot figures lattice"), MODELS (all of the corpus),
#        OUT (a temporary folder: the masks and diff images stay there)
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:-$ROOT/build}
(($# > 0)) && shift
[[ ${1:-} == "--" ]] && shift
ASM_FLAGS=("$@")
SK=$BUILD/tools/shadowkit
SIZE=${SIZE:-1280x1024}
CORPUS=${CORPUS:-${SHADOWKIT_CORPUS:-/work/shared/corpus/gltf}}
SCENES=${SCENES:-cubes cage tree corridor robots knot figures lattice}
OUT=${OUT:-$(mktemp -d)}
mkdir -p "$OUT"

differing() {  # a.png b.png diff.png -> differing pixel count
  "$SK" compare "$1" "$2" --diff "$3" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["differing"])'
}

measure() {  # name file [render flags...]
  local name=$1 file=$2
  shift 2
  local d=$OUT/$name
  mkdir -p "$d"
  "$SK" render "$file" "$@" --size "$SIZE" -m rt --mask "$d/rt.png" >/dev/null
  "$SK" render "$file" "$@" --size "$SIZE" -m sm --shadow-map 2048 --mask "$d/sm.png" >/dev/null
  "$SK" render "$file" "$@" --size "$SIZE" -m asm "${ASM_FLAGS[@]}" --mask "$d/asm.png" \
    --stats "$d/asm.json" >/dev/null
  local sm asm
  sm=$(differing "$d/sm.png" "$d/rt.png" "$d/sm_diff.png" || true)
  asm=$(differing "$d/asm.png" "$d/rt.png" "$d/asm_diff.png" || true)
  python3 - "$name" "$sm" "$asm" "$SIZE" "$d/asm.json" <<'EOF'
import json, sys
name, sm, asm, size, stats = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
w, h = map(int, size.split("x"))
extra = json.load(open(stats))
ratio = asm / sm if sm else float("inf") if asm else 0.0
pct = 100.0 * asm / (w * h)
ok = asm <= sm / 4
print(f"{name:18s} {sm:8d} {asm:8d} {ratio:7.3f} {pct:7.3f}% {extra.get('asm_memory_mb', 0):7.2f} "
      f"{int(extra.get('asm_capped', 0)):6d}  {'ok' if ok else 'UNMET'}")
EOF
}

echo "# $SIZE, asm ${ASM_FLAGS[*]:-(defaults)}; masks in $OUT"
printf '%-18s %8s %8s %7s %8s %7s %6s\n' scene sm2048 asm asm/sm asm%frm asmMiB capped
for s in $SCENES; do
  "$SK" scene "$s" -o "$OUT/$s.gltf" >/dev/null
  measure "$s" "$OUT/$s.gltf"
done
if [[ -z ${MODELS+x} ]]; then
  MODELS=$(ls "$CORPUS" 2>/dev/null || true)
fi
for m in $MODELS; do
  f=$(ls "$CORPUS/$m"/*.gltf "$CORPUS/$m"/*.glb 2>/dev/null | head -1 || true)
  [[ -n $f ]] && measure "$m" "$f" --ground
done
