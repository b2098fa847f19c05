// SPDX-License-Identifier: GPL-3.0-or-later
// geom::repair on hand-built meshes whose right answer is known.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "geom/repair.hpp"
#include "geom/validate.hpp"
#include "support/sanitizer.hpp"
#include "test_meshes.hpp"

namespace {

using geom::Mesh;
using geom::RepairResult;

// Unit cube [0,1]^3, 8 vertices, 12 triangles, counter-clockwise seen from outside.
Mesh make_cube(glm::dvec3 offset = glm::dvec3(0.0), double size = 1.0) {
  Mesh mesh;
  mesh.name = "cube";
  for (int i = 0; i < 8; ++i) {
    mesh.positions.push_back(offset + size * glm::dvec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  }
  mesh.indices = {0, 2, 1, 1, 2, 3,   // z = 0, normal -z
                  4, 5, 6, 5, 7, 6,   // z = 1
                  0, 1, 4, 1, 5, 4,   // y = 0
                  2, 6, 3, 3, 6, 7,   // y = 1
                  0, 4, 2, 2, 4, 6,   // x = 0
                  1, 3, 5, 3, 7, 5};  // x = 1
  return mesh;
}

Mesh append(Mesh a, const Mesh& b) {
  const uint32_t base = static_cast<uint32_t>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (uint32_t i : b.indices) a.indices.push_back(base + i);
  return a;
}

void flip_face(Mesh& mesh, size_t face) {
  std::swap(mesh.indices[3 * face + 1], mesh.indices[3 * face + 2]);
}

void erase_face(Mesh& mesh, size_t face) {
  mesh.indices.erase(mesh.indices.begin() + 3 * face, mesh.indices.begin() + 3 * face + 3);
}

// Count of the step named `step`, or -1 when repair did not report it.
long step_count(const RepairResult& r, const std::string& step) {
  for (const geom::RepairStep& s : r.steps) {
    if (s.step == step) return static_cast<long>(s.count);
  }
  return -1;
}

// A flat n x n grid of quads in z = 0: an open sheet.
Mesh make_grid(int n) {
  Mesh mesh;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) mesh.positions.emplace_back(x, y, 0.0);
  }
  auto at = [n](int x, int y) { return static_cast<uint32_t>(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      mesh.indices.insert(mesh.indices.end(), {at(x, y), at(x + 1, y), at(x + 1, y + 1)});
      mesh.indices.insert(mesh.indices.end(), {at(x, y), at(x + 1, y + 1), at(x, y + 1)});
    }
  }
  return mesh;
}

void expect_valid(const RepairResult& r) {
  EXPECT_TRUE(r.valid_blocker) << r.reason;
  EXPECT_TRUE(r.reason.empty()) << r.reason;
  EXPECT_TRUE(r.report.valid_blocker);
  // An independent look at the result, not the report repair carried along.
  EXPECT_TRUE(geom::validate(r.mesh).valid_blocker);
  EXPECT_LE(r.bounds_change, 0.01);
}

void expect_shape_kept(const RepairResult& r,
                       double max_deviation = geom::RepairOptions{}.max_deviation) {
  EXPECT_TRUE(r.shape_kept) << r.shape_reason;
  EXPECT_TRUE(r.shape_reason.empty());
  EXPECT_LE(r.fidelity.hausdorff, max_deviation);
}

// A closed unit cube whose top (z = 1) is a fan around v, a vertex `lift` inside the edge
// from (1,1,1) to (0,1,1), with the notch closed by a sliver face (6, v, 7): valid in
// double, but v rounds onto the edge in float, and the sliver becomes collinear.
Mesh cube_with_sliver(double lift) {
  Mesh mesh = make_cube();
  // Drop the two z = 1 triangles (faces 2 and 3), then add the fan and the sliver.
  mesh.indices.erase(mesh.indices.begin() + 6, mesh.indices.begin() + 12);
  const uint32_t v = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.emplace_back(0.5, 1.0 - lift, 1.0);
  mesh.indices.insert(mesh.indices.end(), {4, 5, v, 5, 7, v, 6, 4, v, 6, v, 7});
  return mesh;
}

