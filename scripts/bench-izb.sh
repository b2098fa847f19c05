#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# izb (CPU back end) against the Embree rt pass at the issue's size, on the sample scenes.
# Builds nothing. Usage: scripts/bench-izb.sh PATH/TO/shadowkit [runs] [size] [scenes...]
# Per scene it alternates rt and izb back to back `runs` times (default 3) and prints the
# medians and their ratio: the machine is shared, so absolute times are noisy and only
# adjacent runs compare. Times per frame, in ms:
#   rt  = gpu_ms.total + cpu_ms.ray_trace
#   izb = gpu_ms.total + every cpu_ms entry (readback, clear, construct, raster, visibility)
set -euo pipefail

if (($# < 1)); then
  echo "usage: $0 PATH/TO/shadowkit [runs=3] [size=1280x1024] [scenes...]" >&2
  exit 2
fi
shadowkit=$1
runs=${2:-3}
size=${3:-1280x1024}
shift $(($# < 3 ? $# : 3))
scenes=("$@")
((${#scenes[@]} > 0)) || scenes=(cubes cage tree corridor robots knot)
command -v jq >/dev/null || { echo "$0: needs jq" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

frame_ms() {  # method, scene file -> ms
  local stats
  stats=$("$shadowkit" render "$2" --method "$1" --size "$size" --json)
  if [[ $1 == rt ]]; then
    jq '.gpu_ms.total + .cpu_ms.ray_trace' <<<"$stats"
  else
    jq '.gpu_ms.total + ([.cpu_ms[]] | add)' <<<"$stats"
  fi
}

printf '%-10s %10s %10s %8s   (%s, medians of %d)\n' scene rt_ms izb_ms izb/rt "$size" "$runs"
for name in "${scenes[@]}"; do
  file=$work/$name.gltf
  "$shadowkit" scene "$name" -o "$file" >/dev/null
  : >"$work/rt" && : >"$work/izb"
  for ((i = 0; i < runs; ++i)); do
    frame_ms rt "$file" >>"$work/rt"
    frame_ms izb "$file" >>"$work/izb"
  done
  rt=$(median <"$work/rt")
  izb=$(median <"$work/izb")
  awk -v n="$name" -v r="$rt" -v z="$izb" 'BEGIN {printf "%-10s %10.1f %10.1f %8.2f\n", n, r, z, z / r}'
done
