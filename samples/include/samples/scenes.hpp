// SPDX-License-Identifier: GPL-3.0-or-later
// The papers' test scenes, built procedurally: plain functions from parameters to a geom::Scene.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "geom/scene.hpp"

namespace samples {

// Every scene is Y-up with a floor whose top face is the plane y = 0. Every mesh is a valid
// blocker: closed, 2-manifold, outward (counter-clockwise seen from outside), no degenerate
// faces, and its connected components never touch or cross. Different meshes and instances
// may interpenetrate (a branch entering its parent, a truss crossing another); shadow volumes
// stay correct for overlapping closed blockers. Instance matrices are translation*rotation*
// scale. Each scene has one light of the kind the parameters ask for (point and spot lights
// sit at the scene's light position, spot and directional lights aim at its target; a spot's
// outer cone covers the floor area that matters) and these cameras, first one the default:
//   "overview"      the whole scene from outside,
//   "close"         a nearer view of the most intricate shadows,
//   "inside_shadow" an eye inside a shadow volume (the point-to-light segment is blocked),
//                   where z-pass counts go wrong and z-fail must not.
// The same parameters always give the same scene (a fixed pseudo-random sequence).

// ~12K triangles: a lattice of randomly rotated cubes floating over a floor (Chan-Durand
// 2004, Fig. 7 "Cubes").
struct CubesParams {
  int count_x = 10, count_y = 10, count_z = 10;  // cubes per axis (12 triangles each)
  double spacing = 1.0;                          // lattice pitch
  double cube_size = 0.5;                        // edge length; < spacing / sqrt(3): no overlap
  uint64_t seed = 1;
  geom::LightKind light = geom::LightKind::kPoint;
};
geom::Scene make_cubes(const CubesParams& params = {});

// ~12K triangles: a bumpy closed body (a displaced, stretched sphere) inside a cage of
// vertical bars and rings (Chan-Durand 2004, "Dragon Cage"): many overlapping volumes, the
// scene where shadow-volume fill explodes.
struct CageParams {
  int body_slices = 96, body_stacks = 48;  // 2 * slices * (stacks - 1) triangles
  double bump = 0.25;                      // relative radial displacement, < 0.5
  int bars = 64, bar_sides = 6;            // 4 * sides triangles per bar
  int rings = 3, ring_segments = 64, ring_sides = 6;
  double cage_radius = 1.9, cage_height = 3.4;
  geom::LightKind light = geom::LightKind::kPoint;
};
geom::Scene make_cage(const CageParams& params = {});

// ~40K triangles: a recursively branching tree of thin closed frusta (Chan-Durand 2004,
// "Tree"). Each branch is one instance of a shared frustum mesh, entering its parent's tip.
struct TreeParams {
  int depth = 6;  // levels below the trunk; (branching^(depth+1) - 1) / (branching - 1) branches
  int branching = 3;
  int sides = 9;  // 4 * sides triangles per branch
  double trunk_length = 2.0, trunk_radius = 0.16;
  uint64_t seed = 7;
  geom::LightKind light = geom::LightKind::kPoint;
};
geom::Scene make_tree(const TreeParams& params = {});

// ~96K triangles: a corridor (floor and two walls) under transverse and longitudinal
// trusses, with truss columns along the walls (Lloyd et al. 2004, "Corridor"). A truss is
// two box chords and box diagonals that sit beside the chords (front diagonals one way,
// back diagonals the other), so that no two bars of one truss touch.
struct CorridorParams {
  double length = 60.0, width = 8.0, height = 6.0;
  double truss_spacing = 0.5;  // between transverse trusses
  int transverse_panels = 24;  // diagonal panels across the width
  int longitudinal_trusses = 4;
  double column_spacing = 4.0;  // between wall columns, each side
  geom::LightKind light = geom::LightKind::kSpot;
};
geom::Scene make_corridor(const CorridorParams& params = {});

// A room (floor and four walls) with a crowd of robots (Lloyd et al. 2004, "Robot"): each
// robot one mesh of separate closed parts (legs, torso, arms, head, antenna) with gaps
// between them; a few poses, instanced with random turns.
struct RobotsParams {
  int rows = 6, columns = 8;
  double room_width = 24.0, room_depth = 18.0, wall_height = 4.0;
  double light_height = 2.6;  // low, as in the paper, so robots hide each other
  uint64_t seed = 3;
  geom::LightKind light = geom::LightKind::kPoint;
};
geom::Scene make_robots(const RobotsParams& params = {});

// ~16K triangles: a (p, q) torus-knot tube and spheres over a floor.
struct KnotParams {
  int p = 2, q = 3;
  int segments = 400, sides = 16;  // 2 * segments * sides tube triangles
  double tube_radius = 0.3;
  int spheres = 4, sphere_slices = 24, sphere_stacks = 16;
  geom::LightKind light = geom::LightKind::kSpot;
};
geom::Scene make_knot(const KnotParams& params = {});

// ~11K triangles: a crowd of 56 small figures (a tapered body and a head each, four shapes of
// 4 to 7 sides at random sizes and turns) standing on a floor under a low light that casts
// shadows several figures long. Many casters, each far smaller than the floor under them.
struct FiguresParams {
  int rows = 7, columns = 8;
  double spacing = 2.0;                       // between the figures' cells
  double min_height = 0.8, max_height = 1.6;  // figure heights
  double light_height = 3.0;
  uint64_t seed = 5;
  geom::LightKind light = geom::LightKind::kPoint;
};
geom::Scene make_figures(const FiguresParams& params = {});

// ~4K triangles: layers of thin bars (along X and Z in turn, crossing with gaps between the
// layers) held by posts, over a floor with a few boxes and spheres on it: long thin shadows
// crossing the receivers, the floor and the bars below.
struct LatticeParams {
  int layers = 4, bars_per_layer = 16;
  double pitch = 0.5;  // between the bars of a layer
  double bar_half_width = 0.03;
  double base_height = 2.0, layer_spacing = 0.4;
  int posts_per_side = 6;
  int receivers = 8;  // spheres and boxes in turn, on a ring under the lattice
  uint64_t seed = 11;
  geom::LightKind light = geom::LightKind::kPoint;
};
geom::Scene make_lattice(const LatticeParams& params = {});

// Semi-transparent casters for deep shadow maps (Lokovic and Veach 2000): BLEND sheets (one
// open quad each, of baseColorFactor alpha `sheet_alphas`, up to three) and two MASK panels
// of leaf cut-outs (a generated texture's alpha, cutoff 0.5, embedded as PNG) over the floor.
// Not one of scenes()'s: its sheets are open and let light through, so only rt and dsm see
// its shadows as glTF means them. Cameras "overview" and "close".
struct FoliageParams {
  std::vector<double> sheet_alphas = {0.3, 0.45, 0.6};
  int texture_size = 128;   // texels per side of the leaf texture
  int leaves_per_side = 2;  // leaves per side of it
  geom::LightKind light = geom::LightKind::kSpot;
};
geom::Scene make_foliage(const FoliageParams& params = {});

// One row of the scene table: the CLI's `shadowkit scene`, its help, tests and benchmarks
// iterate it. The factory uses the default parameters, with the light kind replaced when
// `light` is set.
struct SceneEntry {
  const char* name;
  const char* summary;
  std::function<geom::Scene(std::optional<geom::LightKind> light)> make;
};
std::span<const SceneEntry> scenes();

// The scenes with semi-transparent casters (foliage): a table apart, since scenes()'s every
// mesh is an opaque valid blocker that every method must shadow alike.
std::span<const SceneEntry> translucent_scenes();

// The entry named `name` in either table, or nullptr.
const SceneEntry* find_scene(const std::string& name);

}  // namespace samples