// Through a volatile, as repair does: GCC 12 at -O3 with -frounding-math can drop a
// vectorized double -> float -> double round trip.
double as_float(double x) {
  volatile float stored = static_cast<float>(x);
  return stored;
}

bool float_exact(const Mesh& mesh) {
  return std::all_of(mesh.positions.begin(), mesh.positions.end(), [](const glm::dvec3& p) {
    return p.x == as_float(p.x) && p.y == as_float(p.y) && p.z == as_float(p.z);
  });
}

Mesh rounded_to_float(Mesh mesh) {
  for (glm::dvec3& p : mesh.positions) p = {as_float(p.x), as_float(p.y), as_float(p.z)};
  return mesh;
}

TEST(Repair, ClosedCubeNeedsNothing) {
  const RepairResult r = geom::repair(make_cube());
  expect_valid(r);
  EXPECT_EQ(r.mesh.face_count(), 12u);
  for (const char* step : {"weld", "remove_degenerate", "remove_duplicate", "orient", "stitch",
                           "fill_holes", "orient_outward"}) {
    EXPECT_EQ(step_count(r, step), 0) << step;
  }
}

TEST(Repair, CubeWithMissingFaceIsFilled) {
  Mesh mesh = make_cube();
  erase_face(mesh, 3);  // one triangle of z = 1
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_EQ(step_count(r, "fill_holes"), 1);
  EXPECT_GE(step_count(r, "fill_hole_faces"), 1);
  EXPECT_EQ(r.bounds_change, 0.0);
}

TEST(Repair, CubeWithMissingSideIsFilledFlat) {
  Mesh mesh = make_cube();
  erase_face(mesh, 3);
  erase_face(mesh, 2);  // the whole z = 1 side: a four-edge hole
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_EQ(step_count(r, "fill_holes"), 1);
  for (const glm::dvec3& p : r.mesh.positions) {  // the patch lies in the hole's plane
    EXPECT_LE(p.z, 1.0);
  }
}

TEST(Repair, HoleLongerThanTheLimitStaysOpenAndIsReported) {
  Mesh mesh = make_cube();
  erase_face(mesh, 3);
  erase_face(mesh, 2);
  const RepairResult r = geom::repair(mesh, {.max_hole_edges = 3});
  EXPECT_FALSE(r.valid_blocker);
  EXPECT_EQ(step_count(r, "fill_holes"), 0);
  EXPECT_NE(r.reason.find("max_hole_edges"), std::string::npos) << r.reason;
}

TEST(Repair, FlippedFaceIsReoriented) {
  Mesh mesh = make_cube();
  flip_face(mesh, 5);
  ASSERT_FALSE(geom::validate(mesh).valid_blocker);
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_GE(step_count(r, "orient") + step_count(r, "orient_outward"), 1);
}

TEST(Repair, InsideOutCubeBecomesOutward) {
  Mesh mesh = make_cube();
  for (size_t f = 0; f < mesh.face_count(); ++f) flip_face(mesh, f);
  ASSERT_FALSE(geom::validate(mesh).valid_blocker);
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  ASSERT_TRUE(r.report.outward.has_value());
  EXPECT_TRUE(*r.report.outward);
  EXPECT_NEAR(r.report.signed_volume, 1.0, 1e-12);
  // Whichever step turned it, every face was flipped once, and the count says so.
  EXPECT_EQ(step_count(r, "orient") + step_count(r, "orient_outward"), 12);
}

TEST(Repair, DuplicatedVerticesAreWelded) {
  const Mesh cube = make_cube();
  Mesh soup;  // every triangle on its own three vertices, as STL stores it
  for (uint32_t i : cube.indices) {
    soup.indices.push_back(static_cast<uint32_t>(soup.positions.size()));
    soup.positions.push_back(cube.positions[i]);
  }
  const RepairResult r = geom::repair(soup);
  expect_valid(r);
  EXPECT_EQ(step_count(r, "weld"), 36 - 8);
  EXPECT_EQ(r.mesh.vertex_count(), 8u);
}

