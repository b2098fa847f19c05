// SPDX-License-Identifier: GPL-3.0-or-later
// k-d subdivision of one object's triangles into sub-objects (Lloyd et al. 2004 §3, §3.3).
// Built breadth-first, one level at a time: the nodes of a level are split in parallel and
// numbered in level order afterwards, so node and sub-object ids do not depend on thread
// timing. Triangles are represented by their centroids (float: a split plane only has to be
// consistent, not exact); every node splits its index range in place, so each leaf ends up
// as a contiguous range of triangle_order.
#include "geom/kd_split.hpp"

#include <algorithm>
#include <array>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

namespace geom {
namespace {

struct FloatBox {
  glm::vec3 min{3e38f};
  glm::vec3 max{-3e38f};
  void extend(const glm::vec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
  void extend(const FloatBox& b) {
    min = glm::min(min, b.min);
    max = glm::max(max, b.max);
  }
  bool empty() const { return min.x > max.x; }
  float half_area() const {
    if (empty()) return 0.0f;
    const glm::vec3 d = max - min;
    return d.x * d.y + d.y * d.z + d.z * d.x;
  }
};

struct Task {
  uint32_t node = 0;
  uint32_t begin = 0, end = 0;
  uint32_t depth = 0;
};

struct Decision {
  bool split = false;
  uint8_t axis = 0;
  float position = 0.0f;
  uint32_t mid = 0;
};

constexpr int kBins = 32;

// Median of the longest centroid axis: nth_element is linear and always balanced.
Decision split_median(const glm::vec3* centroid, uint32_t* order, const Task& t,
                      const FloatBox& cb) {
  const glm::vec3 extent = cb.max - cb.min;
  const int axis =
      extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  if (!(extent[axis] > 0.0f)) return {};  // all centroids coincide: cannot split
  const uint32_t mid = t.begin + (t.end - t.begin) / 2;
  std::nth_element(order + t.begin, order + mid, order + t.end,
                   [&](uint32_t a, uint32_t b) { return centroid[a][axis] < centroid[b][axis]; });
  return {true, uint8_t(axis), centroid[order[mid]][axis], mid};
}

// Binned SAH (Wald 2007) on centroid bins of all three axes; the leaf cost is not compared,
// since the caller decides leaves by size alone.
Decision split_sah(const glm::vec3* centroid, const FloatBox* tri_box, uint32_t* order,
                   const Task& t, const FloatBox& cb) {
  const glm::vec3 extent = cb.max - cb.min;
  std::array<std::array<FloatBox, kBins>, 3> boxes{};
  std::array<std::array<uint32_t, kBins>, 3> counts{};
  glm::vec3 scale;
  for (int a = 0; a < 3; ++a)
    scale[a] = extent[a] > 0.0f ? float(kBins) * 0.9999f / extent[a] : 0.0f;
  for (uint32_t i = t.begin; i < t.end; ++i) {
    const uint32_t tri = order[i];
    const glm::vec3 c = centroid[tri];
    for (int a = 0; a < 3; ++a) {
      const int b = std::min(kBins - 1, int((c[a] - cb.min[a]) * scale[a]));
      boxes[a][b].extend(tri_box[tri]);
      ++counts[a][b];
    }
  }
  float best_cost = 3e38f;
  int best_axis = -1, best_bin = 0;
  for (int a = 0; a < 3; ++a) {
    if (!(extent[a] > 0.0f)) continue;
    std::array<float, kBins> right_cost{};
    FloatBox acc;
    uint32_t n = 0;
    for (int b = kBins - 1; b > 0; --b) {
      acc.extend(boxes[a][b]);
      n += counts[a][b];
      right_cost[b] = acc.half_area() * float(n);
    }
    acc = FloatBox{};
    n = 0;
    for (int b = 0; b < kBins - 1; ++b) {
      acc.extend(boxes[a][b]);
      n += counts[a][b];
      const float cost = acc.half_area() * float(n) + right_cost[b + 1];
      if (n > 0 && n < t.end - t.begin && cost < best_cost) {
        best_cost = cost;
        best_axis = a;
        best_bin = b + 1;
      }
    }
  }
  if (best_axis < 0) return split_median(centroid, order, t, cb);
  const int a = best_axis;
  const float s = scale[a];
  const float lo = cb.min[a];
  uint32_t* mid = std::partition(order + t.begin, order + t.end, [&](uint32_t tri) {
    return std::min(kBins - 1, int((centroid[tri][a] - lo) * s)) < best_bin;
  });
  const float position = lo + float(best_bin) / s;
  return {true, uint8_t(a), position, uint32_t(mid - order)};
}

}  // namespace

KdSplit kd_split(const Mesh& mesh, const EdgeAdjacency& adjacency, const KdSplitOptions& options) {
  KdSplit out;
  const uint32_t face_count = uint32_t(mesh.face_count());
  const uint32_t* idx = mesh.indices.data();
  const glm::dvec3* p = mesh.positions.data();
  const bool sah = options.method == KdSplitMethod::kSah;
  const uint32_t max_leaf = std::max<uint32_t>(1, options.max_leaf_triangles);

  std::vector<glm::vec3> centroid(face_count);
  std::vector<FloatBox> tri_box(sah ? face_count : 0);
  out.triangle_order.resize(face_count);
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, face_count, 8192),
                    [&](const tbb::blocked_range<uint32_t>& r) {
                      for (uint32_t f = r.begin(); f != r.end(); ++f) {
                        const glm::dvec3& a = p[idx[3 * f]];
                        const glm::dvec3& b = p[idx[3 * f + 1]];
                        const glm::dvec3& c = p[idx[3 * f + 2]];
                        centroid[f] = glm::vec3((a + b + c) * (1.0 / 3.0));
                        if (sah) {
                          FloatBox box;
                          box.extend(glm::vec3(a));
                          box.extend(glm::vec3(b));
                          box.extend(glm::vec3(c));
                          tri_box[f] = box;
                        }
                        out.triangle_order[f] = f;
                      }
                    });

