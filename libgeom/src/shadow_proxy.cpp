// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/shadow_proxy.hpp"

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
  const std::vector<uint8_t> skip(both.face_count(), 0);
  const detail::SelfIntersections found = detail::count_self_intersections(
      both.positions, both.indices, skip, std::numeric_limits<size_t>::max(), false);
  const uint32_t first_proxy_face = static_cast<uint32_t>(blocker.face_count());
  std::vector<uint32_t> faces;
  for (const auto& [f, g] : found.samples) {
    if (f < first_proxy_face && g >= first_proxy_face) faces.push_back(g - first_proxy_face);
  }
  return faces;
}

// The decimated blocker pushed inward where it pokes out, until it lies inside `blocker`:
// every vertex first by `start`, then the corners of each face still crossing the blocker's
// surface by `step` more, round after round. A push that makes the proxy cross itself (a thin
// part pushed through) is taken back and tried again at half the step. A vertex of each piece
// inside the blocker then puts the whole piece inside.
std::optional<ShadowProxy> inside_proxy(const Mesh& blocker, const Mesh& decimated, double start,
                                        double step) {
  constexpr int kRounds = 24;
  const std::vector<glm::dvec3> inward = inward_directions(decimated);
  std::vector<double> distance(decimated.vertex_count(), start);
  std::vector<double> last_valid;
  std::vector<uint8_t> pushed;
  for (int round = 0; round < kRounds; ++round) {
    ShadowProxy proxy;
    proxy.mesh = moved_inward(decimated, inward, distance);
    if (!validate(proxy.mesh).valid_blocker) {
      if (last_valid.empty()) return std::nullopt;
      step *= 0.5;
      distance = last_valid;
    } else {
      last_valid = distance;
      const std::vector<uint32_t> crossing = crossing_proxy_faces(blocker, proxy.mesh);
      if (crossing.empty()) {
        Result<EdgeAdjacency> adjacency = build_edge_adjacency(proxy.mesh);
        if (!adjacency) return std::nullopt;
        proxy.adjacency = std::move(adjacency).value();
        proxy.pieces = find_pieces(proxy.mesh, proxy.adjacency);
        for (size_t p = 0; p < proxy.pieces.faces.size(); ++p) {
          const uint32_t corner = proxy.mesh.indices[3 * proxy.pieces.faces[p][0]];
          if (!(winding_number(blocker, proxy.mesh.positions[corner]) > 0.5)) return std::nullopt;
        }
        return proxy;
      }
      pushed.assign(decimated.vertex_count(), 0);
      for (uint32_t f : crossing) {
        for (int k = 0; k < 3; ++k) pushed[decimated.indices[3 * f + k]] = 1;
      }
    }
    for (size_t v = 0; v < distance.size(); ++v) distance[v] += pushed[v] ? step : 0.0;
  }
  return std::nullopt;
}

}  // namespace

Result<ShadowProxy> make_shadow_proxy(const Mesh& blocker, const ProxyOptions& options) {
  const size_t faces = blocker.face_count();
  if (faces < kSmallestBlocker) {
    return no_proxy(std::to_string(faces) + " faces are too few to lighten");
  }
  const double diagonal = compute_bounds(blocker).diagonal();
  const double tolerance = kDecimationShare * options.max_deviation * diagonal;
  const size_t target = std::max<size_t>(4, static_cast<size_t>(options.face_ratio * faces));
  const Mesh decimated = openmesh::decimate(blocker, target, tolerance);
  if (decimated.face_count() > (1.0 - kLeastSaving) * faces) {
    return no_proxy("decimation within the deviation keeps " +
                    std::to_string(decimated.face_count()) + " of " + std::to_string(faces) +
                    " faces");
  }
  // The decimated surface lies within `tolerance` of the blocker's, on either side: a
  // quarter of it inward everywhere first, then more where it still pokes out.
  std::optional<ShadowProxy> proxy =
      inside_proxy(blocker, weld(decimated).mesh, 0.25 * tolerance, 0.25 * tolerance);
  if (!proxy) {
    return no_proxy("the decimated blocker (" + std::to_string(decimated.face_count()) +
                    " faces) cannot be pushed inside it without crossing itself");
  }
  proxy->deviation = measure_fidelity(blocker, proxy->mesh, options.max_deviation).hausdorff;
  if (proxy->deviation > options.max_deviation) {
    return no_proxy("inside the blocker, the decimated blocker lies " + percent(proxy->deviation) +
                    " of the diagonal from it, more than " + percent(options.max_deviation));
  }
  return std::move(proxy).value();
}

}  // namespace geom