TEST(Repair, NearbyVerticesWeldOnlyWithinTolerance) {
  Mesh mesh = make_cube();
  erase_face(mesh, 3);
  // Face 3 again, on a copy of vertex 7 displaced by 1e-6: a crack without tolerance.
  mesh.positions.push_back(mesh.positions[7] + glm::dvec3(1e-6, 0.0, 0.0));
  mesh.indices.insert(mesh.indices.end(), {5, 8, 6});
  const RepairResult r = geom::repair(mesh, {.weld_tolerance = 1e-5});
  expect_valid(r);
  EXPECT_EQ(step_count(r, "weld_tolerance"), 1);
  EXPECT_EQ(step_count(r, "fill_holes"), 0);
}

TEST(Repair, ZeroAreaFaceIsRemovedAndCounted) {
  Mesh mesh = make_cube();
  mesh.indices.insert(mesh.indices.end(), {0, 0, 7});
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_EQ(step_count(r, "remove_degenerate"), 1);
  EXPECT_EQ(r.mesh.face_count(), 12u);
}

TEST(Repair, DuplicateFaceIsRemovedAndCounted) {
  Mesh mesh = make_cube();
  mesh.indices.insert(mesh.indices.end(), {0, 2, 1});
  mesh.indices.insert(mesh.indices.end(), {5, 6, 7});  // face 4 with the other winding
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_EQ(step_count(r, "remove_duplicate"), 2);
  EXPECT_EQ(r.mesh.face_count(), 12u);
}

TEST(Repair, FlatGridIsAnOpenSheetNotAVolume) {
  const Mesh grid = make_grid(4);
  const RepairResult r = geom::repair(grid);
  EXPECT_FALSE(r.valid_blocker);
  EXPECT_NE(r.reason.find("open sheet"), std::string::npos) << r.reason;
  EXPECT_EQ(step_count(r, "open_sheets"), 1);
  // Left as it was: no patch faces remain.
  EXPECT_EQ(r.mesh.face_count(), grid.face_count());
}

TEST(Repair, TwoCubesSharingAnEdgeAreSplitIntoTwoValidShells) {
  // The second cube touches the first only along the edge x = 1, y = 1.
  const Mesh mesh = append(make_cube(), make_cube(glm::dvec3(1.0, 1.0, 0.0)));
  ASSERT_FALSE(geom::validate(mesh).valid_blocker);
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_GE(step_count(r, "split_nonmanifold"), 2);
  EXPECT_GE(step_count(r, "separate_split_vertices"), 2);
  EXPECT_EQ(r.report.component_count, 2u);
}

TEST(Repair, TwoCubesSharingAVertexAreSplit) {
  const Mesh mesh = append(make_cube(), make_cube(glm::dvec3(1.0, 1.0, 1.0)));
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_GE(step_count(r, "split_nonmanifold"), 1);
}

TEST(Repair, KeepLargestDropsTheRestAndCountsIt) {
  const Mesh mesh = append(make_cube(glm::dvec3(0.0), 2.0), make_cube(glm::dvec3(5.0)));
  const RepairResult r = geom::repair(mesh, {.keep_largest = true});
  expect_valid(r);
  EXPECT_EQ(step_count(r, "drop_components"), 1);
  EXPECT_EQ(step_count(r, "drop_component_faces"), 12);
  EXPECT_EQ(r.mesh.face_count(), 12u);
  // Without the option both stay.
  const RepairResult both = geom::repair(mesh);
  expect_valid(both);
  EXPECT_EQ(both.mesh.face_count(), 24u);
}

TEST(Repair, NestedShellsAreOrientedByNesting) {
  // A hollow box: the inner cube must face inwards (towards the cavity).
  Mesh inner = make_cube(glm::dvec3(1.0), 1.0);
  const Mesh mesh = append(make_cube(glm::dvec3(0.0), 3.0), inner);
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_NEAR(r.report.signed_volume, 27.0 - 1.0, 1e-9);
}

TEST(Repair, IntersectingCubesAreReportedWhenRemovalIsOff) {
  const Mesh mesh = append(make_cube(), make_cube(glm::dvec3(0.5, 0.5, 0.5)));
  const RepairResult r = geom::repair(mesh, {.remove_self_intersections = false});
  EXPECT_FALSE(r.valid_blocker);
  EXPECT_NE(r.reason.find("self_intersections"), std::string::npos) << r.reason;
}