  uint32_t* order = out.triangle_order.data();
  out.nodes.push_back({});
  std::vector<Task> level{{0, 0, face_count, 0}};
  std::vector<Task> leaves;
  while (!level.empty()) {
    std::vector<Decision> decisions(level.size());
    tbb::parallel_for(size_t(0), level.size(), [&](size_t i) {
      const Task& t = level[i];
      if (t.end - t.begin <= max_leaf || t.depth >= options.max_depth) return;
      FloatBox cb;
      for (uint32_t k = t.begin; k < t.end; ++k) cb.extend(centroid[order[k]]);
      Decision d = sah ? split_sah(centroid.data(), tri_box.data(), order, t, cb)
                       : split_median(centroid.data(), order, t, cb);
      if (d.split && (d.mid == t.begin || d.mid == t.end))
        d = split_median(centroid.data(), order, t, cb);
      decisions[i] = d;
    });
    std::vector<Task> next;
    for (size_t i = 0; i < level.size(); ++i) {
      const Task& t = level[i];
      const Decision& d = decisions[i];
      if (!d.split) {
        leaves.push_back(t);
        continue;
      }
      const uint32_t left = uint32_t(out.nodes.size());
      out.nodes.push_back({});
      out.nodes.push_back({});
      KdNode& node = out.nodes[t.node];
      node.axis = d.axis;
      node.position = d.position;
      node.left = left;
      node.right = left + 1;
      next.push_back({left, t.begin, d.mid, t.depth + 1});
      next.push_back({left + 1, d.mid, t.end, t.depth + 1});
    }
    level = std::move(next);
  }

  // Sub-objects in triangle_order: leaf ranges sorted by start.
  std::sort(leaves.begin(), leaves.end(),
            [](const Task& a, const Task& b) { return a.begin < b.begin; });
  const uint32_t sub_count = uint32_t(leaves.size());
  out.sub_objects.resize(sub_count);
  out.triangle_sub_object.resize(face_count);
  tbb::parallel_for(uint32_t(0), sub_count, [&](uint32_t s) {
    const Task& t = leaves[s];
    SubObject& so = out.sub_objects[s];
    so.first_triangle = t.begin;
    so.triangle_count = t.end - t.begin;
    for (uint32_t k = t.begin; k < t.end; ++k) {
      const uint32_t f = order[k];
      out.triangle_sub_object[f] = s;
      for (int c = 0; c < 3; ++c) so.bounds.extend(p[idx[3 * f + c]]);
    }
    KdNode& node = out.nodes[t.node];
    node.axis = 3;
    node.left = s;
    node.bounds = so.bounds;
  });
  // Parents precede children in `nodes`, so a reverse sweep sees children first.
  for (size_t i = out.nodes.size(); i-- > 0;) {
    KdNode& node = out.nodes[i];
    if (node.leaf()) continue;
    node.bounds = out.nodes[node.left].bounds;
    const Bounds& r = out.nodes[node.right].bounds;
    if (!r.empty()) {
      node.bounds.extend(r.min);
      node.bounds.extend(r.max);
    }
  }

