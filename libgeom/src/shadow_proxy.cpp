// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/shadow_proxy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include <glm/geometric.hpp>

#include "cgal/self_intersections.hpp"
#include "geom/fidelity.hpp"
#include "geom/validate.hpp"
#include "geom/weld.hpp"
#include "geom/winding_number.hpp"
#include "openmesh/decimate.hpp"

namespace geom {
namespace {

constexpr size_t kSmallestBlocker = 64;
// A proxy must save at least this share of the faces to be worth its place in the file.
constexpr double kLeastSaving = 0.25;
// Of the deviation allowed, what the decimation may use; pushing the proxy inside uses more.
constexpr double kDecimationShare = 0.4;

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g%%", 100.0 * fraction);
  return text;
}

Error no_proxy(std::string why) {
  return Error{ErrorCode::kUnsupported, "no shadow proxy: " + std::move(why), "", ""};
}

// Per vertex, the unit inward direction: against the area-weighted mean of its faces' normals.
std::vector<glm::dvec3> inward_directions(const Mesh& mesh) {
  std::vector<glm::dvec3> directions(mesh.vertex_count(), glm::dvec3(0.0));
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* v = &mesh.indices[3 * f];
    const glm::dvec3 n = glm::cross(mesh.positions[v[1]] - mesh.positions[v[0]],
                                    mesh.positions[v[2]] - mesh.positions[v[0]]);
    for (int k = 0; k < 3; ++k) directions[v[k]] -= n;
  }
  for (glm::dvec3& d : directions) {
    const double length = glm::length(d);
    d = length > 0.0 ? d / length : glm::dvec3(0.0);
  }
  return directions;
}

// Each vertex of `mesh` moved by its own distance along its inward direction, rounded to
// float.
Mesh moved_inward(const Mesh& mesh, const std::vector<glm::dvec3>& inward,
                  const std::vector<double>& distance) {
  Mesh out = mesh;
  for (size_t i = 0; i < out.positions.size(); ++i) out.positions[i] += inward[i] * distance[i];
  round_to_float(out);
  return out;
}

// The proxy's faces that cross one of the blocker's (the blocker's faces first in `both`).
std::vector<uint32_t> crossing_proxy_faces(const Mesh& blocker, const Mesh& proxy) {
  Mesh both = blocker;
  append_mesh(both, proxy);
  const uint32_t first_proxy_face = static_cast<uint32_t>(blocker.face_count());
  const detail::SelfIntersections found = detail::count_crossings(
      both.positions, both.indices, first_proxy_face, std::numeric_limits<size_t>::max());
  std::vector<uint32_t> faces;
  for (const auto& [f, g] : found.samples) faces.push_back(g - first_proxy_face);
  return faces;
}

// The proxy's faces that cross another of its faces: a thin part pushed through itself.
std::vector<uint32_t> self_crossing_faces(const Mesh& proxy) {
  const std::vector<uint8_t> skip(proxy.face_count(), 0);
  const detail::SelfIntersections found = detail::count_self_intersections(
      proxy.positions, proxy.indices, skip, std::numeric_limits<size_t>::max(), false);
  std::vector<uint32_t> faces;
  for (const auto& [f, g] : found.samples) {
    faces.push_back(f);
    faces.push_back(g);
  }
  return faces;
}

// Whether each piece of a proxy that crosses nothing lies inside the blocker: one corner
// inside puts the whole piece there.
bool pieces_inside(const Mesh& blocker, const ShadowProxy& proxy) {
  for (size_t p = 0; p < proxy.pieces.faces.size(); ++p) {
    const uint32_t corner = proxy.mesh.indices[3 * proxy.pieces.faces[p][0]];
    if (!(winding_number(blocker, proxy.mesh.positions[corner]) > 0.5)) return false;
  }
  return true;
}

struct Push {
  std::optional<ShadowProxy> proxy;
  std::vector<Bounds> trouble;  // where it could not get inside: the faces left crossing
};

