// SPDX-License-Identifier: GPL-3.0-or-later
// The casters of CC shadow volumes: k-d leaves of the blockers, and their silhouettes.
#include "cc/casters.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "geom/loop_caps.hpp"

namespace shadow::cc {
namespace {

std::vector<uint32_t> sorted_unique(std::vector<uint32_t> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

// The corners of a leaf's lit faces, as local vertex ids.
std::vector<uint32_t> lit_face_vertices(const SubObject& so, const Silhouette& s) {
  std::vector<uint32_t> out;
  for (size_t f = 0; f < s.light_facing.size(); ++f) {
    if (s.light_facing[f])
      out.insert(out.end(), &so.mesh.indices[3 * f], &so.mesh.indices[3 * f + 3]);
  }
  return out;
}

// Silhouette::loop_cap. The loops run against the silhouette edges (which follow the unlit
// side), as the lit faces do, and are ear-clipped in the light's image: the plane across the
// direction from the light to the silhouette vertices' centre, onto which they are projected from
// the light (a directional light: along its rays). An end plane is the image of that plane
// under a projection from the light, which keeps every ear an ear.
std::vector<uint32_t> loop_cap(const geom::Mesh& mesh, const Silhouette& s,
                               const glm::dvec4& light_world) {
  if (s.lit_faces < 2) return {};
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  edges.reserve(s.edges.size());
  for (const geom::SilhouetteEdge& e : s.edges) edges.emplace_back(e.v1, e.v0);
  const auto loops = geom::closed_walks(edges);
  if (!loops) return {};
  const bool directional = light_world.w == 0.0;
  const glm::dvec3 light = directional ? glm::dvec3(0.0) : glm::dvec3(light_world) / light_world.w;
  glm::dvec3 axis = -glm::dvec3(light_world);
  if (!directional) {
    glm::dvec3 centre(0.0);
    for (const geom::SilhouetteEdge& e : s.edges) centre += mesh.positions[e.v0];
    axis = centre / static_cast<double>(s.edges.size()) - light;
  }
  if (glm::length(axis) == 0.0) return {};
  axis = glm::normalize(axis);
  const glm::dvec3 helper = std::abs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(axis, helper));
  const glm::dvec3 e2 = glm::cross(axis, e1);
  std::vector<glm::dvec2> image(mesh.positions.size());
  for (const geom::SilhouetteEdge& e : s.edges) {
    const glm::dvec3 q = mesh.positions[e.v0] - light;
    const double w = directional ? 1.0 : glm::dot(axis, q);
    if (!(w > 1e-9 * glm::length(q))) return {};  // beside or behind the light
    image[e.v0] = glm::dvec2(glm::dot(e1, q), glm::dot(e2, q)) / w;
  }
  std::vector<uint32_t> cap;
  for (const std::vector<uint32_t>& loop : *loops) {
    geom::ear_clip(loop, image, cap);
    if (cap.size() / 3 >= s.lit_faces) return {};
  }
  return cap;
}

}  // namespace

Casters make_casters(const GpuScene& scene, const geom::KdSplitOptions& options) {
  Casters out;
  out.splits.resize(scene.blockers.size());
  tbb::parallel_for(size_t{0}, scene.blockers.size(), [&](size_t b) {
    const GpuScene::Blocker& blocker = scene.blockers[b];
    out.splits[b] = blocker.split && scene.kd == options
                        ? *blocker.split
                        : geom::kd_split(blocker.mesh, blocker.adjacency, options);
  });
  for (uint32_t b = 0; b < scene.blockers.size(); ++b) {
    out.first_caster.push_back(static_cast<uint32_t>(out.sub_objects.size()));
    for (uint32_t s = 0; s < out.splits[b].sub_objects.size(); ++s) {
      out.sub_objects.push_back({.blocker = b, .sub_object = s});
    }
  }
  tbb::parallel_for(size_t{0}, out.sub_objects.size(), [&](size_t i) {
    SubObject& so = out.sub_objects[i];
    const geom::Mesh& mesh = scene.blockers[so.blocker].mesh;
    const geom::KdSplit& split = out.splits[so.blocker];
    const geom::SubObject& leaf = split.sub_objects[so.sub_object];
    const auto faces =
        std::span(split.triangle_order).subspan(leaf.first_triangle, leaf.triangle_count);
    for (uint32_t f : faces) {
      for (int k = 0; k < 3; ++k) so.global_vertices.push_back(mesh.indices[3 * f + k]);
    }
    std::sort(so.global_vertices.begin(), so.global_vertices.end());
    so.global_vertices.erase(std::unique(so.global_vertices.begin(), so.global_vertices.end()),
                             so.global_vertices.end());
    for (uint32_t v : so.global_vertices) {
      so.mesh.positions.push_back(mesh.positions[v]);
      so.bounds.extend(mesh.positions[v]);
    }
    for (uint32_t f : faces) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = mesh.indices[3 * f + k];
        so.mesh.indices.push_back(static_cast<uint32_t>(
            std::lower_bound(so.global_vertices.begin(), so.global_vertices.end(), v) -
            so.global_vertices.begin()));
      }
    }
  });
  // Per blocker, the leaves holding each vertex.
  out.vertex_leaves.resize(scene.blockers.size());
  tbb::parallel_for(size_t{0}, scene.blockers.size(), [&](size_t b) {
    VertexLeaves& vl = out.vertex_leaves[b];
    const uint32_t first = out.first_caster[b];
    const uint32_t count = static_cast<uint32_t>(out.splits[b].sub_objects.size());
    vl.offsets.assign(scene.blockers[b].mesh.positions.size() + 1, 0);
    for (uint32_t c = first; c < first + count; ++c) {
      for (uint32_t v : out.sub_objects[c].global_vertices) ++vl.offsets[v + 1];
    }
    for (size_t v = 1; v < vl.offsets.size(); ++v) vl.offsets[v] += vl.offsets[v - 1];
    vl.leaves.resize(vl.offsets.back());
    std::vector<uint32_t> next(vl.offsets.begin(), vl.offsets.end() - 1);
    for (uint32_t c = first; c < first + count; ++c) {
      for (uint32_t v : out.sub_objects[c].global_vertices) vl.leaves[next[v]++] = c;
    }
  });
  return out;
}

