// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/light_space.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace {

geom::Bounds box(glm::dvec3 lo, glm::dvec3 hi) {
  geom::Bounds b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

TEST(LightSpace, SpotLightProjectsByTangentAndPlanarDepth) {
  geom::Light spot;
  spot.kind = geom::LightKind::kSpot;
  spot.position = {0, 10, 0};
  spot.direction = {0, -1, 0};
  spot.outer_cone = 0.5;
  const geom::LightView view = geom::make_light_view(spot, {});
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

}  // namespace
