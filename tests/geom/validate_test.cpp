// SPDX-License-Identifier: GPL-3.0-or-later
// Exact tiny cases: every report field of every hand-built mesh, worked out by hand.
#include "geom/validate.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "cgal/self_intersections.hpp"
#include "test_meshes.hpp"

namespace geom {
namespace {

using test::make_cube;

struct Expected {
  size_t vertices = 0;
  size_t faces = 0;
  size_t merged = 0;
  size_t degenerate = 0;
  size_t duplicate = 0;
  size_t boundary_edges = 0;
  size_t boundary_loops = 0;
  size_t nonmanifold_edges = 0;
  size_t nonmanifold_vertices = 0;
  bool consistent = true;
  std::optional<bool> outward;
  size_t components = 1;
  size_t self_pairs = 0;
  bool valid = false;
  std::vector<Problem> problems;
  std::optional<double> volume;
};

void expect_report(const ValidationReport& r, const Expected& e) {
  EXPECT_EQ(r.vertex_count, e.vertices);
  EXPECT_EQ(r.face_count, e.faces);
  EXPECT_EQ(r.merged_vertex_count, e.merged);
  EXPECT_EQ(r.degenerate_face_count, e.degenerate);
  EXPECT_EQ(r.duplicate_face_count, e.duplicate);
  EXPECT_EQ(r.boundary_edge_count, e.boundary_edges);
  EXPECT_EQ(r.boundary_loop_count, e.boundary_loops);
  EXPECT_EQ(r.nonmanifold_edge_count, e.nonmanifold_edges);
  EXPECT_EQ(r.nonmanifold_vertex_count, e.nonmanifold_vertices);
  EXPECT_EQ(r.orientation_consistent, e.consistent);
  EXPECT_EQ(r.outward, e.outward);
  EXPECT_EQ(r.component_count, e.components);
  ASSERT_TRUE(r.self_intersecting_pair_count.has_value());
  EXPECT_EQ(*r.self_intersecting_pair_count, e.self_pairs);
  EXPECT_EQ(r.valid_blocker, e.valid);
  std::vector<Problem> kinds;
  for (const ProblemReport& p : r.problems) {
    kinds.push_back(p.kind);
    EXPECT_GT(p.count, 0u) << problem_name(p.kind);
    EXPECT_LE(p.samples.size(), std::min<size_t>(p.count, ValidateOptions{}.max_samples));
    EXPECT_FALSE(p.samples.empty()) << problem_name(p.kind);
  }
  EXPECT_EQ(kinds, e.problems);
  if (e.volume) {
    EXPECT_NEAR(r.signed_volume, *e.volume, 1e-12);
  }
}

const ProblemReport* find_problem(const ValidationReport& r, Problem kind) {
  for (const ProblemReport& p : r.problems) {
    if (p.kind == kind) return &p;
  }
  return nullptr;
}

TEST(Validate, ClosedCubeIsValidBlocker) {
  const ValidationReport r = validate(make_cube());
  expect_report(r, {.vertices = 8, .faces = 12, .outward = true, .valid = true, .volume = 1.0});
  EXPECT_EQ(r.name, "cube");
  EXPECT_TRUE(r.closed());
}

TEST(Validate, TetrahedronIsValidBlocker) {
  expect_report(validate(test::make_tetrahedron()),
                {.vertices = 4, .faces = 4, .outward = true, .valid = true, .volume = 1.0 / 6});
}

TEST(Validate, CubeWithMissingFaceHasOneBoundaryLoop) {
  const ValidationReport r = validate(test::make_cube_missing_face());
  // Volume against the bounds centre: the cube's 1 minus the missing top's 1/6.
  expect_report(r, {.vertices = 8,
                    .faces = 10,
                    .boundary_edges = 4,
                    .boundary_loops = 1,
                    .problems = {Problem::kBoundaryEdges},
                    .volume = 5.0 / 6});
  EXPECT_FALSE(r.closed());
  const ProblemReport* boundary = find_problem(r, Problem::kBoundaryEdges);
  ASSERT_NE(boundary, nullptr);
  EXPECT_EQ(boundary->samples.size(), 4u);
  for (const Sample& s : boundary->samples) {
    ASSERT_TRUE(s.position2.has_value());
    EXPECT_EQ(s.position.z, 1.0);
    EXPECT_EQ(s.position2->z, 1.0);
    EXPECT_EQ(glm::distance(s.position, *s.position2), 1.0);  // a side, not the diagonal
    EXPECT_GE(s.element, 4u);
  }
}

TEST(Validate, TwoCubesSharingAnEdgeAreNonManifold) {
  // One edge with four faces; its two end vertices each see two fans (one per cube).
  expect_report(validate(test::make_two_cubes_sharing_edge()),
                {.vertices = 16,
                 .faces = 24,
                 .merged = 2,
                 .nonmanifold_edges = 1,
                 .nonmanifold_vertices = 2,
                 .problems = {Problem::kNonmanifoldEdges, Problem::kNonmanifoldVertices},
                 .volume = 2.0});
}

TEST(Validate, TwoConesTouchingAtApexHaveNonManifoldVertex) {
  const ValidationReport r = validate(test::make_two_cones_touching(6));
  const double cone_volume = (3.0 * std::sqrt(3.0) / 2.0) / 3.0;  // hexagon base, height 1
  expect_report(r, {.vertices = 16,
                    .faces = 24,
                    .merged = 1,
                    .nonmanifold_vertices = 1,
                    .outward = true,
                    .components = 2,
                    .problems = {Problem::kNonmanifoldVertices},
                    .volume = 2 * cone_volume});
  const ProblemReport* vertex = find_problem(r, Problem::kNonmanifoldVertices);
  ASSERT_NE(vertex, nullptr);
  EXPECT_EQ(vertex->samples.at(0).position, glm::dvec3(0.0));
}

TEST(Validate, TwoConesWithoutWeldTouchButDoNotShareTheApex) {
  // Analysed as stored: two separate apexes, and the 6 x 6 side faces meeting there
  // intersect at a point that is not a shared vertex.
  const ValidationReport r = validate(test::make_two_cones_touching(6), {.weld = false});
  expect_report(r, {.vertices = 16,
                    .faces = 24,
                    .outward = true,
                    .components = 2,
                    .self_pairs = 36,
                    .problems = {Problem::kSelfIntersections}});
}

TEST(Validate, OneFlippedFaceIsInconsistent) {
  const ValidationReport r = validate(test::make_cube_one_flipped_face());
  expect_report(r, {.vertices = 8,
                    .faces = 12,
                    .consistent = false,
                    .problems = {Problem::kInconsistentOrientation},
                    .volume = 1.0 - 2.0 / 12});
  EXPECT_EQ(find_problem(r, Problem::kInconsistentOrientation)->count, 3u);
}

TEST(Validate, InsideOutCubeIsInward) {
  const ValidationReport r = validate(test::make_inside_out_cube());
  expect_report(r, {.vertices = 8,
                    .faces = 12,
                    .outward = false,
                    .problems = {Problem::kInwardOrientation},
                    .volume = -1.0});
  EXPECT_TRUE(r.closed());
  EXPECT_FALSE(is_closed_manifold(test::make_inside_out_cube()));
}

// Shells judged by their nesting, not by the total volume.
Mesh shells(const std::vector<std::pair<double, bool>>& nested_boxes) {
  Mesh mesh;
  for (const auto& [scale, flipped] : nested_boxes) {
    Mesh box = test::transformed(flipped ? test::make_inside_out_cube() : make_cube(), scale,
                                 glm::dvec3(-scale / 2));
    append_mesh(mesh, box);
  }
  return mesh;
}

TEST(Validate, FlippedBoxBesideALargerOutwardOneIsInward) {
  Mesh mesh = make_cube();
  append_mesh(mesh, test::transformed(test::make_inside_out_cube(), 0.5, glm::dvec3(3, 0, 0)));
  const ValidationReport r = validate(mesh);
  EXPECT_GT(r.signed_volume, 0.0);  // the total alone would call it outward
  EXPECT_EQ(r.outward, false);
  EXPECT_EQ(r.misoriented_shell_count, 1u);
  EXPECT_FALSE(r.valid_blocker);
  const ProblemReport* inward = find_problem(r, Problem::kInwardOrientation);
  ASSERT_NE(inward, nullptr);
  EXPECT_EQ(inward->count, 1u);
  ASSERT_EQ(inward->samples.size(), 1u);
  EXPECT_GT(inward->samples[0].position.x, 2.9);  // on the flipped box
  EXPECT_NE(shadow_meaning(r).find("1 shell oriented against its nesting"), std::string::npos);
}

TEST(Validate, CavityMustFaceInwardAndAnIslandInItOutward) {
  // outer box, cavity, island in the cavity: outward, inward, outward is valid.
  EXPECT_TRUE(validate(shells({{4.0, false}, {2.0, true}, {1.0, false}})).valid_blocker);
  EXPECT_TRUE(validate(shells({{4.0, false}, {2.0, true}})).valid_blocker);
  // A cavity facing out: winding number 2 inside it.
  const ValidationReport cavity_out = validate(shells({{4.0, false}, {2.0, false}}));
  EXPECT_EQ(cavity_out.outward, false);
  EXPECT_EQ(cavity_out.misoriented_shell_count, 1u);
  // Everything reversed: every shell breaks its nesting.
  const ValidationReport reversed = validate(shells({{4.0, true}, {2.0, false}, {1.0, true}}));
  EXPECT_EQ(reversed.misoriented_shell_count, 3u);
  EXPECT_FALSE(reversed.valid_blocker);
}

TEST(Validate, ManySmallShellsAreEachJudged) {
  Mesh mesh;
  for (int i = 0; i < 400; ++i) {
    const glm::dvec3 at(2.0 * (i % 20), 2.0 * (i / 20), 0.0);
    append_mesh(
        mesh, test::transformed(i % 7 == 3 ? test::make_inside_out_cube() : make_cube(), 1.0, at));
  }
  const ValidationReport r = validate(mesh, {.self_intersections = false});
  EXPECT_EQ(r.component_count, 400u);
  EXPECT_EQ(r.misoriented_shell_count, 57u);  // i % 7 == 3 for 57 of 0..399
}

TEST(Validate, TwoIntersectingTrianglesAreOnePair) {
  const ValidationReport r = validate(test::make_two_intersecting_triangles());
  expect_report(r, {.vertices = 6,
                    .faces = 2,
                    .boundary_edges = 6,
                    .boundary_loops = 2,
                    .components = 2,
                    .self_pairs = 1,
                    .problems = {Problem::kBoundaryEdges, Problem::kSelfIntersections}});
  const Sample& s = find_problem(r, Problem::kSelfIntersections)->samples.at(0);
  EXPECT_EQ(s.element, 0u);
  ASSERT_TRUE(s.position2.has_value());
  EXPECT_EQ(s.position2->z, -1.0 / 3);  // centroid of face 1
}

TEST(Validate, ZeroAreaFaceIsDegenerateAndIgnored) {
  // Collinear corners: the face is left out of the edges, so the cube stays closed.
  const ValidationReport r = validate(test::make_cube_with_zero_area_face());
  expect_report(r, {.vertices = 9,
                    .faces = 13,
                    .degenerate = 1,
                    .outward = true,
                    .problems = {Problem::kDegenerateFaces},
                    .volume = 1.0});
  const Sample& s = find_problem(r, Problem::kDegenerateFaces)->samples.at(0);
  EXPECT_EQ(s.element, 12u);
  EXPECT_EQ(s.position, glm::dvec3(0.5, 0.0, 0.0));  // centroid
}

TEST(Validate, BadCasesTriangleUsingSameVertexTwice) {
  expect_report(validate(test::make_cube_with_repeated_index_face()),
                {.vertices = 8,
                 .faces = 13,
                 .degenerate = 1,
                 .outward = true,
                 .problems = {Problem::kDegenerateFaces},
                 .volume = 1.0});
}

TEST(Validate, BadCasesIndexOutOfRangeIsDegenerate) {
  Mesh mesh = make_cube();
  mesh.indices.insert(mesh.indices.end(), {0, 1, 99});
  for (bool weld : {true, false}) {
    SCOPED_TRACE(weld);
    expect_report(validate(mesh, {.weld = weld}), {.vertices = 8,
                                                   .faces = 13,
                                                   .degenerate = 1,
                                                   .outward = true,
                                                   .problems = {Problem::kDegenerateFaces}});
  }
}

TEST(Validate, DuplicateFaceMakesItsEdgesNonManifold) {
  // Duplicates count toward edge use: each of face 0's edges gets a third face, and each of
  // its corners three fans; the copy and face 0 overlap entirely (one intersecting pair).
  expect_report(validate(test::make_cube_with_duplicate_face()),
                {.vertices = 8,
                 .faces = 13,
                 .duplicate = 1,
                 .nonmanifold_edges = 3,
                 .nonmanifold_vertices = 3,
                 .self_pairs = 1,
                 .problems = {Problem::kDuplicateFaces, Problem::kNonmanifoldEdges,
                              Problem::kNonmanifoldVertices, Problem::kSelfIntersections},
                 .volume = 1.0 + 1.0 / 12});
}

TEST(Validate, TriangleAndReversedTwinIsClosedWithZeroVolume) {
  const ValidationReport r = validate(test::make_triangle_and_reversed_twin());
  expect_report(r, {.vertices = 3,
                    .faces = 2,
                    .duplicate = 1,
                    .outward = false,
                    .self_pairs = 1,
                    .problems = {Problem::kDuplicateFaces, Problem::kInwardOrientation,
                                 Problem::kSelfIntersections}});
  EXPECT_EQ(r.signed_volume, 0.0);  // exactly: the two terms cancel
  EXPECT_TRUE(r.closed());
}

TEST(Validate, FlatGridSheetIsOpen) {
  expect_report(validate(test::make_grid_sheet(3)), {.vertices = 16,
                                                     .faces = 18,
                                                     .boundary_edges = 12,
                                                     .boundary_loops = 1,
                                                     .problems = {Problem::kBoundaryEdges},
                                                     .volume = 0.0});
}

TEST(Validate, TorusIsValidBlocker) {
  const ValidationReport r = validate(test::make_torus(40, 20));
  expect_report(r, {.vertices = 800, .faces = 1600, .outward = true, .valid = true});
  const double exact = 2 * std::numbers::pi * std::numbers::pi * 1.0 * 0.3 * 0.3;
  EXPECT_NEAR(r.signed_volume, exact, 0.05 * exact);  // inscribed polyhedron: a bit less
}

TEST(Validate, EmptyMeshReportsEmpty) {
  const ValidationReport r = validate(Mesh{});
  EXPECT_EQ(r.face_count, 0u);
  EXPECT_FALSE(r.valid_blocker);
  EXPECT_FALSE(r.closed());
  EXPECT_FALSE(r.outward.has_value());
  EXPECT_EQ(r.component_count, 0u);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].kind, Problem::kEmpty);
}