Silhouette find_caster_silhouette(const Casters& casters, uint32_t caster,
                                  const geom::EdgeAdjacency& adjacency,
                                  std::span<const uint8_t> light_facing, glm::dvec4 light_world) {
  const SubObject& so = casters.sub_objects[caster];
  const geom::KdSplit& split = casters.splits[so.blocker];
  const geom::SilhouetteEdges global =
      geom::find_sub_object_silhouette(adjacency, split, so.sub_object, light_facing);
  const geom::SubObject& leaf = split.sub_objects[so.sub_object];
  const auto shared = std::span(split.shared_edges).subspan(leaf.first_shared, leaf.shared_count);
  auto local = [&](uint32_t v) {
    return static_cast<uint32_t>(
        std::lower_bound(so.global_vertices.begin(), so.global_vertices.end(), v) -
        so.global_vertices.begin());
  };
  Silhouette out;
  out.light_facing = global.light_facing;
  for (uint8_t lit : out.light_facing) out.lit_faces += lit != 0;
  for (const geom::SilhouetteEdge& e : global.edges) {
    out.edges.push_back({e.edge, local(e.v0), local(e.v1)});
    uint32_t neighbour = kNoShared;
    // Shared lists are in increasing edge id, like the silhouette.
    auto it = std::lower_bound(shared.begin(), shared.end(), e.edge,
                               [](const geom::SharedEdge& s, uint32_t id) { return s.edge < id; });
    if (it != shared.end() && it->edge == e.edge) {
      const geom::Edge& edge = adjacency.edges[e.edge];
      const uint32_t other_face =
          split.triangle_sub_object[edge.face0] == it->other ? edge.face0 : edge.face1;
      if (light_facing[other_face]) neighbour = casters.first_caster[so.blocker] + it->other;
    }
    out.lit_neighbour.push_back(neighbour);
  }
  out.lit_vertices = sorted_unique(lit_face_vertices(so, out));
  out.loop_cap = loop_cap(so.mesh, out, light_world);
  out.loop_cap_vertices = sorted_unique(out.loop_cap);
  return out;
}

}  // namespace shadow::cc
