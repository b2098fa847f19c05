// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to libgeom: the half-edge vocabulary that validation, edge adjacency and repair's
// soup steps share. Half-edge h is corner h of the index array, running from corner h to
// next_corner(h); all of them bucket the half-edges by their smaller endpoint (a counting
// sort, no hashing), each bucket entry holding the other endpoint and the half-edge id, and
// read an edge's uses as a run of equal neighbours in a sorted bucket.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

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

// The counting sort's second half. `bucket_offset` (vertex count + 1) comes in holding at
// [v] the number of half-edges in bucket v, of the faces that skip_face(f) does not skip, and
// leaves holding the bucket starts: bucket v is [bucket_offset[v], bucket_offset[v + 1]) of
// the returned entries, unsorted. Callers that scan the faces anyway count as they go.
template <class SkipFace>
std::vector<uint64_t> fill_buckets(const uint32_t* indices, size_t face_count,
                                   std::vector<uint32_t>& bucket_offset, SkipFace skip_face) {
  // Inclusive prefix sums make bucket_offset[v] the end of bucket v; the fill decrements it
  // down to the start.
  const size_t vertex_count = bucket_offset.size() - 1;
  for (size_t v = 1; v < vertex_count; ++v) bucket_offset[v] += bucket_offset[v - 1];
  if (vertex_count > 0) bucket_offset[vertex_count] = bucket_offset[vertex_count - 1];
  std::vector<uint64_t> entries(bucket_offset[vertex_count]);
  for (uint32_t f = 0; f < face_count; ++f) {
    if (skip_face(f)) continue;
    for (uint32_t k = 0; k < 3; ++k) {
      const uint32_t a = indices[3 * f + k], b = indices[3 * f + (k + 1) % 3];
      entries[--bucket_offset[std::min(a, b)]] = entry(std::max(a, b), 3 * f + k);
    }
  }
  return entries;
}

// Calls visit(run_begin, run_end) for each edge of the sorted bucket [begin, end): the run of
// entries that share the other endpoint, one per face that uses the edge, lowest half-edge
// first.
template <class Entry, class Visit>
void for_each_edge_in_bucket(Entry* begin, Entry* end, Visit visit) {
  for (Entry* run = begin; run < end;) {
    Entry* run_end = run + 1;
    while (run_end < end && entry_other(*run_end) == entry_other(*run)) ++run_end;
    visit(run, run_end);
    run = run_end;
  }
}

// The half-edges of a mesh in sorted buckets, for callers with no face scan of their own.
struct EdgeBuckets {
  std::vector<uint32_t> offsets;  // bucket v is entries[offsets[v], offsets[v + 1])
  std::vector<uint64_t> entries;
};

// Every half-edge of the faces that skip_face(f) does not skip, bucketed and sorted.
// Precondition: every index is below vertex_count.
template <class SkipFace>
EdgeBuckets bucket_edges(const uint32_t* indices, size_t face_count, size_t vertex_count,
                         SkipFace skip_face) {
  EdgeBuckets buckets;
  buckets.offsets.assign(vertex_count + 1, 0);
  for (uint32_t f = 0; f < face_count; ++f) {
    if (skip_face(f)) continue;
    const uint32_t* t = indices + 3 * size_t{f};
    for (int k = 0; k < 3; ++k) ++buckets.offsets[std::min(t[k], t[(k + 1) % 3])];
  }
  buckets.entries = fill_buckets(indices, face_count, buckets.offsets, skip_face);
  for (size_t v = 0; v < vertex_count; ++v) {
    sort_bucket(buckets.entries.data() + buckets.offsets[v],
                buckets.entries.data() + buckets.offsets[v + 1]);
  }
  return buckets;
}

// Calls visit(run_begin, run_end) for every edge of `buckets`, as for_each_edge_in_bucket.
template <class Visit>
void for_each_edge(const EdgeBuckets& buckets, Visit visit) {
  for (size_t v = 0; v + 1 < buckets.offsets.size(); ++v) {
    for_each_edge_in_bucket(buckets.entries.data() + buckets.offsets[v],
                            buckets.entries.data() + buckets.offsets[v + 1], visit);
  }
}

}  // namespace geom::half_edges
