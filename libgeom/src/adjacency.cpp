// SPDX-License-Identifier: GPL-3.0-or-later
// Edge adjacency by a counting sort of half-edges into per-vertex buckets (CSR keyed by the
// smaller endpoint). Every pass is a linear scan or a scatter into arrays of a few tens of MB;
// no hashing. A closed manifold has exactly two half-edges per edge, so in a bucket of size s
// the edges are s/2 consecutive ids starting at offset/2: the fast path writes edges in
// place with no second counting pass, and anything irregular falls back to a serial general
// pass that also finds the problem to report.
#include "geom/adjacency.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "half_edges.hpp"

namespace geom {
namespace {

std::string format_point(const glm::dvec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", p.x, p.y, p.z);
  return buf;
}

std::string edge_location(const Mesh& mesh, uint32_t a, uint32_t b) {
  return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ") at " +
         format_point(mesh.positions[a]) + "-" + format_point(mesh.positions[b]);
}

using half_edges::entry;
using half_edges::entry_halfedge;
using half_edges::entry_other;
using half_edges::for_each_edge_in_bucket;
using half_edges::next_corner;
using half_edges::sort_bucket;

// Counting-sort scatter: bucket v (by the smaller endpoint) receives entry(larger, h) for
// each of its half-edges, in half-edge order. `offsets` are the bucket starts.
template <class Put>
void scatter(const uint32_t* idx, size_t hcount, const std::vector<uint32_t>& offsets, Put put) {
  const size_t n = offsets.size() - 1;
  std::unique_ptr<uint32_t[]> cursor(new uint32_t[n]);
  std::memcpy(cursor.get(), offsets.data(), n * sizeof(uint32_t));
  for (uint32_t h = 0; h < hcount; h += 3) {
    const uint32_t a = idx[h], b = idx[h + 1], c = idx[h + 2];
    put(cursor[std::min(a, b)]++, entry(std::max(a, b), h));
    put(cursor[std::min(b, c)]++, entry(std::max(b, c), h + 1));
    put(cursor[std::min(c, a)]++, entry(std::max(c, a), h + 2));
  }
}

// resize() of a large output array, asking the kernel for transparent huge pages first:
// on first touch a 4 KiB page fault costs about as much as the work done per page here, and
// 2 MiB pages cut their number 512-fold. A hint only; without THP nothing changes.
template <class T>
void allocate_large(std::vector<T>& v, size_t count) {
  v.reserve(count);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const size_t bytes = count * sizeof(T);
  constexpr size_t kHuge = size_t(2) << 20;
  if (bytes >= 2 * kHuge) {
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(v.data()) + kHuge - 1) & ~(kHuge - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(v.data()) + bytes) & ~(kHuge - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#endif
  v.resize(count);
}

struct Problem {
  uint32_t halfedge = UINT32_MAX;  // lowest half-edge of the problem edge
  std::string message;
  uint32_t a = 0, b = 0;
};

// The general pass: any bucket shape, open edges allowed or reported, first problem by face.
Result<EdgeAdjacency> build_general(const Mesh& mesh, const uint32_t* offsets,
                                    const uint64_t* buckets, const AdjacencyOptions& options) {
  const uint32_t* idx = mesh.indices.data();
  const size_t n = mesh.positions.size();
  EdgeAdjacency adj;
  adj.face_edges.assign(mesh.indices.size(), UINT32_MAX);
  Problem first;
  size_t problem_count = 0;
  auto note = [&](uint32_t h, uint32_t a, uint32_t b, std::string message) {
    ++problem_count;
    if (h < first.halfedge) first = {h, std::move(message), a, b};
  };
  for (uint32_t v = 0; v < n; ++v) {
    const uint64_t* begin = buckets + offsets[v];
    const uint64_t* end = buckets + offsets[v + 1];
    for_each_edge_in_bucket(begin, end, [&](const uint64_t* g, const uint64_t* ge) {
      const uint32_t h0 = entry_halfedge(*g);
      const uint32_t a = idx[h0], b = idx[next_corner(h0)];
      const size_t count = size_t(ge - g);
      if (count == 1) {
        if (options.allow_open) {
          const uint32_t e = uint32_t(adj.edges.size());
          adj.edges.push_back({a, b, h0 / 3, kNoFace});
          adj.open_edges.push_back(e);
          adj.face_edges[h0] = e;
        } else {
          note(h0, a, b, "open edge: used only by face " + std::to_string(h0 / 3));
        }
      } else if (count > 2) {
        std::string faces;
        for (const uint64_t* k = g; k < ge && k < g + 4; ++k)
          faces += (k == g ? "" : ", ") + std::to_string(entry_halfedge(*k) / 3);
        if (count > 4) faces += ", ...";
        note(h0, a, b,
             "non-manifold edge: used by " + std::to_string(count) + " faces (" + faces + ")");
      } else {
        const uint32_t h1 = entry_halfedge(g[1]);
        if (idx[h1] == a) {
          note(h0, a, b,
               "inconsistent orientation: faces " + std::to_string(h0 / 3) + " and " +
                   std::to_string(h1 / 3) + " use the edge in the same direction");
        } else {
          const uint32_t e = uint32_t(adj.edges.size());
          adj.edges.push_back({a, b, h0 / 3, h1 / 3});
          adj.face_edges[h0] = e;
          adj.face_edges[h1] = e;
        }
      }
    });
  }
  if (problem_count > 0) {
    std::string message = first.message;
    if (problem_count > 1)
      message += " (and " + std::to_string(problem_count - 1) + " more problem edges)";
    message += "; a shadow-volume blocker must be a closed, consistently oriented 2-manifold";
    return Error{ErrorCode::kInvalidMesh, message, mesh.name,
                 edge_location(mesh, first.a, first.b)};
  }
  return adj;
}

}  // namespace

Result<EdgeAdjacency> build_edge_adjacency(const Mesh& mesh, const AdjacencyOptions& options) {
  const size_t n = mesh.positions.size();
  const size_t hcount = mesh.indices.size() - mesh.indices.size() % 3;
  if (hcount == 0) return Error{ErrorCode::kEmpty, "mesh has no faces", mesh.name, ""};
  if (hcount >= UINT32_MAX || n >= UINT32_MAX)
    return Error{ErrorCode::kRange, "mesh too large for 32-bit half-edge ids", mesh.name, ""};
  const uint32_t* idx = mesh.indices.data();

  // Pass 1: bucket sizes. Serial: a random increment per half-edge into a vertex-sized
  // array that mostly stays in cache, cheaper than atomics or per-thread histograms.
  std::vector<uint32_t> offsets(n + 1, 0);
  uint32_t* count = offsets.data() + 1;
  size_t degenerate_count = 0;
  uint32_t first_degenerate = 0;
  for (size_t f = 0; f < hcount; f += 3) {
    const uint32_t a = idx[f], b = idx[f + 1], c = idx[f + 2];
    if (a >= n || b >= n || c >= n)
      return Error{ErrorCode::kRange,
                   "vertex index " + std::to_string(std::max({a, b, c})) + " out of range (" +
                       std::to_string(n) + " vertices)",
                   mesh.name, "face " + std::to_string(f / 3)};
    if (a == b || b == c || c == a) {
      if (degenerate_count++ == 0) first_degenerate = uint32_t(f / 3);
      continue;
    }
    ++count[std::min(a, b)];
    ++count[std::min(b, c)];
    ++count[std::min(c, a)];
  }
  if (degenerate_count > 0) {
    // Reported before any edge problem: a repeated vertex makes the edge counts meaningless.
    const uint32_t* t = idx + 3 * size_t(first_degenerate);
    const uint32_t repeated = t[0] == t[1] || t[0] == t[2] ? t[0] : t[1];
    std::string message = "degenerate face " + std::to_string(first_degenerate) + " (vertex " +
                          std::to_string(repeated) + " repeated)";
    if (degenerate_count > 1) message += " (and " + std::to_string(degenerate_count - 1) + " more)";
    return Error{ErrorCode::kInvalidMesh, message, mesh.name,
                 "face " + std::to_string(first_degenerate) + " at " +
                     format_point(mesh.positions[repeated])};
  }
  for (size_t v = 0; v < n; ++v) offsets[v + 1] += offsets[v];

  EdgeAdjacency adj;
  bool irregular = (hcount & 1) != 0;
  if (!irregular) {
    // Pass 2: scatter (other endpoint, half-edge) entries straight into the storage of the
    // output edge array. Bucket v's 8-byte entries occupy bytes [8 offsets[v], 8 offsets[v+1]),
    // exactly where its 16-byte edges [offsets[v]/2, offsets[v+1]/2) will go, so pass 3 can
    // overwrite each bucket with its own edges: no scratch array (page faults on fresh memory
    // dominate this function's cost on the machines measured).
    static_assert(sizeof(Edge) == 2 * sizeof(uint64_t) && std::is_trivially_copyable_v<Edge>);
    allocate_large(adj.edges, hcount / 2);
    allocate_large(adj.face_edges, hcount);
    unsigned char* storage = reinterpret_cast<unsigned char*>(adj.edges.data());
    scatter(idx, hcount, offsets,
            [&](uint32_t slot, uint64_t e) { std::memcpy(storage + 8 * size_t(slot), &e, 8); });

    // Pass 3 (parallel over vertices): sort each bucket, pair it, write its edges.
    std::atomic<bool> bad_any{false};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096),
                      [&](const tbb::blocked_range<size_t>& r) {
                        uint64_t local[64];
                        std::vector<uint64_t> big;
                        for (size_t v = r.begin(); v != r.end(); ++v) {
                          const uint32_t begin = offsets[v], size = offsets[v + 1] - begin;
                          if (size == 0) continue;
                          if ((size & 1) != 0 || (begin & 1) != 0) {
                            bad_any.store(true, std::memory_order_relaxed);
                            return;
                          }
                          uint64_t* b = local;
                          if (size > 64) {
                            big.resize(size);
                            b = big.data();
                          }
                          std::memcpy(b, storage + 8 * size_t(begin), 8 * size_t(size));
                          sort_bucket(b, b + size);
                          uint32_t e = begin / 2;
                          for (uint32_t g = 0; g < size; g += 2, ++e) {
                            const uint32_t other = entry_other(b[g]);
                            const uint32_t h0 = entry_halfedge(b[g]);
                            const uint32_t h1 = entry_halfedge(b[g + 1]);
                            const uint32_t a = idx[h0];
                            // A regular edge: exactly two entries with this endpoint, running
                            // opposite ways.
                            if (entry_other(b[g + 1]) != other ||
                                (g + 2 < size && entry_other(b[g + 2]) == other) || idx[h1] == a) {
                              bad_any.store(true, std::memory_order_relaxed);
                              return;
                            }
                            adj.edges[e] = {a, idx[next_corner(h0)], h0 / 3, h1 / 3};
                            adj.face_edges[h0] = e;
                            adj.face_edges[h1] = e;
                          }
                        }
                      });
    irregular = bad_any.load();
    if (!irregular) return adj;
  }
  // Something is open, non-manifold or misoriented: redo the buckets in a scratch array
  // (the fast path may have overwritten them) and take the general pass.
  std::unique_ptr<uint64_t[]> buckets(new uint64_t[hcount]);
  scatter(idx, hcount, offsets, [&](uint32_t slot, uint64_t e) { buckets[slot] = e; });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t v = r.begin(); v != r.end(); ++v)
                        sort_bucket(buckets.get() + offsets[v], buckets.get() + offsets[v + 1]);
                    });
  return build_general(mesh, offsets.data(), buckets.get(), options);
}

EdgeAdjacency with_reversed_winding(EdgeAdjacency adjacency) {
  for (Edge& e : adjacency.edges) std::swap(e.v0, e.v1);
  // Corners (a, b, c) become (a, c, b): edge a-b moves from slot 0 to slot 2, c-a from 2 to 0.
  for (size_t f = 0; f + 2 < adjacency.face_edges.size(); f += 3) {
    std::swap(adjacency.face_edges[f], adjacency.face_edges[f + 2]);
  }
  return adjacency;
}

}  // namespace geom