  // Per sub-object edge lists and shared edges: count, prefix, fill in edge order.
  const uint32_t* tso = out.triangle_sub_object.data();
  std::vector<uint32_t> edge_count(sub_count + 1, 0), shared_count(sub_count + 1, 0);
  for (const Edge& e : adjacency.edges) {
    const uint32_t s0 = tso[e.face0];
    ++edge_count[s0];
    if (e.face1 == kNoFace) continue;
    const uint32_t s1 = tso[e.face1];
    if (s1 != s0) {
      ++edge_count[s1];
      ++shared_count[s0];
      ++shared_count[s1];
    }
  }
  uint32_t edge_total = 0, shared_total = 0;
  for (uint32_t s = 0; s < sub_count; ++s) {
    SubObject& so = out.sub_objects[s];
    so.first_edge = edge_total;
    so.edge_count = edge_count[s];
    so.first_shared = shared_total;
    so.shared_count = shared_count[s];
    edge_count[s] = edge_total;  // now the fill cursor
    shared_count[s] = shared_total;
    edge_total += so.edge_count;
    shared_total += so.shared_count;
  }
  out.edges.resize(edge_total);
  out.shared_edges.resize(shared_total);
  for (uint32_t id = 0; id < adjacency.edges.size(); ++id) {
    const Edge& e = adjacency.edges[id];
    const uint32_t s0 = tso[e.face0];
    out.edges[edge_count[s0]++] = id;
    if (e.face1 == kNoFace) continue;
    const uint32_t s1 = tso[e.face1];
    if (s1 != s0) {
      out.edges[edge_count[s1]++] = id;
      out.shared_edges[shared_count[s0]++] = {id, s1};
      out.shared_edges[shared_count[s1]++] = {id, s0};
    }
  }
  return out;
}

Mesh reorder_triangles(const Mesh& mesh, std::span<const uint32_t> triangle_order) {
  Mesh out;
  out.name = mesh.name;
  out.positions = mesh.positions;
  out.indices.resize(triangle_order.size() * 3);
  for (size_t i = 0; i < triangle_order.size(); ++i)
    for (int c = 0; c < 3; ++c)
      out.indices[3 * i + c] = mesh.indices[3 * size_t(triangle_order[i]) + c];
  copy_surface_attributes(mesh, triangle_order, out);
  return out;
}

std::vector<uint32_t> inverse_permutation(std::span<const uint32_t> order) {
  std::vector<uint32_t> inverse(order.size());
  for (size_t i = 0; i < order.size(); ++i) inverse[order[i]] = uint32_t(i);
  return inverse;
}

SilhouetteEdges find_sub_object_silhouette(const EdgeAdjacency& adjacency, const KdSplit& split,
                                           uint32_t sub_object,
                                           std::span<const uint8_t> light_facing) {
  SilhouetteEdges out;
  out.open = true;
  const SubObject& so = split.sub_objects[sub_object];
  const uint32_t* tso = split.triangle_sub_object.data();
  append_silhouette_edges(
      adjacency, light_facing,
      std::span<const uint32_t>(split.edges.data() + so.first_edge, so.edge_count),
      [&](uint32_t f) { return tso[f] == sub_object; }, out.edges);
  out.faces.assign(split.triangle_order.begin() + so.first_triangle,
                   split.triangle_order.begin() + so.first_triangle + so.triangle_count);
  out.light_facing.resize(out.faces.size());
  for (size_t i = 0; i < out.faces.size(); ++i) out.light_facing[i] = light_facing[out.faces[i]];
  return out;
}

namespace {

Bounds refit_node(KdSplit& split, uint32_t node) {
  KdNode& n = split.nodes[node];
  if (n.leaf()) {
    n.bounds = split.sub_objects[n.left].bounds;
  } else {
    Bounds b = refit_node(split, n.left);
    const Bounds right = refit_node(split, split.nodes[node].right);
    if (!right.empty()) {
      b.extend(right.min);
      b.extend(right.max);
    }
    split.nodes[node].bounds = b;
  }
  return split.nodes[node].bounds;
}

}  // namespace

void refit_bounds(KdSplit& split, const Mesh& mesh) {
  for (SubObject& so : split.sub_objects) {
    so.bounds = Bounds();
    for (uint32_t i = so.first_triangle; i < so.first_triangle + so.triangle_count; ++i) {
      const uint32_t f = split.triangle_order[i];
      for (int k = 0; k < 3; ++k) so.bounds.extend(mesh.positions[mesh.indices[3 * f + k]]);
    }
  }
  if (!split.nodes.empty()) refit_node(split, 0);
}

}  // namespace geom