TEST(Validate, BadCasesHugeCoordinates) {
  // Volume terms of 1e450 overflow a naive sum; the sign must survive, with no NaN.
  const ValidationReport huge = validate(test::transformed(make_cube(), 1e150, {}));
  EXPECT_TRUE(huge.valid_blocker);
  EXPECT_EQ(huge.outward, true);
  EXPECT_GT(huge.signed_volume, 0.0);
  EXPECT_FALSE(std::isnan(huge.signed_volume));
  const ValidationReport big = validate(test::transformed(make_cube(), 1e100, {-1e100, 0, 0}));
  EXPECT_TRUE(big.valid_blocker);
  EXPECT_NEAR(big.signed_volume / 1e300, 1.0, 1e-12);
  // A unit cube far from the origin: the centre offset keeps the volume exact.
  const ValidationReport far = validate(test::transformed(make_cube(), 1.0, {1e15, -1e15, 3e14}));
  EXPECT_TRUE(far.valid_blocker);
  EXPECT_EQ(far.signed_volume, 1.0);
  // Tiny coordinates: products underflow, so collinearity goes to exact arithmetic.
  const ValidationReport tiny = validate(test::transformed(make_cube(), 1e-160, {}));
  EXPECT_EQ(tiny.degenerate_face_count, 0u);
  EXPECT_TRUE(tiny.valid_blocker);
}

