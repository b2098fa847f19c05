// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/winding_number.hpp"

#include <gtest/gtest.h>

#include "test_meshes.hpp"

namespace {

TEST(WindingNumber, OneInsideZeroOutside) {
  const geom::Mesh cube = geom::test::make_cube();  // the unit cube [0, 1]^3
  EXPECT_NEAR(geom::winding_number(cube, {0.5, 0.5, 0.5}), 1.0, 1e-9);
  EXPECT_NEAR(geom::winding_number(cube, {0.9, 0.1, 0.2}), 1.0, 1e-9);
  EXPECT_NEAR(geom::winding_number(cube, {1.5, 0.5, 0.5}), 0.0, 1e-9);
  EXPECT_NEAR(geom::winding_number(cube, {-3.0, 7.0, 2.0}), 0.0, 1e-9);
  EXPECT_NEAR(geom::winding_number(geom::test::make_inside_out_cube(), {0.5, 0.5, 0.5}), -1.0,
              1e-9);
}

TEST(WindingNumber, ARingHoldsTheTubeNotTheHole) {
  const geom::Mesh ring = geom::test::make_torus(48, 16, 2.0, 0.5);
  EXPECT_NEAR(geom::winding_number(ring, {2.0, 0.0, 0.0}), 1.0, 1e-6);
  EXPECT_NEAR(geom::winding_number(ring, {-1.7, 0.3, 0.2}), 1.0, 1e-6);
  EXPECT_NEAR(geom::winding_number(ring, {0.0, 0.0, 0.0}), 0.0, 1e-6);
  EXPECT_NEAR(geom::winding_number(ring, {0.0, 0.0, 1.0}), 0.0, 1e-6);
}

}  // namespace
