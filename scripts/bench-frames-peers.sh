#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Whole frames side by side: shadowkit bench's methods[].frame_ms (sm at 2048, the hybrid at
# 512) against the peer programs of ../shared/peers (Irrlicht 1.8 stencil z-fail, OSG 3.6
# ShadowMap, each with its frame without
# shadows), interleaved scene by scene for `rounds` rounds, on the sample scenes' overview views.
# Builds nothing. Needs the peers built (cmake -S ../shared/peers -B build-peers) and an X
# server for them (Xvfb :99 -screen 0 1280x1024x24 & export DISPLAY=:99).
# Usage: scripts/bench-frames-peers.sh PATH/TO/shadowkit PATH/TO/build-peers [rounds=3]
#        [frames=30] [scenes...]
# Prints a markdown table: per configuration and scene the median over rounds of each run's
# median frame (ms), with the range over rounds. The machine is shared: only adjacent runs
# compare, hence the interleaving.
set -euo pipefail

if (($# < 2)); then
  echo "usage: $0 PATH/TO/shadowkit PATH/TO/build-peers [rounds=3] [frames=30] [scenes...]" >&2
  exit 2
fi
shadowkit=$(realpath "$1")
peers=$(realpath "$2")
rounds=${3:-3}
frames=${4:-30}
shift $(($# < 4 ? $# : 4))
scenes=("$@")
((${#scenes[@]} > 0)) || scenes=(cubes cage knot)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
gltf2obj=$here/../shared/peers/gltf2obj.py
[[ -n ${DISPLAY:-} ]] || { echo "$0: the peers need an X server (DISPLAY)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for s in "${scenes[@]}"; do
  "$shadowkit" scene "$s" -o "$work/$s.gltf" >/dev/null
  /usr/bin/python3 "$gltf2obj" "$work/$s.gltf" "$work/peer-scenes" --camera overview >/dev/null
done

for r in $(seq 1 "$rounds"); do
  for s in "${scenes[@]}"; do
    for mode in none zfail; do
      "$peers/irr_bench" "$work/peer-scenes" "$s" "$mode" --frames "$frames" --warmup 10 |
        grep '^RESULT' >>"$work/peers.txt"
    done
    "$shadowkit" bench "$work/$s.gltf" --methods sm,sv-zfail,cc,izb --shadow-map 2048 \
      --frames "$frames" --out "$work/bench-$s" --json >"$work/ours-$s-$r-a.json" 2>/dev/null
    # The hybrid classifies with a low-resolution map (Chan and Durand's 512).
    "$shadowkit" bench "$work/$s.gltf" --methods hybrid --shadow-map 512 \
      --frames "$frames" --out "$work/bench-$s" --json >"$work/ours-$s-$r-b.json" 2>/dev/null
    "$peers/osg_bench" "$work/peer-scenes" "$s" none --frames "$frames" --warmup 10 |
      grep '^RESULT' >>"$work/peers.txt"
    "$peers/osg_bench" "$work/peer-scenes" "$s" sm --mapres 2048 --frames "$frames" --warmup 10 |
      grep '^RESULT' >>"$work/peers.txt"
    echo "round $r, $s: done ($(date +%T), load $(cut -d' ' -f1 /proc/loadavg))" >&2
  done
done

/usr/bin/python3 - "$work" "${scenes[@]}" <<'PY'
import collections, glob, json, statistics, sys
work, scenes = sys.argv[1], sys.argv[2:]
runs = collections.defaultdict(list)
for path in glob.glob(work + "/ours-*.json"):
    scene = path.split("/ours-")[1].split("-")[0]
    for m in json.load(open(path))["methods"]:
        size = "" if m["shadow_map"] is None else " %d" % m["shadow_map"]
        runs[("shadowkit " + m["name"] + size, scene)].append(m["frame_ms"]["median"])
for line in open(work + "/peers.txt"):
    r = dict(kv.split("=", 1) for kv in line.split()[1:])
    size = " %s" % r["mapres"] if r.get("mapres", "0") != "0" else ""
    runs[(r["engine"] + " " + r["method"] + size, r["scene"])].append(float(r["median_ms"]))
print("| frame ms: median over rounds [range] | " + " | ".join(scenes) + " |")
print("|---" * (len(scenes) + 1) + "|")
for name in sorted({k[0] for k in runs}):
    cells = []
    for s in scenes:
        v = runs.get((name, s))
        cells.append("%.1f [%.1f-%.1f]" % (statistics.median(v), min(v), max(v)) if v else "-")
    print("| %s | %s |" % (name, " | ".join(cells)))
PY
