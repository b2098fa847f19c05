// SPDX-License-Identifier: GPL-3.0-or-later
// Exact self-intersection counting on a triangle soup: CGAL's box intersection (a streaming
// segment tree, Zomorodian & Edelsbrunner 2000) over flat per-face boxes, then the pair test
// of CGAL PMP::self_intersections() with Epick's exact filtered predicates. CGAL 5.5 has no
// triangle_soup_self_intersections(), and PMP's version needs a face graph, which cannot
// hold the non-manifold soups validation must accept; working on index arrays also avoids
// building one.

// TBB is linked to libgeom; this enables CGAL's Parallel_tag code paths in this unit only.
#ifndef CGAL_LINKED_WITH_TBB
#define CGAL_LINKED_WITH_TBB
#endif

#include "cgal/self_intersections.hpp"

#include <algorithm>
#include <cmath>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <tbb/enumerable_thread_specific.h>

namespace geom::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

Point to_point(const glm::dvec3& p) {
  return Point(p.x, p.y, p.z);
}

// A face's bounding box in float, rounded outward: conservative, and half the bytes of a
// double box, which the segment tree's partitioning moves around many times.
struct FaceBox {
  using NT = float;
  using ID = std::size_t;
  float lo[3];
  float hi[3];
  uint32_t face;

  static int dimension() { return 3; }
  float min_coord(int d) const { return lo[d]; }
  float max_coord(int d) const { return hi[d]; }
  std::size_t id() const { return face; }
};

float round_down(double v) {
  float f = static_cast<float>(v);
  return static_cast<double>(f) > v ? std::nextafter(f, -INFINITY) : f;
}
float round_up(double v) {
  float f = static_cast<float>(v);
  return static_cast<double>(f) < v ? std::nextafter(f, INFINITY) : f;
}

using FacePair = std::pair<uint32_t, uint32_t>;

struct LocalResult {
  size_t count = 0;
  std::vector<FacePair> smallest;  // the smallest pairs seen by this thread, unsorted
};

// The pair test of CGAL's PMP::internal::do_faces_intersect(), on vertex indices: sharing a
// vertex means sharing its index.
bool faces_intersect(const glm::dvec3* positions, const uint32_t* fv, const uint32_t* gv) {
  int fi[3], gj[3];
  int shared = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (fv[i] == gv[j]) {
        fi[shared] = i;
        gj[shared] = j;
        ++shared;
      }
    }
  }
  if (shared >= 2) {
    // A shared edge pq: an intersection only when the third corners r and s lie in one plane
    // with it, on the same side (the faces fold onto each other). Duplicates share three
    // corners, so r == s and they always intersect.
    const Point p = to_point(positions[fv[fi[0]]]);
    const Point q = to_point(positions[fv[fi[1]]]);
    const Point r = to_point(positions[fv[3 - fi[0] - fi[1]]]);
    const Point s = to_point(positions[gv[3 - gj[0] - gj[1]]]);
    return CGAL::coplanar(p, q, r, s) && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
  }
  const Kernel::Triangle_3 tf(to_point(positions[fv[0]]), to_point(positions[fv[1]]),
                              to_point(positions[fv[2]]));
  const Kernel::Triangle_3 tg(to_point(positions[gv[0]]), to_point(positions[gv[1]]),
                              to_point(positions[gv[2]]));
  if (shared == 1) {
    // A shared corner: only the edges opposite to it can meet the other face.
    const int i = fi[0], j = gj[0];
    const Kernel::Segment_3 sf(to_point(positions[fv[(i + 1) % 3]]),
                               to_point(positions[fv[(i + 2) % 3]]));
    const Kernel::Segment_3 sg(to_point(positions[gv[(j + 1) % 3]]),
                               to_point(positions[gv[(j + 2) % 3]]));
    return CGAL::do_intersect(tf, sg) || CGAL::do_intersect(tg, sf);
  }
  return CGAL::do_intersect(tf, tg);
}

struct PairCallback {
  const glm::dvec3* positions;
  const uint32_t* indices;
  size_t max_samples;
  tbb::enumerable_thread_specific<LocalResult>* locals;

