// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/shadow_proxy.hpp"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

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

Error no_proxy(std::string why) {
  return Error{ErrorCode::kUnsupported, "no shadow proxy: " + std::move(why), "", ""};
}

// Every vertex moved by `distance` against its normal (the area-weighted mean of its faces'),
// then rounded to float.
Mesh moved_inward(const Mesh& mesh, double distance) {
  std::vector<glm::dvec3> normals(mesh.vertex_count(), glm::dvec3(0.0));
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* v = &mesh.indices[3 * f];
    const glm::dvec3 n = glm::cross(mesh.positions[v[1]] - mesh.positions[v[0]],
                                    mesh.positions[v[2]] - mesh.positions[v[0]]);
    for (int k = 0; k < 3; ++k) normals[v[k]] += n;
  }
  Mesh out = mesh;
  for (size_t i = 0; i < out.positions.size(); ++i) {
    const double length = glm::length(normals[i]);
    if (length > 0.0) out.positions[i] -= normals[i] * (distance / length);
  }
  round_to_float(out);
  return out;
}

// Whether `proxy` lies inside `blocker`: no face of one crosses a face of the other, and a
// vertex of each of the proxy's pieces is inside.
bool lies_inside(const Mesh& blocker, const Mesh& proxy, const Pieces& pieces) {
  Mesh both = blocker;
  append_mesh(both, proxy);
  const ValidationReport crossings = validate(both, {.weld = false});
  if (crossings.self_intersecting_pair_count.value_or(1) != 0) return false;
  for (size_t p = 0; p < pieces.faces.size(); ++p) {
    const glm::dvec3& corner = proxy.positions[proxy.indices[3 * pieces.faces[p][0]]];
    if (!(winding_number(blocker, corner) > 0.5)) return false;
  }
  return true;
}

// The proxy moved inward by `distance`, when it is a valid blocker inside `blocker`.
std::optional<ShadowProxy> inside_proxy(const Mesh& blocker, const Mesh& decimated,
                                        double distance) {
  ShadowProxy proxy;
  proxy.mesh = weld(moved_inward(decimated, distance)).mesh;
  if (!validate(proxy.mesh).valid_blocker) return std::nullopt;
  Result<EdgeAdjacency> adjacency = build_edge_adjacency(proxy.mesh);
  if (!adjacency) return std::nullopt;
  proxy.adjacency = std::move(adjacency).value();
  proxy.pieces = find_pieces(proxy.mesh, proxy.adjacency);
  if (!lies_inside(blocker, proxy.mesh, proxy.pieces)) return std::nullopt;
  return proxy;
}

}  // namespace

Result<ShadowProxy> make_shadow_proxy(const Mesh& blocker, const ProxyOptions& options) {
  const size_t faces = blocker.face_count();
  if (faces < kSmallestBlocker) {
    return no_proxy(std::to_string(faces) + " faces are too few to lighten");
  }
  const double diagonal = compute_bounds(blocker).diagonal();
  const double tolerance = 0.5 * options.max_deviation * diagonal;
  const size_t target = std::max<size_t>(4, static_cast<size_t>(options.face_ratio * faces));
  const Mesh decimated = openmesh::decimate(blocker, target, tolerance);
  if (decimated.face_count() > (1.0 - kLeastSaving) * faces) {
    return no_proxy("decimation within the deviation keeps " +
                    std::to_string(decimated.face_count()) + " of " + std::to_string(faces) +
                    " faces");
  }
  // Inward by a share of the tolerance first: the decimated surface lies within it of the
  // blocker's, on either side.
  for (const double share : {0.5, 1.0}) {
    std::optional<ShadowProxy> proxy = inside_proxy(blocker, decimated, share * tolerance);
    if (!proxy) continue;
    proxy->deviation = measure_fidelity(blocker, proxy->mesh, options.max_deviation).hausdorff;
    if (proxy->deviation <= options.max_deviation) return std::move(proxy).value();
  }
  return no_proxy("the decimated blocker moved inside it is not a valid blocker within " +
                  std::to_string(options.max_deviation * 100.0) + "% of the diagonal");
}

}  // namespace geom
