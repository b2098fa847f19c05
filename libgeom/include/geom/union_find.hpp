// SPDX-License-Identifier: GPL-3.0-or-later
// Disjoint sets over 0..n-1 (faces joined through edges, vertices through boundary edges):
// path halving, and the smaller index as root, which keeps find() cheap on the spatially
// coherent element orders real meshes have and makes roots deterministic.
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

namespace geom {

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }

  uint32_t find(uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }

  // Joins the sets of a and b; true when they were apart.
  bool unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a < b) {
      parent_[b] = a;
    } else {
      parent_[a] = b;
    }
    return true;
  }

  size_t size() const { return parent_.size(); }

 private:
  std::vector<uint32_t> parent_;
};

}  // namespace geom