TEST(Validate, NonFiniteCornerIsDegenerate) {
  Mesh mesh = test::make_cube_with_zero_area_face();
  mesh.positions[8] = {std::nan(""), 0.0, 0.0};
  const ValidationReport r = validate(mesh);
  EXPECT_EQ(r.degenerate_face_count, 1u);
  EXPECT_TRUE(r.closed());
}

TEST(Validate, OptionsSkipSelfIntersectionsAndLimitSamples) {
  const ValidationReport r =
      validate(test::make_grid_sheet(4), {.self_intersections = false, .max_samples = 2});
  EXPECT_FALSE(r.self_intersecting_pair_count.has_value());
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].count, 16u);
  EXPECT_EQ(r.problems[0].samples.size(), 2u);
  const ValidationReport none = validate(make_cube(), {.self_intersections = false});
  EXPECT_TRUE(none.valid_blocker);  // unchecked self-intersections do not fail the verdict
}

TEST(Validate, NoWeldSeesSplitVerticesAsBoundary) {
  // A cube stored as 12 separate triangles (as STL does): closed only after the weld.
  const Mesh cube = make_cube();
  Mesh soup;
  for (uint32_t v : cube.indices) {
    soup.indices.push_back(static_cast<uint32_t>(soup.positions.size()));
    soup.positions.push_back(cube.positions[v]);
  }
  const ValidationReport welded = validate(soup);
  EXPECT_EQ(welded.merged_vertex_count, 36u - 8u);
  EXPECT_TRUE(welded.valid_blocker);
  const ValidationReport raw = validate(soup, {.weld = false});
  EXPECT_EQ(raw.merged_vertex_count, 0u);
  EXPECT_EQ(raw.boundary_edge_count, 36u);
  EXPECT_EQ(raw.boundary_loop_count, 12u);
  EXPECT_EQ(raw.component_count, 12u);
  EXPECT_FALSE(raw.valid_blocker);
}