// The decimated blocker pushed inward where it pokes out, until it lies inside `blocker`:
// every vertex first by `start`, then the corners of each face still crossing the blocker's
// surface by their own step more, round after round. Where a push makes the proxy cross
// itself (a thin part pushed through), the corners of the faces that cross go back to where
// they were and their step halves; the rest keep their progress.
Push push_inside(const Mesh& blocker, const Mesh& decimated, double start) {
  constexpr int kRounds = 40;
  const std::vector<glm::dvec3> inward = inward_directions(decimated);
  std::vector<double> distance(decimated.vertex_count(), start);
  std::vector<double> step(decimated.vertex_count(), start);
  std::vector<double> last_valid(decimated.vertex_count(), 0.0);
  std::vector<uint32_t> left;  // the faces crossing the blocker, or themselves, at the end
  for (int round = 0; round < kRounds; ++round) {
    ShadowProxy proxy;
    proxy.mesh = moved_inward(decimated, inward, distance);
    left = self_crossing_faces(proxy.mesh);
    if (!left.empty()) {
      bool moved_back = false;
      for (uint32_t f : left) {
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = decimated.indices[3 * f + k];
          moved_back |= distance[v] != last_valid[v];
          distance[v] = last_valid[v];
          step[v] *= 0.5;
        }
      }
      if (!moved_back) break;  // the decimated blocker itself crosses there
      continue;
    }
    last_valid = distance;
    left = crossing_proxy_faces(blocker, proxy.mesh);
    if (left.empty()) {
      Result<EdgeAdjacency> adjacency = build_edge_adjacency(proxy.mesh);
      if (!adjacency || !validate(proxy.mesh).valid_blocker) return {};
      proxy.adjacency = std::move(adjacency).value();
      proxy.pieces = find_pieces(proxy.mesh, proxy.adjacency);
      if (!pieces_inside(blocker, proxy)) return {};
      return {std::move(proxy), {}};
    }
    for (uint32_t f : left) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = decimated.indices[3 * f + k];
        distance[v] = last_valid[v] + step[v];
      }
    }
  }
  Push failed;
  std::sort(left.begin(), left.end());
  left.erase(std::unique(left.begin(), left.end()), left.end());
  for (uint32_t f : left) {
    Bounds& box = failed.trouble.emplace_back();
    for (int k = 0; k < 3; ++k) box.extend(decimated.positions[decimated.indices[3 * f + k]]);
  }
  return failed;
}

// Locks the blocker's vertices within `margin` of a trouble box, so that the next
// decimation keeps the blocker's own surface there, which a small push gets inside. Returns
// how many it locked.
size_t lock_near(const Mesh& blocker, const std::vector<Bounds>& trouble, double margin,
                 std::vector<uint8_t>& locked) {
  size_t count = 0;
  Bounds all;
  for (Bounds box : trouble) {
    box.min -= glm::dvec3(margin);
    box.max += glm::dvec3(margin);
    all.extend(box.min);
    all.extend(box.max);
  }
  for (size_t v = 0; v < blocker.vertex_count(); ++v) {
    const glm::dvec3& p = blocker.positions[v];
    if (locked[v] || !all.contains(p)) continue;
    for (const Bounds& box : trouble) {
      const glm::dvec3 gap = glm::max(glm::max(box.min - p, p - box.max), glm::dvec3(0.0));
      if (glm::length(gap) <= margin) {
        locked[v] = 1;
        ++count;
        break;
      }
    }
  }
  return count;
}

}  // namespace

Result<ShadowProxy> make_shadow_proxy(const Mesh& blocker, const ProxyOptions& options) {
  // Each try that fails keeps more of the blocker: its own surface where the proxy could
  // not get inside, a finer decimation where the push inside strayed too far.
  constexpr int kTries = 6;
  const size_t faces = blocker.face_count();
  if (faces < kSmallestBlocker) {
    return no_proxy(std::to_string(faces) + " faces are too few to lighten");
  }
  const double diagonal = compute_bounds(blocker).diagonal();
  double tolerance = kDecimationShare * options.max_deviation * diagonal;
  const size_t target = std::max<size_t>(4, static_cast<size_t>(options.face_ratio * faces));
  std::vector<uint8_t> locked(blocker.vertex_count(), 0);
  std::string why;
  size_t least_trouble = std::numeric_limits<size_t>::max();
  int tries_without_gain = 0;
  for (int attempt = 0; attempt < kTries && tries_without_gain < 2; ++attempt) {
    const Mesh decimated = weld(openmesh::decimate(blocker, target, tolerance, locked)).mesh;
    if (decimated.face_count() > (1.0 - kLeastSaving) * faces) {
      return no_proxy("decimation within the deviation keeps " +
                      std::to_string(decimated.face_count()) + " of " + std::to_string(faces) +
                      " faces" + (why.empty() ? "" : " (after " + why + ")"));
    }
    // The decimated surface lies within `tolerance` of the blocker's, on either side: a
    // quarter of it inward everywhere first, then more where it still pokes out.
    Push push = push_inside(blocker, decimated, 0.25 * tolerance);
    if (!push.proxy) {
      why = "the decimated blocker (" + std::to_string(decimated.face_count()) +
            " faces) cannot be pushed inside it without crossing itself";
      if (push.trouble.empty()) break;
      tries_without_gain = push.trouble.size() < least_trouble ? 0 : tries_without_gain + 1;
      least_trouble = std::min(least_trouble, push.trouble.size());
      // Where the blocker's own surface is already kept, keep more of it around.
      double margin = tolerance;
      while (lock_near(blocker, push.trouble, margin, locked) == 0 && margin < diagonal) {
        margin *= 2.0;
      }
      continue;
    }
    push.proxy->deviation =
        measure_fidelity(blocker, push.proxy->mesh, options.max_deviation).hausdorff;
    if (push.proxy->deviation <= options.max_deviation) return std::move(push.proxy).value();
    why = "inside the blocker, the decimated blocker lies " + percent(push.proxy->deviation) +
          " of the diagonal from it, more than " + percent(options.max_deviation);
    tolerance *= 0.5;
  }
  return no_proxy(why);
}

}  // namespace geom
