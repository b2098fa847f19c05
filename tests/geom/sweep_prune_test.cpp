// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/sweep_prune.hpp"

#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace {

using PairSet = std::set<std::pair<uint32_t, uint32_t>>;

bool overlap(const geom::Rect& a, const geom::Rect& b) {
  return a.min_x <= b.max_x && b.min_x <= a.max_x && a.min_y <= b.max_y && b.min_y <= a.max_y;
}

PairSet brute_force(const std::vector<std::pair<uint32_t, geom::Rect>>& boxes) {
  PairSet out;
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      if (overlap(boxes[i].second, boxes[j].second)) {
        out.insert(std::minmax(boxes[i].first, boxes[j].first));
      }
    }
  }
  return out;
}

PairSet reported(const geom::SweepAndPrune& sap) {
  PairSet out;
  for (const geom::BoxPair& p : sap.pairs()) {
    EXPECT_LT(p.a, p.b);
    EXPECT_TRUE(out.insert({p.a, p.b}).second) << "duplicate pair " << p.a << "," << p.b;
  }
  return out;
}

// Boxes on a coarse grid half the time, so that touching and coincident endpoints occur.
geom::Rect random_rect(std::mt19937& rng, bool snap) {
  std::uniform_real_distribution<float> pos(0.0f, 100.0f), size(0.0f, 8.0f);
  float x = pos(rng), y = pos(rng), w = size(rng), h = size(rng);
  if (snap) {
    x = std::floor(x / 4) * 4;
    y = std::floor(y / 4) * 4;
    w = std::floor(w / 4) * 4;
    h = std::floor(h / 4) * 4;
  }
  return {x, y, x + w, y + h};
}

TEST(SweepAndPrune, MatchesBruteForceOverManyFramesWithAddAndRemove) {
  std::mt19937 rng(12345);
  geom::SweepAndPrune sap;
  std::vector<std::pair<uint32_t, geom::Rect>> live;
  std::vector<std::pair<float, float>> velocity;
  for (int i = 0; i < 300; ++i) {
    live.push_back({sap.add(random_rect(rng, i % 2 == 0)), {}});
    velocity.push_back({std::uniform_real_distribution<float>(-1, 1)(rng),
                        std::uniform_real_distribution<float>(-1, 1)(rng)});
  }
  for (auto& [id, rect] : live) rect = sap.rect(id);
  sap.commit();
  ASSERT_EQ(reported(sap), brute_force(live));
  size_t total_swaps = 0;
  for (int frame = 0; frame < 200; ++frame) {
    SCOPED_TRACE(frame);
    for (size_t i = 0; i < live.size(); ++i) {
      if ((frame + i) % 3 == 0) continue;  // some boxes stand still
      geom::Rect r = live[i].second;
      const bool snap = frame % 5 == 0;
      const float dx = snap ? 4.0f * std::round(velocity[i].first) : velocity[i].first;
      const float dy = snap ? 4.0f * std::round(velocity[i].second) : velocity[i].second;
      r = {r.min_x + dx, r.min_y + dy, r.max_x + dx, r.max_y + dy};
      if (frame % 7 == 3 && i % 4 == 0) r.max_x = r.min_x;  // degenerate width
      sap.update(live[i].first, r);
      live[i].second = r;
    }
    // Remove a few, add a few (sometimes an add that is removed before its commit).
    std::uniform_int_distribution<size_t> pick(0, live.size() - 1);
    for (int k = 0; k < 5; ++k) {
      const size_t at = pick(rng);
      sap.remove(live[at].first);
      live.erase(live.begin() + static_cast<ptrdiff_t>(at));
      velocity.erase(velocity.begin() + static_cast<ptrdiff_t>(at));
    }
    for (int k = 0; k < 5; ++k) {
      const geom::Rect r = random_rect(rng, k % 2 == 0);
      live.push_back({sap.add(r), r});
      velocity.push_back({std::uniform_real_distribution<float>(-1, 1)(rng), 0.5f});
    }
    if (frame % 10 == 0) {
      const uint32_t ghost = sap.add(random_rect(rng, false));
      sap.update(ghost, random_rect(rng, true));
      sap.remove(ghost);
    }
    sap.commit();
    total_swaps += sap.last_stats().swaps;
    ASSERT_EQ(sap.box_count(), live.size());
    ASSERT_EQ(reported(sap), brute_force(live));
    for (const auto& [id, rect] : live) ASSERT_TRUE(sap.contains(id));
  }
  EXPECT_GT(total_swaps, 0u);  // the incremental path really ran
}

TEST(SweepAndPrune, TouchingRectanglesOverlapAndNegativeZeroEqualsZero) {
  geom::SweepAndPrune sap;
  const uint32_t a = sap.add({-1, -1, -0.0f, 1});
  const uint32_t b = sap.add({0, 0, 1, 1});
  const uint32_t c = sap.add({2, 2, 3, 3});
  sap.commit();
  EXPECT_TRUE(sap.overlapping(a, b));
  EXPECT_FALSE(sap.overlapping(a, c));
  EXPECT_EQ(sap.pairs().size(), 1u);
  sap.update(b, {0.0f + 1e-6f, 0, 1, 1});  // now apart by a hair
  sap.commit();
  EXPECT_FALSE(sap.overlapping(a, b));
  EXPECT_TRUE(sap.pairs().empty());
  sap.update(c, {-5, -5, 5, 5});  // jumps over everything
  sap.commit();
  EXPECT_TRUE(sap.overlapping(a, c));
  EXPECT_TRUE(sap.overlapping(b, c));
  EXPECT_EQ(sap.pairs().size(), 2u);
}

TEST(SweepAndPrune, IdsAreReusedOnlyAfterCommit) {
  geom::SweepAndPrune sap;
  const uint32_t a = sap.add({0, 0, 1, 1});
  const uint32_t b = sap.add({0, 0, 1, 1});
  sap.commit();
  ASSERT_TRUE(sap.overlapping(a, b));
  sap.remove(a);
  const uint32_t c = sap.add({0, 0, 1, 1});
  EXPECT_NE(c, a);
  sap.commit();
  EXPECT_FALSE(sap.contains(a));
  EXPECT_FALSE(sap.overlapping(a, b));
  EXPECT_TRUE(sap.overlapping(b, c));
  const uint32_t d = sap.add({5, 5, 6, 6});
  EXPECT_EQ(d, a);
  sap.commit();
  EXPECT_EQ(sap.box_count(), 3u);
  EXPECT_EQ(sap.pairs().size(), 1u);
}

TEST(SweepAndPrune, LargeBatchInsertMatchesBruteForce) {
  std::mt19937 rng(7);
  geom::SweepAndPrune sap;
  std::vector<std::pair<uint32_t, geom::Rect>> live;
  for (int i = 0; i < 2000; ++i) {
    const geom::Rect r = random_rect(rng, i % 3 == 0);
    live.push_back({sap.add(r), r});
  }
  sap.commit();
  EXPECT_EQ(sap.last_stats().swaps, 0u);  // batch insertion merges, never insertion-sorts
  EXPECT_EQ(reported(sap), brute_force(live));
}

}  // namespace
