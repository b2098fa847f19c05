// SPDX-License-Identifier: GPL-3.0-or-later
#include "openmesh/decimate.hpp"

#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModHausdorffT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

namespace geom::openmesh {
namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

TriMesh to_openmesh(const Mesh& mesh) {
  TriMesh out;
  std::vector<TriMesh::VertexHandle> handles;
  handles.reserve(mesh.vertex_count());
  for (const glm::dvec3& p : mesh.positions) handles.push_back(out.add_vertex({p.x, p.y, p.z}));
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    out.add_face(handles[mesh.indices[3 * f]], handles[mesh.indices[3 * f + 1]],
                 handles[mesh.indices[3 * f + 2]]);
  }
  return out;
}

Mesh from_openmesh(const TriMesh& mesh, const std::string& name) {
  Mesh out;
  out.name = name;
  for (const TriMesh::VertexHandle v : mesh.vertices()) {
    const TriMesh::Point& p = mesh.point(v);
    out.positions.emplace_back(p[0], p[1], p[2]);
  }
  for (const TriMesh::FaceHandle f : mesh.faces()) {
    for (const TriMesh::VertexHandle v : mesh.fv_range(f)) {
      out.indices.push_back(static_cast<uint32_t>(v.idx()));
    }
  }
  return out;
}

}  // namespace

Mesh decimate(const Mesh& mesh, size_t target_faces, double tolerance,
              std::span<const uint8_t> locked) {
  TriMesh om = to_openmesh(mesh);
  for (size_t v = 0; v < locked.size(); ++v) {
    if (locked[v]) om.status(TriMesh::VertexHandle(static_cast<int>(v))).set_locked(true);
  }
  om.update_face_normals();
  OpenMesh::Decimater::DecimaterT<TriMesh> decimater(om);
  OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
  OpenMesh::Decimater::ModHausdorffT<TriMesh>::Handle hausdorff;
  OpenMesh::Decimater::ModNormalFlippingT<TriMesh>::Handle flipping;
  decimater.add(quadric);
  decimater.add(hausdorff);
  decimater.add(flipping);
  decimater.module(quadric).unset_max_err();  // the order only; the others decide
  decimater.module(hausdorff).set_tolerance(tolerance);
  decimater.module(flipping).set_max_normal_deviation(60.0);
  if (!decimater.initialize()) return mesh;
  decimater.decimate_to_faces(0, target_faces);
  om.garbage_collection();
  return from_openmesh(om, mesh.name);
}

}  // namespace geom::openmesh