TEST(Repair, IntersectingCubesBecomeTheirUnion) {
  const Mesh mesh = append(make_cube(), make_cube(glm::dvec3(0.5, 0.5, 0.5)));
  ASSERT_FALSE(geom::validate(mesh).valid_blocker);
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_EQ(step_count(r, "union_crossing_shells"), 2);
  EXPECT_NEAR(r.report.signed_volume, 2.0 - 0.125, 1e-9);  // two cubes less their overlap
  EXPECT_EQ(r.report.component_count, 1u);
}

// A closed square tube of half-width r swept along the alpha curve (t^2 - 1, t (t^2 - 1)),
// t in [-1.3, 1.3], capped at both ends: one shell that runs through itself where the curve
// crosses itself (t = +-1), a limb grown through the body.
Mesh make_self_crossing_tube(double r) {
  constexpr int kSteps = 64;
  Mesh mesh;
  mesh.name = "tube";
  auto at = [](double t) { return glm::dvec2(t * t - 1.0, t * (t * t - 1.0)); };
  for (int i = 0; i <= kSteps; ++i) {
    const double t = -1.3 + 2.6 * i / kSteps;
    const glm::dvec2 d = glm::normalize(at(t + 1e-4) - at(t - 1e-4));
    const glm::dvec2 n(-d.y, d.x);
    for (const auto& [s, z] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const glm::dvec2 p = at(t) + s * r * n;
      mesh.positions.emplace_back(p.x, p.y, z * r);
    }
  }
  for (uint32_t i = 0; i < kSteps; ++i) {
    for (uint32_t k = 0; k < 4; ++k) {
      const uint32_t a = 4 * i + k, b = 4 * i + (k + 1) % 4, c = b + 4, d = a + 4;
      mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
    }
  }
  const uint32_t e = 4 * kSteps;
  mesh.indices.insert(mesh.indices.end(), {0, 2, 1, 0, 3, 2, e, e + 1, e + 2, e, e + 2, e + 3});
  return mesh;
}

TEST(Repair, SelfCrossingShellBecomesItsOuterSurface) {
  const Mesh mesh = make_self_crossing_tube(0.15);
  const geom::ValidationReport before = geom::validate(mesh);
  ASSERT_FALSE(before.valid_blocker);
  ASSERT_GT(before.signed_volume, 0.0);  // outward, but the crossing counts twice
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_GT(step_count(r, "autorefine_crossings"), 0);
  EXPECT_EQ(step_count(r, "remove_self_intersections"), 0);
  EXPECT_LT(r.bounds_change, 1e-9);  // nothing cut away: the outer surface keeps the box
  // The union loses exactly the doubly counted crossing: at most a cube of side 2r per
  // crossing over the sine of the crossing angle (here about 60 degrees), at least a tenth
  // of one. (Removal instead, cutting and refilling, loses 0.065.)
  const double lost = before.signed_volume - r.report.signed_volume;
  EXPECT_GT(lost, 0.1 * std::pow(0.3, 3));
  EXPECT_LT(lost, 2.0 * std::pow(0.3, 3));
}

TEST(Repair, StrayTriangleInsideTheBoxIsDebris) {
  Mesh mesh = make_cube(glm::dvec3(0.0), 2.0);
  const Mesh triangle{.positions = {{0.5, 0.5, 0.5}, {0.6, 0.5, 0.5}, {0.5, 0.6, 0.5}},
                      .indices = {0, 1, 2}};
  mesh = append(mesh, triangle);
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_EQ(step_count(r, "remove_debris"), 1);
  EXPECT_EQ(r.mesh.face_count(), 12u);
}

TEST(Repair, SheetThatCarriesTheBoxIsNoDebris) {
  // A small triangle beside the cube: removing it would move the bounding box.
  Mesh mesh = make_cube(glm::dvec3(0.0), 2.0);
  const Mesh triangle{.positions = {{2.5, 0.5, 0.5}, {2.6, 0.5, 0.5}, {2.5, 0.6, 0.5}},
                      .indices = {0, 1, 2}};
  const RepairResult r = geom::repair(append(mesh, triangle));
  EXPECT_FALSE(r.valid_blocker);
  EXPECT_EQ(step_count(r, "remove_debris"), 0);
  EXPECT_NE(r.reason.find("open sheet"), std::string::npos) << r.reason;
}

