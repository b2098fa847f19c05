// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/hierarchy.hpp"

#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

namespace {

std::vector<geom::HierarchyItem> random_items(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-50.0, 50.0), size(0.1, 4.0);
  std::vector<geom::HierarchyItem> items;
  for (size_t i = 0; i < n; ++i) {
    geom::HierarchyItem item;
    item.instance = uint32_t(i / 4);
    item.sub_object = i % 4 == 0 ? geom::kWholeObject : uint32_t(i % 4);
    const glm::dvec3 c(pos(rng), pos(rng), pos(rng));
    const glm::dvec3 h(size(rng), size(rng), size(rng));
    item.bounds.extend(c - h);
    item.bounds.extend(c + h);
    items.push_back(item);
  }
  return items;
}

bool outside(const geom::Bounds& b, const glm::dvec4& p) {
  // Brute force over all eight corners.
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 c((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y,
                       (i & 4) ? b.max.z : b.min.z);
    if (glm::dot(glm::dvec3(p), c) + p.w >= 0.0) return false;
  }
  return true;
}

TEST(Hierarchy, AabbQueryMatchesBruteForce) {
  const auto h = geom::build_hierarchy(random_items(2000, 1));
  ASSERT_FALSE(h.nodes.empty());
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> pos(-60.0, 60.0), size(0.0, 20.0);
  for (int q = 0; q < 50; ++q) {
    geom::Bounds box;
    const glm::dvec3 c(pos(rng), pos(rng), pos(rng));
    const glm::dvec3 e(size(rng), size(rng), size(rng));
    box.extend(c - e);
    box.extend(c + e);
    std::vector<uint32_t> expected;
    for (uint32_t i = 0; i < h.items.size(); ++i) {
      const auto& b = h.items[i].bounds;
      if (b.max.x >= box.min.x && b.min.x <= box.max.x && b.max.y >= box.min.y &&
          b.min.y <= box.max.y && b.max.z >= box.min.z && b.min.z <= box.max.z)
        expected.push_back(i);
    }
    EXPECT_EQ(geom::query_aabb(h, box), expected) << q;
  }
}

TEST(Hierarchy, FrustumQueryMatchesBruteForcePlaneTest) {
  const auto h = geom::build_hierarchy(random_items(3000, 5), {.max_leaf_items = 2});
  // Leaves hold at most two items and every item is under exactly one leaf.
  std::vector<int> seen(h.items.size(), 0);
  for (const auto& node : h.nodes)
    if (node.leaf()) {
      EXPECT_LE(node.count, 2u);
      for (uint32_t i = node.first; i < node.first + node.count; ++i) ++seen[h.item_order[i]];
    }
  for (int s : seen) EXPECT_EQ(s, 1);

  const glm::dmat4 proj = glm::perspective(0.9, 1.5, 0.5, 80.0);
  for (int q = 0; q < 8; ++q) {
    const double a = q * 0.8;
    const glm::dmat4 view = glm::lookAt(glm::dvec3(70.0 * std::cos(a), 10.0, 70.0 * std::sin(a)),
                                        glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0));
    const auto planes = geom::frustum_planes(proj * view);
    ASSERT_EQ(planes.size(), 6u);
    std::vector<uint32_t> expected;
    for (uint32_t i = 0; i < h.items.size(); ++i) {
      bool out = false;
      for (const auto& p : planes) out = out || outside(h.items[i].bounds, p);
      if (!out) expected.push_back(i);
    }
    const auto got = geom::query_frustum(h, proj * view);
    EXPECT_EQ(got, expected);
    EXPECT_GT(got.size(), 0u);
    EXPECT_LT(got.size(), h.items.size());
  }
  // The camera's own position is inside the near plane's half-space only in front of it.
  const glm::dmat4 view = glm::lookAt(glm::dvec3(0, 0, 10), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
  const auto planes = geom::frustum_planes(proj * view);
  EXPECT_GT(glm::dot(glm::dvec3(planes[4]), glm::dvec3(0.0)) + planes[4].w,
            0.0);  // origin in front
  EXPECT_LT(glm::dot(glm::dvec3(planes[4]), glm::dvec3(0, 0, 20)) + planes[4].w,
            0.0);  // behind camera
}

TEST(Hierarchy, EmptyAndDegenerateInputs) {
  const auto none = geom::build_hierarchy({});
  EXPECT_TRUE(none.nodes.empty());
  EXPECT_TRUE(geom::query_aabb(none, geom::Bounds{{-1, -1, -1}, {1, 1, 1}}).empty());
  // Many identical boxes (coincident centres) still build and are all found.
  std::vector<geom::HierarchyItem> same(100);
  for (auto& item : same) item.bounds = geom::Bounds{{0, 0, 0}, {1, 1, 1}};
  same[7].bounds = geom::Bounds{};  // empty bounds are never returned
  const auto h = geom::build_hierarchy(same);
  EXPECT_EQ(geom::query_aabb(h, geom::Bounds{{0.5, 0.5, 0.5}, {2, 2, 2}}).size(), 99u);
}

}  // namespace