  void operator()(const FaceBox& a, const FaceBox& b) const {
    const uint32_t f = std::min(a.face, b.face), g = std::max(a.face, b.face);
    if (!faces_intersect(positions, indices + 3 * size_t{f}, indices + 3 * size_t{g})) return;
    LocalResult& local = locals->local();
    ++local.count;
    if (max_samples == 0) return;
    const FacePair pair{f, g};
    if (local.smallest.size() < max_samples) {
      local.smallest.push_back(pair);
      return;
    }
    auto largest = std::max_element(local.smallest.begin(), local.smallest.end());
    if (pair < *largest) *largest = pair;
  }
};

}  // namespace

bool exact_collinear(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  return CGAL::collinear(to_point(a), to_point(b), to_point(c));
}

namespace {

// The float boxes of faces [first, last) not skipped.
std::vector<FaceBox> face_boxes(std::span<const glm::dvec3> positions,
                                std::span<const uint32_t> indices, std::span<const uint8_t> skip,
                                size_t first, size_t last) {
  std::vector<FaceBox> boxes;
  boxes.reserve(last - first);
  for (size_t f = first; f < last; ++f) {
    if (!skip.empty() && skip[f]) continue;
    const glm::dvec3& p = positions[indices[3 * f]];
    const glm::dvec3& q = positions[indices[3 * f + 1]];
    const glm::dvec3& r = positions[indices[3 * f + 2]];
    FaceBox box;
    for (int d = 0; d < 3; ++d) {
      box.lo[d] = round_down(std::min({p[d], q[d], r[d]}));
      box.hi[d] = round_up(std::max({p[d], q[d], r[d]}));
    }
    box.face = static_cast<uint32_t>(f);
    boxes.push_back(box);
  }
  return boxes;
}

SelfIntersections gathered(const tbb::enumerable_thread_specific<LocalResult>& locals,
                           size_t max_samples) {
  SelfIntersections result;
  for (const LocalResult& local : locals) {
    result.pair_count += local.count;
    result.samples.insert(result.samples.end(), local.smallest.begin(), local.smallest.end());
  }
  std::sort(result.samples.begin(), result.samples.end());
  if (result.samples.size() > max_samples) result.samples.resize(max_samples);
  return result;
}

// PMP's cutoff: below 2000 boxes a node scans all pairs, cheaper than splitting further.
constexpr std::ptrdiff_t kCutoff = 2000;
using Traits = CGAL::Box_intersection_d::Box_traits_d<FaceBox>;

}  // namespace

SelfIntersections count_self_intersections(std::span<const glm::dvec3> positions,
                                           std::span<const uint32_t> indices,
                                           std::span<const uint8_t> skip, size_t max_samples,
                                           bool parallel) {
  std::vector<FaceBox> boxes = face_boxes(positions, indices, skip, 0, indices.size() / 3);
  tbb::enumerable_thread_specific<LocalResult> locals;
  const PairCallback callback{positions.data(), indices.data(), max_samples, &locals};
  if (parallel) {
    // CGAL's parallel split pairs up four sub-ranges of each copy (16 tasks, about twice
    // the work of the sequential scan). PMP shuffles the boxes first to balance the tasks;
    // measured here that costs another 40% of CPU (the pair tests lose the mesh order's
    // memory locality), so the boxes stay in mesh order.
    CGAL::box_self_intersection_d<CGAL::Parallel_tag>(
        boxes.begin(), boxes.end(), callback, Traits(), kCutoff, CGAL::Box_intersection_d::CLOSED);
  } else {
    CGAL::box_self_intersection_d<CGAL::Sequential_tag>(
        boxes.begin(), boxes.end(), callback, Traits(), kCutoff, CGAL::Box_intersection_d::CLOSED);
  }
  return gathered(locals, max_samples);
}

SelfIntersections count_crossings(std::span<const glm::dvec3> positions,
                                  std::span<const uint32_t> indices, size_t first_b,
                                  size_t max_samples) {
  std::vector<FaceBox> a = face_boxes(positions, indices, {}, 0, first_b);
  std::vector<FaceBox> b = face_boxes(positions, indices, {}, first_b, indices.size() / 3);
  tbb::enumerable_thread_specific<LocalResult> locals;
  const PairCallback callback{positions.data(), indices.data(), max_samples, &locals};
  CGAL::box_intersection_d<CGAL::Sequential_tag>(
      a.begin(), a.end(), b.begin(), b.end(), callback, Traits(), kCutoff,
      CGAL::Box_intersection_d::CLOSED, CGAL::Box_intersection_d::BIPARTITE);
  return gathered(locals, max_samples);
}

}  // namespace geom::detail
