// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/scene_writer.hpp"

#include "gltf/glb.hpp"

namespace geom {

Status save_scene(const Scene& scene, const std::filesystem::path& path) {
  Result<gltf::Document> doc = gltf::build_scene_document(scene, path.string());
  if (!doc) return doc.error();
  return gltf::write_document(std::move(doc).value(), path);
}

}  // namespace geom
