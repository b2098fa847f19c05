// SPDX-License-Identifier: GPL-3.0-or-later
// The closed parts of a mesh that is not a valid blocker as a whole. Real assets are often
// closed solids but for a few faces elsewhere (a CAD part with one open bolt, a prop with a
// stray sheet): their closed parts can take the volume methods' silhouette path, and only
// the rest needs the triangle-soup volumes (soup_volume.hpp), which cost about twice the fill.
#pragma once

#include <functional>
#include <vector>

#include "geom/face_groups.hpp"
#include "geom/mesh.hpp"

namespace geom {

struct ClosedParts {
  // Each closed (every edge shared by exactly two of its faces, in opposite directions) and
  // outward (positive signed volume: a part oriented inward is reversed), its own vertices.
  std::vector<Mesh> closed;
  Mesh rest;  // every other face, its own vertices (empty when every face is in a part)
};

// Splits a welded mesh (geom::weld: vertices shared by index) into its edge-connected closed
// parts and the rest. A part of zero volume (a sheet doubled back on itself), and one that
// `keep` refuses (for example, one that intersects itself), stays in the rest. Faces with a
// repeated vertex are dropped (they have no area and no edge). Part and rest positions are
// exact copies, so their triangles rasterize on the mesh's own pixels.
ClosedParts split_closed_parts(const Mesh& mesh,
                               const std::function<bool(const Mesh& part)>& keep = {});

// What split_closed_parts decides, without the meshes: each closed part's faces (in face
// order) and whether it was turned outward. A prepared scene stores it, so that the renderer
// cuts the same parts out again without deciding anew (`keep` may be a costly check).
struct ClosedPartFaces {
  FaceGroups parts;
  std::vector<uint8_t> reversed;  // per part: oriented inward in the mesh
};
ClosedPartFaces find_closed_parts(const Mesh& mesh,
                                  const std::function<bool(const Mesh& part)>& keep = {});

// The parts `found` names, cut out of `mesh` and turned as recorded, and the rest: every
// other face with three distinct corners. split_closed_parts(m, keep) is
// cut_closed_parts(m, find_closed_parts(m, keep)). Precondition: found.parts is well formed
// for `mesh` (FaceGroups::well_formed) and found.reversed has one flag per part.
ClosedParts cut_closed_parts(const Mesh& mesh, const ClosedPartFaces& found);

}  // namespace geom
