// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to libgeom: the half-edge vocabulary that validation and edge adjacency share.
// Half-edge h is corner h of the index array, running from corner h to next_corner(h);
// both bucket the half-edges by their smaller endpoint (a counting sort), each bucket entry
// holding the other endpoint and the half-edge id.
#pragma once

#include <algorithm>
#include <cstdint>

namespace geom::half_edges {

inline uint32_t next_corner(uint32_t h) {
  return h % 3 == 2 ? h - 2 : h + 1;
}
inline uint32_t prev_corner(uint32_t h) {
  return h % 3 == 0 ? h + 2 : h - 1;
}

// Bucket entries sort by (other endpoint, half-edge id): the uses of one edge become
// neighbours and the lower half-edge comes first, which keeps results deterministic.
inline uint64_t entry(uint32_t other, uint32_t h) {
  return (uint64_t{other} << 32) | h;
}
inline uint32_t entry_other(uint64_t e) {
  return static_cast<uint32_t>(e >> 32);
}
inline uint32_t entry_halfedge(uint64_t e) {
  return static_cast<uint32_t>(e);
}

// Buckets hold about six entries on typical meshes: insertion sort beats std::sort there.
// Empty and single buckets are left alone (begin + 1 on an empty array steps off a null
// pointer).
inline void sort_bucket(uint64_t* begin, uint64_t* end) {
  if (end - begin > 24) {
    std::sort(begin, end);
    return;
  }
  if (end - begin < 2) return;
  for (uint64_t* i = begin + 1; i < end; ++i) {
    const uint64_t v = *i;
    uint64_t* j = i;
    for (; j > begin && *(j - 1) > v; --j) *j = *(j - 1);
    *j = v;
  }
}

}  // namespace geom::half_edges