TEST(Repair, WallBetweenTwoGluedTetrahedraIsRemoved) {
  // Two tetrahedra on the triangle 0-1-2, each storing that face with its own winding.
  Mesh mesh;
  mesh.positions = {{1, 0, 0}, {-0.5, 0.8660254, 0}, {-0.5, -0.8660254, 0}, {0, 0, 1}, {0, 0, -1}};
  mesh.indices = {3, 0, 1, 3, 1, 2, 3, 2, 0, 2, 1, 0,   // top, base facing -z
                  4, 1, 0, 4, 2, 1, 4, 0, 2, 0, 1, 2};  // bottom, base facing +z
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_EQ(step_count(r, "remove_internal_faces"), 2);
  EXPECT_EQ(r.mesh.face_count(), 6u);
}

TEST(Repair, InputIsNotModified) {
  Mesh mesh = make_cube();
  erase_face(mesh, 0);
  flip_face(mesh, 4);
  const Mesh copy = mesh;
  const RepairResult r = geom::repair(mesh);
  EXPECT_EQ(mesh.positions, copy.positions);
  EXPECT_EQ(mesh.indices, copy.indices);
  expect_valid(r);
}

TEST(Repair, EmptyAndNonFiniteInputGiveAReasonNotACrash) {
  const RepairResult empty = geom::repair(Mesh{});
  EXPECT_FALSE(empty.valid_blocker);
  EXPECT_NE(empty.reason.find("empty"), std::string::npos);

  Mesh all_degenerate;
  all_degenerate.positions = {{0, 0, 0}, {1, 0, 0}};
  all_degenerate.indices = {0, 0, 1};
  const RepairResult degenerate = geom::repair(all_degenerate);
  EXPECT_FALSE(degenerate.valid_blocker);
  EXPECT_EQ(step_count(degenerate, "remove_degenerate"), 1);

  Mesh nan = make_cube();
  nan.positions[3].x = std::nan("");
  const RepairResult r = geom::repair(nan);
  EXPECT_FALSE(r.valid_blocker);
  EXPECT_NE(r.reason.find("non-finite"), std::string::npos) << r.reason;
}

}  // namespace

// One shell with a corner pushed through its opposite face: it crosses itself, so only
// remove_self_intersections could help. A spent budget stops it before its first region.
Mesh make_dented_cube() {
  Mesh mesh = make_cube();
  mesh.positions[7] = glm::dvec3(0.3, 0.3, -0.5);
  return mesh;
}

TEST(Repair, SpentSelfIntersectionBudgetStopsRemovalAndSaysSo) {
  const Mesh mesh = make_dented_cube();
  ASSERT_GT(geom::validate(mesh).self_intersecting_pair_count.value_or(0), 0u);
  const RepairResult r = geom::repair(mesh, {.self_intersection_budget_s = 0.0});
  EXPECT_FALSE(r.valid_blocker);
  EXPECT_EQ(step_count(r, "remove_self_intersections_stopped"), 1);
  EXPECT_EQ(step_count(r, "remove_self_intersections"), 0);
  EXPECT_NE(r.reason.find("budget"), std::string::npos) << r.reason;
}

TEST(Repair, SelfIntersectionBudgetIsNotSpentOnASmallMesh) {
  const RepairResult r = geom::repair(make_dented_cube());
  EXPECT_EQ(step_count(r, "remove_self_intersections_stopped"), 0);
  EXPECT_EQ(r.reason.find("budget"), std::string::npos) << r.reason;
}

TEST(Repair, EnvelopeKeepsSelfIntersectionRemovalOnTheSurface) {
  const RepairResult r = geom::repair(make_dented_cube(), {.self_intersection_envelope = 0.002});
  EXPECT_GE(step_count(r, "remove_self_intersections"), 0);
  EXPECT_LE(r.bounds_change, 0.002 + 1e-9);
}

