// SPDX-License-Identifier: GPL-3.0-or-later
// Occupied intervals, Lloyd et al. 2004 §3.2.1 ("Occupied Intervals Computation"): all
// casters are processed at once, receivers in increasing zmin, so that only the last
// interval of each caster's list can change.
#include "geom/occupied_intervals.hpp"

#include <algorithm>
#include <numeric>

namespace geom {

OccupiedIntervals occupied_intervals(std::span<const DepthBox> boxes,
                                     std::span<const BoxPair> overlaps,
                                     const OccupiedIntervalOptions& options) {
  const size_t n = boxes.size();
  // Neighbours in the light's image plane, both directions (CSR).
  std::vector<uint32_t> start(n + 1, 0);
  for (const BoxPair& p : overlaps) {
    ++start[p.a + 1];
    ++start[p.b + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<uint32_t> neighbours(start[n]);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (const BoxPair& p : overlaps) {
      neighbours[fill[p.a]++] = p.b;
      neighbours[fill[p.b]++] = p.a;
    }
  }

  // Each caster's list starts with its own interval (self-shadowing).
  std::vector<std::vector<DepthInterval>> lists(n);
  for (size_t i = 0; i < n; ++i) {
    if (boxes[i].caster) lists[i].push_back({boxes[i].zmin, boxes[i].zmax});
  }

  std::vector<uint32_t> receivers;
  for (uint32_t i = 0; i < n; ++i) {
    if (boxes[i].receiver) receivers.push_back(i);
  }
  std::sort(receivers.begin(), receivers.end(), [&](uint32_t a, uint32_t b) {
    return boxes[a].zmin != boxes[b].zmin ? boxes[a].zmin < boxes[b].zmin : a < b;
  });

  for (const uint32_t s : receivers) {
    const DepthBox& receiver = boxes[s];
    for (uint32_t k = start[s]; k < start[s + 1]; ++k) {
      const uint32_t t = neighbours[k];
      const DepthBox& caster = boxes[t];
      if (!caster.caster || t == s || !(receiver.zmax > caster.zmin)) continue;
      if (options.may_hold && !options.may_hold(t, s)) continue;
      // The part of the receiver in front of the caster is outside its shadow volume.
      // Clipping keeps the zmin order per caster: max(zmin, T.zmin) is monotone in zmin.
      const double z0 = std::max(receiver.zmin, caster.zmin);
      const double z1 = receiver.zmax;
      DepthInterval& last = lists[t].back();
      if (z0 <= last.z1) {
        last.z1 = std::max(last.z1, z1);  // cases 1 and 2: contained or extended
        continue;
      }
      // Case 3: a gap [last.z1, z0]. A new interval costs two more caps and one more set of
      // sides, V = (2C + 2S) v; skipping the gap saves R = A r. If V > R, merge instead.
      if (options.gap_area) {
        const double v =
            (2.0 * caster.cap_vertices + 2.0 * caster.silhouette_vertices) * options.vertex_cost;
        const double r = options.gap_area(t, last.z1, z0) * options.raster_cost;
        if (v > r) {
          last.z1 = std::max(last.z1, z1);
          continue;
        }
      }
      lists[t].push_back({z0, z1});
    }
  }

  OccupiedIntervals out;
  out.offsets.resize(n + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    out.offsets[i + 1] = out.offsets[i] + static_cast<uint32_t>(lists[i].size());
  }
  out.intervals.reserve(out.offsets[n]);
  for (const auto& list : lists)
    out.intervals.insert(out.intervals.end(), list.begin(), list.end());
  return out;
}

}  // namespace geom