TEST(Validate, FaceOrderDoesNotChangeTheCounts) {
  // Reversing the face order changes which copy is "the earlier one", not the counts.
  Mesh mesh = test::make_two_cubes_sharing_edge();
  mesh.indices.insert(mesh.indices.end(), {0, 2, 3, 0, 2, 3});  // two copies of face 0
  Mesh reversed = mesh;
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const size_t g = mesh.face_count() - 1 - f;
    for (int k = 0; k < 3; ++k) reversed.indices[3 * f + k] = mesh.indices[3 * g + k];
  }
  const ValidationReport a = validate(mesh), b = validate(reversed);
  EXPECT_EQ(a.duplicate_face_count, 2u);
  EXPECT_EQ(b.duplicate_face_count, 2u);
  EXPECT_EQ(a.nonmanifold_edge_count, b.nonmanifold_edge_count);
  EXPECT_EQ(a.nonmanifold_vertex_count, b.nonmanifold_vertex_count);
  EXPECT_EQ(a.self_intersecting_pair_count, b.self_intersecting_pair_count);
  EXPECT_EQ(*a.self_intersecting_pair_count, 3u);  // three mutually overlapping copies
}

TEST(Validate, ParallelAndSequentialSelfIntersectionCountsAgree) {
  // Two interpenetrating tori: many crossing pairs, spread over the parallel split.
  Mesh mesh = test::make_torus(60, 30);
  const Mesh second = test::transformed(test::make_torus(60, 30), 1.0, {0.7, 0.1, 0.05});
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), second.positions.begin(), second.positions.end());
  for (uint32_t v : second.indices) mesh.indices.push_back(base + v);
  const std::vector<uint8_t> skip(mesh.face_count(), 0);
  const detail::SelfIntersections parallel =
      detail::count_self_intersections(mesh.positions, mesh.indices, skip, 5, true);
  const detail::SelfIntersections sequential =
      detail::count_self_intersections(mesh.positions, mesh.indices, skip, 5, false);
  EXPECT_GT(sequential.pair_count, 100u);
  EXPECT_EQ(parallel.pair_count, sequential.pair_count);
  EXPECT_EQ(parallel.samples, sequential.samples);
  EXPECT_EQ(validate(mesh).self_intersecting_pair_count, sequential.pair_count);
}

