// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/loop_caps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace {

using Edge = std::pair<uint32_t, uint32_t>;

double cross(const glm::dvec2& a, const glm::dvec2& b) {
  return a.x * b.y - a.y * b.x;
}

// The winding number of the closed polygon `loop` about p.
int winding(std::span<const uint32_t> loop, std::span<const glm::dvec2> points, glm::dvec2 p) {
  int w = 0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const glm::dvec2 a = points[loop[i]], b = points[loop[(i + 1) % loop.size()]];
    const double side = cross(b - a, p - a);
    if (a.y <= p.y && b.y > p.y && side > 0.0) ++w;
    if (a.y > p.y && b.y <= p.y && side < 0.0) --w;
  }
  return w;
}

// How many triangles cover p, counted +1 counter-clockwise and -1 clockwise.
int signed_cover(std::span<const uint32_t> triangles, std::span<const glm::dvec2> points,
                 glm::dvec2 p) {
  int cover = 0;
  for (size_t t = 0; t < triangles.size(); t += 3) {
    const uint32_t tri[3] = {triangles[t], triangles[t + 1], triangles[t + 2]};
    cover += winding(tri, points, p);
  }
  return cover;
}

// A star-shaped loop about the origin with random radii: simple and, for most radii, far
// from convex.
std::vector<glm::dvec2> star(size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<double> radius(0.2, 1.0);
  std::vector<glm::dvec2> out;
  for (size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    out.push_back(radius(rng) * glm::dvec2(std::cos(a), std::sin(a)));
  }
  return out;
}

TEST(ClosedWalks, OneSquareIsOneWalk) {
  const std::vector<Edge> edges = {{2, 3}, {0, 1}, {3, 0}, {1, 2}};
  const auto walks = geom::closed_walks(edges);
  ASSERT_TRUE(walks.has_value());
  ASSERT_EQ(walks->size(), 1u);
  EXPECT_EQ((*walks)[0], (std::vector<uint32_t>{0, 1, 2, 3}));
}

TEST(ClosedWalks, TwoLoopsThroughOneVertexAreSplitThere) {
  // A bow tie: 0 -> 1 -> 2 -> 0 and 0 -> 3 -> 4 -> 0.
  const std::vector<Edge> edges = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {3, 4}, {4, 0}};
  const auto walks = geom::closed_walks(edges);
  ASSERT_TRUE(walks.has_value());
  ASSERT_EQ(walks->size(), 2u);
  for (const auto& walk : *walks) EXPECT_EQ(walk.size(), 3u);
}

TEST(ClosedWalks, EdgesThatCloseNoWalkAreRefused) {
  const std::vector<Edge> path = {{0, 1}, {1, 2}};
  EXPECT_FALSE(geom::closed_walks(path).has_value());
  const std::vector<Edge> twice_out = {{0, 1}, {0, 2}, {1, 0}};
  EXPECT_FALSE(geom::closed_walks(twice_out).has_value());
}

TEST(EarClip, SimpleLoopsAreCoveredOnceInsideAndNowhereElse) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-1.1, 1.1);
  for (int trial = 0; trial < 50; ++trial) {
    const size_t n = 3 + static_cast<size_t>(trial);
    std::vector<glm::dvec2> points = star(n, rng);
    std::vector<uint32_t> loop(n);
    for (uint32_t i = 0; i < n; ++i) loop[i] = trial % 2 ? i : static_cast<uint32_t>(n - 1 - i);
    std::vector<uint32_t> triangles;
    geom::ear_clip(loop, points, triangles);
    ASSERT_EQ(triangles.size(), 3 * (n - 2)) << "n " << n;
    // Every ear turns as the loop does: no triangle is drawn the other way round.
    const double orientation = trial % 2 ? 1.0 : -1.0;
    for (size_t t = 0; t < triangles.size(); t += 3) {
      const glm::dvec2 a = points[triangles[t]], b = points[triangles[t + 1]],
                       c = points[triangles[t + 2]];
      EXPECT_GT(orientation * cross(b - a, c - a), 0.0) << "n " << n << " triangle " << t / 3;
    }
    for (int k = 0; k < 200; ++k) {
      const glm::dvec2 p(coordinate(rng), coordinate(rng));
      EXPECT_EQ(signed_cover(triangles, points, p), winding(loop, points, p))
          << "n " << n << " at " << p.x << ", " << p.y;
    }
  }
}

TEST(EarClip, ASelfCrossingLoopStillGetsItsWindingNumbers) {
  // A pentagram: one loop through five points that winds twice about its centre.
  std::vector<glm::dvec2> points;
  for (int i = 0; i < 5; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 5.0;
    points.emplace_back(std::cos(a), std::sin(a));
  }
  const std::vector<uint32_t> loop = {0, 2, 4, 1, 3};
  std::vector<uint32_t> triangles;
  geom::ear_clip(loop, points, triangles);
  EXPECT_EQ(triangles.size(), 9u);
  EXPECT_EQ(winding(loop, points, {0.0, 0.0}), 2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coordinate(-1.1, 1.1);
  for (int k = 0; k < 500; ++k) {
    const glm::dvec2 p(coordinate(rng), coordinate(rng));
    EXPECT_EQ(signed_cover(triangles, points, p), winding(loop, points, p));
  }
}

TEST(EarClip, ThereAndBackNeedsNoTriangle) {
  const std::vector<glm::dvec2> points = {{0, 0}, {1, 0}};
  const std::vector<uint32_t> loop = {0, 1};
  std::vector<uint32_t> triangles;
  geom::ear_clip(loop, points, triangles);
  EXPECT_TRUE(triangles.empty());
}

}  // namespace
