// SPDX-License-Identifier: GPL-3.0-or-later
// A shadow proxy: a lighter stand-in that casts a valid blocker's shadow. It has fewer faces
// (fewer edges to test for the silhouette, less volume geometry), is itself a valid blocker,
// and lies inside the blocker, so that it never shadows what the blocker would not: not the
// blocker's own lit surface, which a proxy crossing it would speckle with shadow.
#pragma once

#include "geom/adjacency.hpp"
#include "geom/error.hpp"
#include "geom/mesh.hpp"
#include "geom/pieces.hpp"

namespace geom {

struct ProxyOptions {
  double face_ratio = 0.25;     // the faces to keep, as a share of the blocker's
  double max_deviation = 0.01;  // two-sided Hausdorff bound, a fraction of the diagonal
};

struct ShadowProxy {
  Mesh mesh;  // float-exact positions (what a glTF file stores), welded
  EdgeAdjacency adjacency;
  Pieces pieces;
  double deviation = 0.0;  // two-sided Hausdorff distance to the blocker, of its diagonal
};

// Decimates a valid blocker (welded, float positions: what prepare() holds) with OpenMesh to
// about face_ratio of its faces within half of max_deviation, then moves the result inward
// along its vertex normals until it lies inside the blocker (its surface crosses the
// blocker's nowhere and each of its pieces has a point inside), rounds it to float, and
// keeps it only when it is a valid blocker within max_deviation with a quarter fewer faces
// or more. Errors (kUnsupported, the reason): a blocker under 64 faces, no such proxy.
Result<ShadowProxy> make_shadow_proxy(const Mesh& blocker, const ProxyOptions& options = {});

}  // namespace geom
