// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/occupied_intervals.hpp"

#include <algorithm>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace geom {
void PrintTo(const DepthInterval& d, std::ostream* os) {
  *os << "[" << d.z0 << ", " << d.z1 << "]";
}
}  // namespace geom

namespace {

using geom::BoxPair;
using geom::DepthBox;
using geom::DepthInterval;

DepthBox caster(double z0, double z1, uint32_t c = 10, uint32_t s = 10) {
  return {z0, z1, true, true, c, s};
}
DepthBox receiver(double z0, double z1) {
  return {z0, z1, false, true, 0, 0};
}

std::vector<DepthInterval> intervals_of(const geom::OccupiedIntervals& o, uint32_t i) {
  const auto s = o.of(i);
  return {s.begin(), s.end()};
}

TEST(OccupiedIntervals, CasterAloneHoldsItsOwnInterval) {
  const std::vector<DepthBox> boxes = {caster(2, 3)};
  const auto o = geom::occupied_intervals(boxes, {});
  EXPECT_EQ(intervals_of(o, 0), (std::vector<DepthInterval>{{2, 3}}));
}

TEST(OccupiedIntervals, TheThreeCasesOfThePaper) {
  // 0: caster [1, 2]. 1: contained [1.2, 1.8] (case 1). 2: partial [1.5, 3] (case 2,
  // extends to 3). 3: beyond, [5, 6] (case 3, new interval). 4: in front of the caster
  // (zmax < caster zmin): not in its volume. 5: overlaps in depth but not in the image
  // plane (no pair).
  const std::vector<DepthBox> boxes = {caster(1, 2),   receiver(1.2, 1.8), receiver(1.5, 3),
                                       receiver(5, 6), receiver(0, 0.5),   receiver(1, 9)};
  const std::vector<BoxPair> pairs = {{0, 1}, {0, 2}, {0, 3}, {0, 4}};
  const auto o = geom::occupied_intervals(boxes, pairs);
  EXPECT_EQ(intervals_of(o, 0), (std::vector<DepthInterval>{{1, 3}, {5, 6}}));
  for (uint32_t i = 1; i < boxes.size(); ++i) EXPECT_TRUE(o.of(i).empty()) << i;
}

TEST(OccupiedIntervals, MayHoldRefusesReceiversTheFinerTestRulesOut) {
  // The same overlaps as above; receiver 3 (the one beyond) is ruled out by the finer test,
  // so the caster keeps one interval.
  const std::vector<DepthBox> boxes = {caster(1, 2), receiver(1.2, 1.8), receiver(1.5, 3),
                                       receiver(5, 6)};
  const std::vector<BoxPair> pairs = {{0, 1}, {0, 2}, {0, 3}};
  geom::OccupiedIntervalOptions options;
  std::vector<std::pair<uint32_t, uint32_t>> asked;
  options.may_hold = [&](uint32_t t, uint32_t s) {
    asked.emplace_back(t, s);
    return s != 3;
  };
  const auto o = geom::occupied_intervals(boxes, pairs, options);
  EXPECT_EQ(intervals_of(o, 0), (std::vector<DepthInterval>{{1, 3}}));
  EXPECT_EQ(asked.size(), 3u);  // once per (caster, receiver) candidate
}

TEST(OccupiedIntervals, ReceiverStartingInFrontIsClippedToTheCaster) {
  // A ground plane spanning depths [0, 10] under a caster at [4, 5]: only [4, 10] can be
  // in the caster's shadow.
  const std::vector<DepthBox> boxes = {receiver(0, 10), caster(4, 5)};
  const std::vector<BoxPair> pairs = {{0, 1}};
  const auto o = geom::occupied_intervals(boxes, pairs);
  EXPECT_EQ(intervals_of(o, 1), (std::vector<DepthInterval>{{4, 10}}));
}

TEST(OccupiedIntervals, MergeHeuristicVersusRasterCost) {
  const std::vector<DepthBox> boxes = {caster(1, 2, 4, 6), receiver(3, 4), receiver(10, 11)};
  const std::vector<BoxPair> pairs = {{0, 1}, {0, 2}};
  geom::OccupiedIntervalOptions options;
  options.vertex_cost = 1.0;
  options.raster_cost = 1.0;
  // Gap area = 1 pixel per unit of depth: V = (2*4 + 2*6) * 1 = 20.
  options.gap_area = [](uint32_t caster_id, double z0, double z1) {
    EXPECT_EQ(caster_id, 0u);
    return (z1 - z0) * 1.0;
  };
  // Gap [2, 3]: R = 1 < V: merged. Gap [4, 10]: R = 6 < V: merged too.
  EXPECT_EQ(intervals_of(geom::occupied_intervals(boxes, pairs, options), 0),
            (std::vector<DepthInterval>{{1, 11}}));
  // Expensive raster, r = 25: R = 25 and 150 > V = 20: both gaps start new intervals.
  options.raster_cost = 25.0;
  EXPECT_EQ(intervals_of(geom::occupied_intervals(boxes, pairs, options), 0),
            (std::vector<DepthInterval>{{1, 2}, {3, 4}, {10, 11}}));
  // In between, r = 4: gap [2, 3] has R = 4 < V (merged), gap [4, 10] R = 24 > V (split).
  options.raster_cost = 4.0;
  EXPECT_EQ(intervals_of(geom::occupied_intervals(boxes, pairs, options), 0),
            (std::vector<DepthInterval>{{1, 4}, {10, 11}}));
}

TEST(OccupiedIntervals, MutualShadowingAndNonCasters) {
  // Two casters overlapping in the image plane, each in the other's volume when deeper.
  const std::vector<DepthBox> boxes = {caster(1, 2), caster(4, 5), receiver(7, 8)};
  const std::vector<BoxPair> pairs = {{0, 1}, {1, 2}, {0, 2}};
  const auto o = geom::occupied_intervals(boxes, pairs);
  EXPECT_EQ(intervals_of(o, 0), (std::vector<DepthInterval>{{1, 2}, {4, 5}, {7, 8}}));
  EXPECT_EQ(intervals_of(o, 1), (std::vector<DepthInterval>{{4, 5}, {7, 8}}));
  EXPECT_TRUE(o.of(2).empty());
}

// Without the heuristic, the intervals are exactly the union of the caster's own interval
// and its receivers' clipped intervals: check against that union computed directly.
TEST(OccupiedIntervals, RandomScenesEqualTheUnionOfClippedReceivers) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> z(0, 100), len(0, 10);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<DepthBox> boxes;
    for (int i = 0; i < 60; ++i) {
      const double a = z(rng);
      DepthBox b{a, a + len(rng), i % 3 == 0, i % 5 != 1, 3, 3};
      boxes.push_back(b);
    }
    std::vector<BoxPair> pairs;
    for (uint32_t i = 0; i < boxes.size(); ++i) {
      for (uint32_t j = i + 1; j < boxes.size(); ++j) {
        if (rng() % 4 == 0) pairs.push_back({i, j});
      }
    }
    std::shuffle(pairs.begin(), pairs.end(), rng);
    const auto o = geom::occupied_intervals(boxes, pairs);
    for (uint32_t t = 0; t < boxes.size(); ++t) {
      if (!boxes[t].caster) {
        EXPECT_TRUE(o.of(t).empty());
        continue;
      }
      std::vector<DepthInterval> parts = {{boxes[t].zmin, boxes[t].zmax}};
      for (const BoxPair& p : pairs) {
        if (p.a != t && p.b != t) continue;
        const uint32_t s = p.a == t ? p.b : p.a;
        if (boxes[s].receiver && boxes[s].zmax > boxes[t].zmin) {
          parts.push_back({std::max(boxes[s].zmin, boxes[t].zmin), boxes[s].zmax});
        }
      }
      std::sort(parts.begin(), parts.end(),
                [](const DepthInterval& a, const DepthInterval& b) { return a.z0 < b.z0; });
      std::vector<DepthInterval> merged;
      for (const DepthInterval& d : parts) {
        if (!merged.empty() && d.z0 <= merged.back().z1) {
          merged.back().z1 = std::max(merged.back().z1, d.z1);
        } else {
          merged.push_back(d);
        }
      }
      EXPECT_EQ(intervals_of(o, t), merged) << "trial " << trial << " caster " << t;
    }
  }
}

}  // namespace