// Boxes on a half-unit grid that overlap and touch along faces and edges, floors and walls
// missing: a city block as public models store one. On these seeds CGAL 5.5's
// corefinement looped forever (and crashed on a public city model) while its operands were
// taken unchecked; now the union is tried only on operands that meet its preconditions,
// in a child process.
TEST(Repair, TouchingCrossingBoxBlocksEndWithoutCrashOrHang) {
  for (uint32_t seed : {22u, 51u, 80u, 116u, 273u, 290u}) {
    const Mesh block = geom::test::make_box_block(seed, 4);
    const RepairResult r = geom::repair(block);
    EXPECT_TRUE(r.failed_step.empty()) << seed << ": " << r.reason;
    EXPECT_GT(r.mesh.face_count(), 0u) << seed;
    EXPECT_EQ(r.valid_blocker, r.reason.empty()) << seed << ": " << r.reason;
  }
}

// A crash inside a step (injected: SHADOWKIT_CRASH_AT_STEP) is a reported failure naming
// the step, with the input given back unrepaired, and the caller carries on.
TEST(Repair, ACrashInsideAStepIsAReportedFailure) {
  const Mesh open = geom::test::make_cube_missing_face();
  ASSERT_EQ(::setenv("SHADOWKIT_CRASH_AT_STEP", "fill_holes", 1), 0);
  const RepairResult crashed = geom::repair(open);
  ::unsetenv("SHADOWKIT_CRASH_AT_STEP");
  EXPECT_EQ(crashed.failed_step, "fill_holes");
  EXPECT_FALSE(crashed.valid_blocker);
  const std::string crash = "'fill_holes' crashed (signal " +
                            std::to_string(testing_support::segv_as_seen()) + ", " +
                            testing_support::segv_name_as_seen() + ")";
  EXPECT_NE(crashed.reason.find(crash), std::string::npos) << crashed.reason;
  EXPECT_EQ(crashed.mesh.positions, open.positions);
  EXPECT_EQ(crashed.mesh.indices, open.indices);
  const RepairResult again = geom::repair(open);
  EXPECT_TRUE(again.failed_step.empty());
  EXPECT_TRUE(again.valid_blocker) << again.reason;
}

