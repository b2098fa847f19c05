// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/loop_caps.hpp"

#include <algorithm>

namespace geom {

std::optional<std::vector<std::vector<uint32_t>>> closed_walks(
    std::span<const std::pair<uint32_t, uint32_t>> edges) {
  uint32_t vertices = 0;
  for (const auto& [from, to] : edges) vertices = std::max({vertices, from + 1, to + 1});
  // Outgoing edges per vertex (counting sort), and the balance of each vertex.
  std::vector<uint32_t> first(vertices + 1, 0);
  std::vector<int> balance(vertices, 0);
  for (const auto& [from, to] : edges) {
    ++first[from + 1];
    ++balance[from];
    --balance[to];
  }
  if (std::any_of(balance.begin(), balance.end(), [](int b) { return b != 0; })) return {};
  for (uint32_t v = 0; v < vertices; ++v) first[v + 1] += first[v];
  std::vector<uint32_t> heads(edges.size());
  std::vector<uint32_t> next_out(first.begin(), first.end() - 1);
  for (const auto& [from, to] : edges) heads[next_out[from]++] = to;
  next_out.assign(first.begin(), first.end() - 1);

  // Walk unused edges; every vertex has as many ways out as in, so a walk only stops where
  // it started. A vertex met again on the walk closes the loop since its last visit.
  constexpr uint32_t kOff = 0xffffffffu;
  std::vector<uint32_t> place(vertices, kOff);  // position on the current walk
  std::vector<std::vector<uint32_t>> out;
  std::vector<uint32_t> walk;
  for (uint32_t start = 0; start < vertices; ++start) {
    while (next_out[start] < first[start + 1]) {
      walk.assign(1, start);
      place[start] = 0;
      uint32_t v = start;
      while (next_out[v] < first[v + 1]) {
        v = heads[next_out[v]++];
        if (place[v] == kOff) {
          place[v] = static_cast<uint32_t>(walk.size());
          walk.push_back(v);
          continue;
        }
        const auto loop_start = walk.begin() + place[v];
        out.emplace_back(loop_start, walk.end());
        for (auto it = loop_start + 1; it != walk.end(); ++it) place[*it] = kOff;
        walk.erase(loop_start + 1, walk.end());
      }
      for (uint32_t w : walk) place[w] = kOff;
    }
  }
  return out;
}

namespace {

double cross(const glm::dvec2& a, const glm::dvec2& b) {
  return a.x * b.y - a.y * b.x;
}

}  // namespace

void ear_clip(std::span<const uint32_t> loop, std::span<const glm::dvec2> points,
              std::vector<uint32_t>& triangles) {
  const size_t n = loop.size();
  if (n < 3) return;  // a there-and-back: no boundary
  auto at = [&](size_t i) { return points[loop[i]]; };
  double area = 0.0;
  for (size_t i = 0; i < n; ++i) area += cross(at(i), at((i + 1) % n));
  const double orientation = area >= 0.0 ? 1.0 : -1.0;
  // Left of a -> b, seen with the loop's own orientation.
  auto left = [&](const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& p) {
    return orientation * cross(b - a, p - a);
  };
  std::vector<size_t> prev(n), next(n);
  for (size_t i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  auto is_ear = [&](size_t i) {
    const size_t a = prev[i], c = next[i];
    const glm::dvec2 pa = at(a), pb = at(i), pc = at(c);
    if (left(pa, pb, pc) <= 0.0) return false;  // reflex or straight
    for (size_t j = next[c]; j != a; j = next[j]) {
      const glm::dvec2 p = at(j);
      if (p == pa || p == pb || p == pc) continue;
      if (left(pa, pb, p) >= 0.0 && left(pb, pc, p) >= 0.0 && left(pc, pa, p) >= 0.0) return false;
    }
    return true;
  };
  size_t remaining = n, i = 0, tried = 0;
  while (remaining > 3) {
    if (is_ear(i) || tried >= remaining) {
      triangles.insert(triangles.end(), {loop[prev[i]], loop[i], loop[next[i]]});
      next[prev[i]] = next[i];
      prev[next[i]] = prev[i];
      i = next[i];
      --remaining;
      tried = 0;
    } else {
      i = next[i];
      ++tried;
    }
  }
  triangles.insert(triangles.end(), {loop[prev[i]], loop[i], loop[next[i]]});
}

}  // namespace geom
