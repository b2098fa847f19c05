// SPDX-License-Identifier: GPL-3.0-or-later
// CC shadow volumes' continuous clamping: for every caster, the light-space depth intervals
// that hold receivers in its shadow volume (Lloyd et al. 2004 §3.2.1, "Occupied Intervals
// Computation").
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "geom/sweep_prune.hpp"

namespace geom {

// One object seen from the light: its depth interval (LightSpaceBox::zmin/zmax) and role.
// An object may be both (every caster usually receives too). cap_vertices (C) and
// silhouette_vertices (S) feed the merge heuristic's vertex cost V = (2C + 2S) v.
struct DepthBox {
  double zmin = 0.0;
  double zmax = 0.0;
  bool caster = false;
  bool receiver = true;
  uint32_t cap_vertices = 0;
  uint32_t silhouette_vertices = 0;
};

struct DepthInterval {
  double z0 = 0.0;
  double z1 = 0.0;
  bool operator==(const DepthInterval&) const = default;
};

struct OccupiedIntervalOptions {
  double vertex_cost = 1.0;  // v: cost per shadow-volume vertex
  double raster_cost = 1.0;  // r: cost per rasterized pixel
  // A: estimated screen area in pixels of caster's volume between depths z0 < z1 (the
  // gap a new interval would skip). Empty: the heuristic is off and every gap starts a new
  // interval (as if R were infinite).
  std::function<double(uint32_t caster, double z0, double z1)> gap_area;
  // A finer test than the rectangles' overlap and the depths: when set, receiver s counts
  // for caster t only if may_hold(t, s) (it may lie in t's volume).
  std::function<bool(uint32_t caster, uint32_t receiver)> may_hold;
};

// Caster i's intervals are intervals[offsets[i], offsets[i + 1]), increasing and disjoint;
// a box that is not a caster has none. offsets has boxes.size() + 1 entries.
struct OccupiedIntervals {
  std::vector<uint32_t> offsets;
  std::vector<DepthInterval> intervals;

  std::span<const DepthInterval> of(uint32_t box) const {
    return std::span<const DepthInterval>(intervals).subspan(offsets[box],
                                                             offsets[box + 1] - offsets[box]);
  }
};

// The paper's algorithm as written. Receiver S lies in caster T's volume when their
// light-view rectangles overlap (a pair of `overlaps`, ids = indices into `boxes`, e.g.
// SweepAndPrune::pairs()) and S.zmax > T.zmin. Each caster's list starts with its own
// [zmin, zmax] (self-shadowing); receivers are taken in increasing zmin and update only the
// caster's last interval [a, b]: (1) contained: nothing; (2) partly inside: extend b;
// (3) beyond b: append a new interval, unless the vertex cost of one more interval
// V = (2C + 2S) v exceeds the raster cost of the gap R = A r, in which case it merges as (2).
// A receiver's part in front of the caster cannot be in its shadow: its interval is clipped
// to start at T.zmin. O(n log n + k) for n boxes and k overlaps.
OccupiedIntervals occupied_intervals(std::span<const DepthBox> boxes,
                                     std::span<const BoxPair> overlaps,
                                     const OccupiedIntervalOptions& options = {});

}  // namespace geom