namespace {

TEST(RepairFloat, WhatRoundingBreaksIsRepairedAgain) {
  const Mesh mesh = cube_with_sliver(1e-9);
  ASSERT_TRUE(geom::validate(mesh).valid_blocker);
  ASSERT_FALSE(geom::validate(rounded_to_float(mesh)).valid_blocker);  // the sliver collapses

  // In double nothing needs doing; stored as float, the result is a valid blocker exactly as
  // written.
  const RepairResult in_double = geom::repair(mesh);
  expect_valid(in_double);
  EXPECT_EQ(in_double.mesh.face_count(), mesh.face_count());
  const RepairResult in_float = geom::repair(mesh, {.float_positions = true});
  expect_valid(in_float);
  expect_shape_kept(in_float);
  EXPECT_TRUE(float_exact(in_float.mesh));
  EXPECT_TRUE(geom::validate(rounded_to_float(in_float.mesh)).valid_blocker);
}

TEST(RepairFloat, NewVerticesAreRoundedAndStillValid) {
  Mesh mesh = make_cube(glm::dvec3(1000.1, -0.3, 7.7), 0.37);
  erase_face(mesh, 3);
  erase_face(mesh, 9);
  const RepairResult r = geom::repair(mesh, {.float_positions = true});
  expect_valid(r);
  EXPECT_TRUE(float_exact(r.mesh));
  EXPECT_GE(step_count(r, "round_to_float"), 0);
  EXPECT_GE(step_count(r, "repair_after_rounding"), 0);
}

TEST(RepairShells, AFlippedBoxBesideALargerOneIsFlipped) {
  Mesh flipped = make_cube(glm::dvec3(3, 0, 0), 0.5);
  for (size_t f = 0; f < flipped.face_count(); ++f) flip_face(flipped, f);
  const Mesh mesh = append(make_cube(), flipped);
  ASSERT_EQ(geom::validate(mesh).misoriented_shell_count, 1u);
  const RepairResult r = geom::repair(mesh);
  expect_valid(r);
  EXPECT_EQ(step_count(r, "orient_outward"), 12);
  EXPECT_EQ(r.report.misoriented_shell_count, 0u);
}

TEST(Fidelity, IdenticalMeshesAreZeroApart) {
  const geom::ShapeFidelity f = geom::measure_fidelity(make_cube(), make_cube(), 0.005);
  EXPECT_EQ(f.hausdorff, 0.0);
  ASSERT_TRUE(f.volume_change.has_value());
  EXPECT_NEAR(*f.volume_change, 0.0, 1e-12);
  EXPECT_NEAR(f.area_change, 0.0, 1e-12);
  EXPECT_EQ(f.dropped_area_share, 0.0);
  EXPECT_TRUE(f.dropped_parts.empty());
}

TEST(Fidelity, AGrownCubeIsItsCornerMoveAway) {
  // Scaled by 1.002 about its centre: each corner moves 0.001 * sqrt(3) from the cube, a
  // thousandth of the diagonal; the cube's own points are 0.001 inside the grown one.
  const Mesh grown = make_cube(glm::dvec3(-0.001), 1.002);
  const geom::ShapeFidelity f = geom::measure_fidelity(make_cube(), grown, 0.005);
  EXPECT_NEAR(f.result_to_reference, 0.001, f.error_bound + 1e-9);
  EXPECT_NEAR(f.reference_to_result, 0.001 / std::sqrt(3.0), f.error_bound + 1e-9);
  EXPECT_NEAR(f.hausdorff, 0.001, f.error_bound + 1e-9);
  ASSERT_TRUE(f.volume_change.has_value());
  EXPECT_NEAR(*f.volume_change, 1.002 * 1.002 * 1.002 - 1.0, 1e-9);
  EXPECT_TRUE(f.dropped_parts.empty());
}

TEST(Fidelity, APartTheResultLostIsListed) {
  // The reference: the cube and a 4 x 4 sheet far above it; the result kept only the cube.
  Mesh sheet = geom::test::transformed(make_grid(4), 0.25, glm::dvec3(0, 0, 3));
  const Mesh reference = append(make_cube(), sheet);
  const geom::ShapeFidelity f = geom::measure_fidelity(reference, make_cube(), 0.005);
  ASSERT_EQ(f.dropped_parts.size(), 1u);
  EXPECT_EQ(f.dropped_parts[0].face_count, 32u);
  EXPECT_NEAR(f.dropped_parts[0].area_share, 1.0 / 7.0, 1e-9);  // 1 of 6 + 1
  EXPECT_NEAR(f.dropped_area_share, 1.0 / 7.0, 1e-9);
  EXPECT_GT(f.dropped_parts[0].position.z, 2.9);
  EXPECT_GT(f.reference_to_result, 0.3);
  EXPECT_FALSE(f.volume_change.has_value());  // the reference is not closed
}

TEST(RepairShape, ValidAndShapeKeptAreTwoVerdicts) {
  // A patch over a hole the size of a cube's face lies far from what the input has there:
  // a valid blocker, but not the input's shape within 0.5% of the diagonal.
  Mesh mesh = make_cube();
  erase_face(mesh, 3);
  const RepairResult patched = geom::repair(mesh);
  expect_valid(patched);
  EXPECT_FALSE(patched.shape_kept);
  EXPECT_GT(patched.fidelity.result_to_reference, 0.1);
  EXPECT_EQ(patched.fidelity.reference_to_result, 0.0);
  EXPECT_NE(patched.shape_reason.find("the result lies up to"), std::string::npos)
      << patched.shape_reason;
  // A user who accepts the patch says so.
  expect_shape_kept(geom::repair(mesh, {.max_deviation = 0.5}), 0.5);
  // Re-orienting changes no point of the surface.
  Mesh flipped = make_cube();
  flip_face(flipped, 4);
  const RepairResult reoriented = geom::repair(flipped);
  expect_valid(reoriented);
  expect_shape_kept(reoriented);

  // A sheet far from a cube: repair cannot close the sheet, and keeps both.
  Mesh sheet = geom::test::transformed(make_grid(2), 0.5, glm::dvec3(0, 0, 3));
  const RepairResult open = geom::repair(append(make_cube(), sheet));
  EXPECT_FALSE(open.valid_blocker);
  EXPECT_NE(open.reason.find("open sheet"), std::string::npos) << open.reason;
  EXPECT_TRUE(open.shape_kept) << open.shape_reason;
  EXPECT_TRUE(open.shape_reason.empty());
}

// A cube [0,n]^3 cut into n^3 cells of 6 tetrahedra each (around the cell's main
// diagonal), written as the soup of every tetrahedron's four outward faces.
Mesh tetrahedra_cube(int n) {
  Mesh mesh;
  auto at = [n](int x, int y, int z) { return uint32_t((z * (n + 1) + y) * (n + 1) + x); };
  for (int z = 0; z <= n; ++z) {
    for (int y = 0; y <= n; ++y) {
      for (int x = 0; x <= n; ++x) mesh.positions.emplace_back(x, y, z);
    }
  }
  const int kAxisOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int cell = 0; cell < n * n * n; ++cell) {
    for (const auto& order : kAxisOrders) {
      int c[3] = {cell % n, (cell / n) % n, cell / (n * n)};
      uint32_t v[4] = {at(c[0], c[1], c[2]), 0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        ++c[order[k]];
        v[k + 1] = at(c[0], c[1], c[2]);
      }
      const glm::dvec3 a = mesh.positions[v[0]];
      if (glm::dot(mesh.positions[v[1]] - a,
                   glm::cross(mesh.positions[v[2]] - a, mesh.positions[v[3]] - a)) < 0) {
        std::swap(v[2], v[3]);
      }
      mesh.indices.insert(mesh.indices.end(),
                          {v[0], v[2], v[1], v[0], v[1], v[3], v[0], v[3], v[2], v[1], v[2], v[3]});
    }
  }
  return mesh;
}

