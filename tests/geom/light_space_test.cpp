// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/light_space.hpp"

#include <array>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include <gtest/gtest.h>

namespace {

geom::Bounds box(glm::dvec3 lo, glm::dvec3 hi) {
  geom::Bounds b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

// A spot light at (0, 10, 0) shining down, with the given outer cone.
geom::LightView spot_down(double outer_cone) {
  geom::Light spot;
  spot.kind = geom::LightKind::kSpot;
  spot.position = {0, 10, 0};
  spot.direction = {0, -1, 0};
  spot.outer_cone = outer_cone;
  return geom::make_light_view(spot, {});
}

TEST(LightSpace, SpotLightProjectsByTangentAndPlanarDepth) {
  const geom::LightView view = spot_down(0.5);
  EXPECT_NEAR(view.window.max_x, std::tan(0.5), 1e-6);
  // A unit box centred on the axis at depths 4..6 (y from 6 down to 4).
  const geom::LightSpaceBox b = geom::project_bounds(view, box({-1, 4, -1}, {1, 6, 1}));
  EXPECT_TRUE(b.in_front);
  EXPECT_TRUE(b.inside);
  EXPECT_DOUBLE_EQ(b.zmin, 4.0);
  EXPECT_DOUBLE_EQ(b.zmax, 6.0);
  // Widest at the nearest face: 1 / 4.
  EXPECT_LE(b.rect.min_x, -0.25f);
  EXPECT_GE(b.rect.max_x, 0.25f);
  EXPECT_NEAR(b.rect.max_x, 0.25, 1e-6);
  EXPECT_NEAR(b.rect.max_y, 0.25, 1e-6);
  // The depth function agrees with project().
  const geom::LightDepth d = view.depth();
  EXPECT_DOUBLE_EQ(d.z({3, 2, 1}), view.project({3, 2, 1}).z);
  EXPECT_DOUBLE_EQ(d.z({3, 2, 1}), 8.0);
}

TEST(LightSpace, BoxAroundTheLightIsNotInFront) {
  geom::Light spot;
  spot.kind = geom::LightKind::kSpot;
  spot.position = {0, 0, 0};
  spot.direction = {0, 0, -1};
  const geom::LightView view = geom::make_light_view(spot, {});
  const geom::LightSpaceBox b = geom::project_bounds(view, box({-1, -1, -1}, {1, 1, 1}));
  EXPECT_FALSE(b.in_front);
  EXPECT_FALSE(b.inside);
  EXPECT_EQ(b.rect.min_x, view.window.min_x);
  EXPECT_EQ(b.rect.max_y, view.window.max_y);
}

TEST(LightSpace, DirectionalIsOrthographicOverTheRegion) {
  geom::Light sun;
  sun.kind = geom::LightKind::kDirectional;
  sun.direction = {0, 0, -1};
  const geom::Bounds region = box({-5, -5, -5}, {5, 5, 5});
  const geom::LightView view = geom::make_light_view(sun, region);
  EXPECT_EQ(view.projection, geom::LightProjection::kOrthographic);
  const geom::LightSpaceBox b = geom::project_bounds(view, box({1, 1, -2}, {2, 3, 0}));
  EXPECT_TRUE(b.inside);
  EXPECT_NEAR(b.rect.max_x - b.rect.min_x, 1.0, 1e-6);
  EXPECT_NEAR(b.rect.max_y - b.rect.min_y, 2.0, 1e-6);
  EXPECT_NEAR(b.zmax - b.zmin, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(b.zmin, 0.0);  // depth = dot(direction, p): -z
}

TEST(LightSpace, PointLightFrustumAroundTheRegion) {
  geom::Light bulb;
  bulb.kind = geom::LightKind::kPoint;
  bulb.position = {0, 20, 0};
  const geom::Bounds region = box({-2, -1, -2}, {2, 1, 2});
  const geom::LightView view = geom::make_light_view(bulb, region);
  EXPECT_NEAR(view.axis.y, -1.0, 1e-12);
  // Widest corner: 2 / 19 in tangent units.
  EXPECT_NEAR(view.window.max_x, 2.0 / 19.0, 1e-6);
  EXPECT_TRUE(geom::project_bounds(view, region).inside);
  EXPECT_FALSE(geom::project_bounds(view, box({10, -1, 0}, {11, 0, 1})).inside);
  // Light inside the region: the window is the 60-degree cap.
  bulb.position = {0, 0, 0};
  EXPECT_NEAR(geom::make_light_view(bulb, region).window.max_x, std::sqrt(3.0), 1e-6);
}

// The light-space box of a point set is the rectangle of the points' images: a tilted bar's
// own corners give a tighter rectangle than its world box, and the world box's corners give
// exactly project_bounds.
TEST(LightSpace, PointSetsProjectToTheirImagesRectangle) {
  const geom::LightView view = spot_down(1.0);
  // A thin diagonal bar from (-2, 5, -2) to (2, 5, 2).
  const std::vector<glm::dvec3> bar = {{-2, 5, -2}, {-1.9, 5, -2.1}, {2, 5, 2}, {2.1, 5, 1.9}};
  geom::Bounds world;
  for (const glm::dvec3& p : bar) world.extend(p);
  const geom::LightSpaceBox tight = geom::project_points(view, bar);
  const geom::LightSpaceBox loose = geom::project_bounds(view, world);
  EXPECT_TRUE(tight.in_front);
  EXPECT_DOUBLE_EQ(tight.zmin, 5.0);
  EXPECT_DOUBLE_EQ(tight.zmax, 5.0);
  for (const glm::dvec3& p : bar) {
    const glm::dvec3 image = view.project(p);
    EXPECT_GE(image.x, tight.rect.min_x);
    EXPECT_LE(image.x, tight.rect.max_x);
    EXPECT_GE(image.y, tight.rect.min_y);
    EXPECT_LE(image.y, tight.rect.max_y);
  }
  EXPECT_LE(tight.rect.max_x - tight.rect.min_x, loose.rect.max_x - loose.rect.min_x);
  std::array<glm::dvec3, 8> corners;
  for (int i = 0; i < 8; ++i) {
    corners[i] = {i & 1 ? world.max.x : world.min.x, i & 2 ? world.max.y : world.min.y,
                  i & 4 ? world.max.z : world.min.z};
  }
  const geom::LightSpaceBox same = geom::project_points(view, corners);
  EXPECT_EQ(same.rect.min_x, loose.rect.min_x);
  EXPECT_EQ(same.rect.max_y, loose.rect.max_y);
  EXPECT_EQ(same.zmax, loose.zmax);
  // A point at the light's plane makes the set unbounded.
  const std::vector<glm::dvec3> touching = {{0, 10, 1}, {0, 5, 0}};
  EXPECT_FALSE(geom::project_points(view, touching).in_front);
}

// Six 90-degree faces around a point light: orthonormal frames along +-X, +-Y, +-Z, and
// every point but the light lies in front of and inside at least one of them.
TEST(LightSpace, CubeFacesCoverEveryDirection) {
  geom::Light bulb;
  bulb.kind = geom::LightKind::kPoint;
  bulb.position = {1, 2, 3};
  const std::array<geom::LightView, 6> faces = geom::cube_face_views(bulb);
  for (int f = 0; f < 6; ++f) {
    glm::dvec3 axis(0.0);
    axis[f / 2] = f % 2 == 0 ? 1.0 : -1.0;
    EXPECT_EQ(faces[f].axis, axis);
    EXPECT_NEAR(std::abs(glm::dot(glm::cross(faces[f].u, faces[f].v), axis)), 1.0, 1e-12);
    EXPECT_EQ(faces[f].window.max_x, 1.0f);
  }
  uint32_t state = 12345u;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1u << 24) * 2.0 - 1.0;
  };
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 p = bulb.position + glm::dvec3(next(), next(), next()) * 10.0;
    int seen = 0;
    for (const geom::LightView& face : faces) {
      const glm::dvec3 image = face.project(p);
      seen += image.z > 0.0 && std::abs(image.x) <= 1.0 && std::abs(image.y) <= 1.0;
    }
    EXPECT_GE(seen, 1) << i;
  }
}

}  // namespace
