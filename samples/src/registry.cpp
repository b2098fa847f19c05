// SPDX-License-Identifier: GPL-3.0-or-later
// The one table of sample scenes.
#include <string>

#include "samples/scenes.hpp"

namespace samples {
namespace {

template <class Params, geom::Scene (*kMake)(const Params&)>
geom::Scene make(std::optional<geom::LightKind> light) {
  Params params;
  if (light) params.light = *light;
  return kMake(params);
}

}  // namespace

std::span<const SceneEntry> scenes() {
  static const SceneEntry kScenes[] = {
      {"cubes", "~12K triangles: a lattice of rotated cubes over a floor (Chan-Durand)",
       make<CubesParams, make_cubes>},
      {"cage", "~12K triangles: a bumpy body in a cage of bars, huge shadow overdraw (Chan-Durand)",
       make<CageParams, make_cage>},
      {"tree", "~40K triangles: a tree of thin branching frusta (Chan-Durand)",
       make<TreeParams, make_tree>},
      {"corridor", "~96K triangles: trusses over a floor and walls (Lloyd et al.)",
       make<CorridorParams, make_corridor>},
      {"robots", "a room with a crowd of robots and a low light (Lloyd et al.)",
       make<RobotsParams, make_robots>},
      {"knot", "~16K triangles: a torus-knot tube and spheres", make<KnotParams, make_knot>},
      {"figures", "~11K triangles: 56 small figures on a floor under a low light, long shadows",
       make<FiguresParams, make_figures>},
      {"lattice", "~4K triangles: layers of thin bars over a floor, boxes and spheres",
       make<LatticeParams, make_lattice>},
  };
  return kScenes;
}

std::span<const SceneEntry> translucent_scenes() {
  static const SceneEntry kScenes[] = {
      {"foliage",
       "semi-transparent sheets (BLEND) and leaf cut-outs (MASK, alpha texture) over a floor",
       make<FoliageParams, make_foliage>},
  };
  return kScenes;
}

const SceneEntry* find_scene(const std::string& name) {
  for (std::span<const SceneEntry> table : {scenes(), translucent_scenes()}) {
    for (const SceneEntry& entry : table) {
      if (name == entry.name) return &entry;
    }
  }
  return nullptr;
}

}  // namespace samples