TEST(RepairShells, ACubeWrittenAsTetrahedraBecomesItsSurface) {
  const Mesh tetrahedra = tetrahedra_cube(4);
  ASSERT_EQ(tetrahedra.face_count(), 4u * 384u);
  const RepairResult r = geom::repair(tetrahedra);
  expect_valid(r);
  expect_shape_kept(r);
  EXPECT_EQ(r.mesh.face_count(), 6u * 4u * 4u * 2u);  // the cube's surface grid, no more
  EXPECT_EQ(r.report.component_count, 1u);
  EXPECT_NEAR(r.report.signed_volume, 64.0, 1e-9);
  EXPECT_EQ(step_count(r, "remove_internal_faces"), 4 * 384 - 192);
}

TEST(RepairWrap, AnOpenSheetIsWrappedIntoAValidBlockerNearIt) {
  const Mesh sheet = make_grid(8);
  const RepairResult plain = geom::repair(sheet);
  EXPECT_FALSE(plain.valid_blocker);
  EXPECT_FALSE(plain.wrapped);
  const RepairResult wrapped = geom::repair(sheet, {.wrap = geom::RepairOptions::Wrap{}});
  EXPECT_TRUE(wrapped.wrapped);
  expect_valid(wrapped);
  EXPECT_GT(step_count(wrapped, "alpha_wrap"), 0);
  // Within the offset (0.2% of the diagonal) and the error bound of it.
  EXPECT_LE(wrapped.fidelity.hausdorff, geom::kWrapOffset * 1.5);
  const RepairResult in_float =
      geom::repair(sheet, {.float_positions = true, .wrap = geom::RepairOptions::Wrap{}});
  EXPECT_TRUE(in_float.wrapped);
  EXPECT_TRUE(float_exact(in_float.mesh));
  expect_valid(in_float);
}

TEST(RepairWrap, AValidResultIsNotWrapped) {
  Mesh mesh = make_cube();
  flip_face(mesh, 3);
  const RepairResult r = geom::repair(mesh, {.wrap = geom::RepairOptions::Wrap{}});
  expect_valid(r);
  expect_shape_kept(r);
  EXPECT_FALSE(r.wrapped);
  EXPECT_EQ(step_count(r, "alpha_wrap"), -1);
}

}  // namespace
