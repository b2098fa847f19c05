// SPDX-License-Identifier: GPL-3.0-or-later
// Scene BVH over object and sub-object bounds. Scenes hold thousands of items, not millions,
// so a serial top-down binned-SAH build is plenty; queries walk an explicit stack.
#include "geom/hierarchy.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

namespace geom {
namespace {

constexpr int kBins = 16;

void merge(Bounds& into, const Bounds& b) {
  if (b.empty()) return;
  into.extend(b.min);
  into.extend(b.max);
}

double half_area(const Bounds& b) {
  if (b.empty()) return 0.0;
  const glm::dvec3 d = b.max - b.min;
  return d.x * d.y + d.y * d.z + d.z * d.x;
}

struct Builder {
  const std::vector<HierarchyItem>& items;
  std::vector<uint32_t>& order;
  std::vector<BvhNode>& nodes;
  uint32_t max_leaf;

  // Fills nodes[node] for order[begin, end).
  void build(uint32_t node, uint32_t begin, uint32_t end) {
    Bounds box, centres;
    for (uint32_t i = begin; i < end; ++i) {
      merge(box, items[order[i]].bounds);
      centres.extend(items[order[i]].bounds.center());
    }
    nodes[node].bounds = box;
    const uint32_t n = end - begin;
    if (n <= max_leaf) {
      nodes[node].first = begin;
      nodes[node].count = n;
      return;
    }
    const uint32_t mid = choose_split(begin, end, centres);
    const uint32_t left = uint32_t(nodes.size());
    nodes.emplace_back();
    nodes.emplace_back();
    nodes[node].first = left;
    nodes[node].count = 0;
    build(left, begin, mid);
    build(left + 1, mid, end);
  }

  uint32_t choose_split(uint32_t begin, uint32_t end, const Bounds& centres) {
    const glm::dvec3 extent = centres.max - centres.min;
    double best = INFINITY;
    int best_axis = -1, best_bin = 0;
    for (int a = 0; a < 3; ++a) {
      if (!(extent[a] > 0.0)) continue;
      std::array<Bounds, kBins> bins{};
      std::array<uint32_t, kBins> counts{};
      for (uint32_t i = begin; i < end; ++i) {
        const int b = bin_of(items[order[i]].bounds.center()[a], centres.min[a], extent[a]);
        merge(bins[b], items[order[i]].bounds);
        ++counts[b];
      }
      std::array<double, kBins> right{};
      Bounds acc;
      uint32_t n = 0;
      for (int b = kBins - 1; b > 0; --b) {
        merge(acc, bins[b]);
        n += counts[b];
        right[b] = half_area(acc) * n;
      }
      acc = Bounds{};
      n = 0;
      for (int b = 0; b < kBins - 1; ++b) {
        merge(acc, bins[b]);
        n += counts[b];
        const double cost = half_area(acc) * n + right[b + 1];
        if (n > 0 && n < end - begin && cost < best) {
          best = cost;
          best_axis = a;
          best_bin = b + 1;
        }
      }
    }
    if (best_axis >= 0) {
      const int a = best_axis;
      auto it = std::partition(order.begin() + begin, order.begin() + end, [&](uint32_t id) {
        return bin_of(items[id].bounds.center()[a], centres.min[a], extent[a]) < best_bin;
      });
      return uint32_t(it - order.begin());
    }
    // Coincident centres: any balanced split is as good as another.
    return begin + (end - begin) / 2;
  }

  static int bin_of(double c, double lo, double extent) {
    return std::clamp(int((c - lo) / extent * kBins), 0, kBins - 1);
  }
};

// The box corner farthest along the plane normal: the box is outside iff that corner is.
bool outside(const Bounds& b, const glm::dvec4& plane) {
  const glm::dvec3 corner(plane.x >= 0.0 ? b.max.x : b.min.x, plane.y >= 0.0 ? b.max.y : b.min.y,
                          plane.z >= 0.0 ? b.max.z : b.min.z);
  return plane.x * corner.x + plane.y * corner.y + plane.z * corner.z + plane.w < 0.0;
}

bool overlaps(const Bounds& a, const Bounds& b) {
  return !(a.max.x < b.min.x || b.max.x < a.min.x || a.max.y < b.min.y || b.max.y < a.min.y ||
           a.max.z < b.min.z || b.max.z < a.min.z);
}

template <class Reject>
std::vector<uint32_t> query(const Hierarchy& h, Reject reject) {
  std::vector<uint32_t> out;
  if (h.nodes.empty()) return out;
  std::vector<uint32_t> stack{0};
  while (!stack.empty()) {
    const BvhNode& node = h.nodes[stack.back()];
    stack.pop_back();
    if (node.bounds.empty() || reject(node.bounds)) continue;
    if (node.leaf()) {
      for (uint32_t i = node.first; i < node.first + node.count; ++i) {
        const uint32_t id = h.item_order[i];
        const Bounds& b = h.items[id].bounds;
        if (!b.empty() && !reject(b)) out.push_back(id);
      }
    } else {
      stack.push_back(node.first + 1);
      stack.push_back(node.first);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

Hierarchy build_hierarchy(std::vector<HierarchyItem> items, const BvhOptions& options) {
  Hierarchy h;
  h.items = std::move(items);
  const uint32_t n = uint32_t(h.items.size());
  if (n == 0) return h;
  h.item_order.resize(n);
  for (uint32_t i = 0; i < n; ++i) h.item_order[i] = i;
  h.nodes.reserve(2 * n);
  h.nodes.emplace_back();
  Builder builder{h.items, h.item_order, h.nodes, std::max<uint32_t>(1, options.max_leaf_items)};
  builder.build(0, 0, n);
  return h;
}

std::vector<uint32_t> query_planes(const Hierarchy& h, std::span<const glm::dvec4> planes) {
  return query(h, [&](const Bounds& b) {
    for (const glm::dvec4& plane : planes)
      if (outside(b, plane)) return true;
    return false;
  });
}

std::vector<uint32_t> query_aabb(const Hierarchy& h, const Bounds& box) {
  if (box.empty()) return {};
  return query(h, [&](const Bounds& b) { return !overlaps(b, box); });
}

std::vector<glm::dvec4> frustum_planes(const glm::dmat4& clip_from_world) {
  // Gribb-Hartmann: row i of the matrix is (m[0][i], m[1][i], m[2][i], m[3][i]) in GLM's
  // column-major storage; -w <= x_i <= w gives planes row3 + row_i and row3 - row_i.
  auto row = [&](int i) {
    return glm::dvec4(clip_from_world[0][i], clip_from_world[1][i], clip_from_world[2][i],
                      clip_from_world[3][i]);
  };
  const glm::dvec4 r3 = row(3);
  std::vector<glm::dvec4> planes;
  for (int i = 0; i < 3; ++i) {
    planes.push_back(r3 + row(i));
    planes.push_back(r3 - row(i));
  }
  for (glm::dvec4& p : planes) {
    const double len = glm::length(glm::dvec3(p));
    if (len > 0.0) p /= len;
  }
  return planes;
}

std::vector<uint32_t> query_frustum(const Hierarchy& h, const glm::dmat4& clip_from_world) {
  const std::vector<glm::dvec4> planes = frustum_planes(clip_from_world);
  return query_planes(h, planes);
}

}  // namespace geom
