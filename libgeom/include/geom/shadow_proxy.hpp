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
// about face_ratio of its faces within 0.4 max_deviation, then pushes the result inward along
// its vertex normals, a little everywhere and then round after round where its faces still
// cross the blocker's, each vertex with its own step (halved where the push would drive a
// thin part, a finger or an ear, through itself), until it lies inside the blocker (no
// crossing, each piece with a point inside), rounded to float. Where it cannot get inside,
// the next try keeps the blocker's own vertices there (locked against decimation); where
// the push strays beyond max_deviation, the next decimates more finely. It is kept only when
// it is then a valid blocker within max_deviation with a quarter fewer faces or more.
// Errors (kUnsupported, the reason): a blocker under 64 faces, no such proxy after a few
// tries.
Result<ShadowProxy> make_shadow_proxy(const Mesh& blocker, const ProxyOptions& options = {});

}  // namespace geom