TEST(Validate, IsClosedManifold) {
  EXPECT_TRUE(is_closed_manifold(make_cube()));
  EXPECT_TRUE(is_closed_manifold(test::make_tetrahedron()));
  EXPECT_FALSE(is_closed_manifold(test::make_cube_missing_face()));
  EXPECT_FALSE(is_closed_manifold(test::make_two_cones_touching()));
  EXPECT_FALSE(is_closed_manifold(test::make_cube_one_flipped_face()));
  EXPECT_FALSE(is_closed_manifold(test::make_cube_with_zero_area_face()));
  EXPECT_FALSE(is_closed_manifold(Mesh{}));
}

TEST(Validate, ProblemNamesAreTheJsonKinds) {
  EXPECT_STREQ(problem_name(Problem::kDegenerateFaces), "degenerate_faces");
  EXPECT_STREQ(problem_name(Problem::kDuplicateFaces), "duplicate_faces");
  EXPECT_STREQ(problem_name(Problem::kBoundaryEdges), "boundary_edges");
  EXPECT_STREQ(problem_name(Problem::kNonmanifoldEdges), "nonmanifold_edges");
  EXPECT_STREQ(problem_name(Problem::kNonmanifoldVertices), "nonmanifold_vertices");
  EXPECT_STREQ(problem_name(Problem::kInconsistentOrientation), "inconsistent_orientation");
  EXPECT_STREQ(problem_name(Problem::kInwardOrientation), "inward_orientation");
  EXPECT_STREQ(problem_name(Problem::kSelfIntersections), "self_intersections");
  EXPECT_STREQ(problem_name(Problem::kEmpty), "empty");
}

TEST(Validate, ShadowMeaningNamesTheReason) {
  EXPECT_EQ(shadow_meaning(validate(make_cube())), "valid blocker: safe for z-fail shadow volumes");
  const std::string open = shadow_meaning(validate(test::make_cube_missing_face()));
  EXPECT_NE(open.find("not a blocker (1 boundary loop)"), std::string::npos) << open;
  EXPECT_NE(open.find("leak"), std::string::npos) << open;
  EXPECT_NE(open.find("triangle-soup"), std::string::npos) << open;
  const std::string inward = shadow_meaning(validate(test::make_inside_out_cube()));
  EXPECT_NE(inward.find("inward"), std::string::npos) << inward;
  const std::string empty = shadow_meaning(validate(Mesh{}));
  EXPECT_NE(empty.find("no faces"), std::string::npos) << empty;
}

}  // namespace
}  // namespace geom
