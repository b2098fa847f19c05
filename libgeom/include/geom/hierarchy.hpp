// SPDX-License-Identifier: GPL-3.0-or-later
// A bounding-volume hierarchy over the objects and sub-objects of a scene, for frustum and
// light-view culling queries.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "geom/mesh.hpp"

namespace geom {

// What a leaf item stands for: instance `instance` of the scene, whole (sub_object ==
// kWholeObject) or its k-d sub-object `sub_object`. `bounds` are world space.
inline constexpr uint32_t kWholeObject = 0xffffffffu;
struct HierarchyItem {
  uint32_t instance = 0;
  uint32_t sub_object = kWholeObject;
  Bounds bounds;
};

// Binary BVH node: inner nodes have count == 0 and children `first` and `first + 1`;
// leaves hold item_order[first, first + count).
struct BvhNode {
  Bounds bounds;
  uint32_t first = 0;
  uint32_t count = 0;
  bool leaf() const { return count != 0; }
};

struct BvhOptions {
  uint32_t max_leaf_items = 4;
};

struct Hierarchy {
  std::vector<HierarchyItem> items;
  std::vector<BvhNode> nodes;        // nodes[0] is the root (absent when there are no items)
  std::vector<uint32_t> item_order;  // leaf ranges index this; values are item ids
};

// Builds a BVH over the items (binned SAH on box centres, 16 bins; median fallback).
// Items with empty bounds are kept but never returned by queries. O(n log n).
Hierarchy build_hierarchy(std::vector<HierarchyItem> items, const BvhOptions& options = {});

// Item ids (indices into items) whose bounds are not entirely on the negative side of any
// plane; a plane (a, b, c, d) keeps points with a x + b y + c z + d >= 0. Conservative
// (a box straddling two planes' corner may be returned). Increasing id order.
std::vector<uint32_t> query_planes(const Hierarchy& h, std::span<const glm::dvec4> planes);

// Item ids whose bounds overlap `box` (closed intervals), increasing id order.
std::vector<uint32_t> query_aabb(const Hierarchy& h, const Bounds& box);

// The six planes of a GL-convention frustum (-w <= x, y, z <= w) of clip_from_world, in
// world space (Gribb-Hartmann); an infinite far plane (row 3 == row 2) gives a degenerate
// far plane that keeps everything. Works for light views too (light_clip_from_world).
std::vector<glm::dvec4> frustum_planes(const glm::dmat4& clip_from_world);

// query_planes(h, frustum_planes(clip_from_world)).
std::vector<uint32_t> query_frustum(const Hierarchy& h, const glm::dmat4& clip_from_world);

}  // namespace geom
