// SPDX-License-Identifier: GPL-3.0-or-later
// Format dispatch for geom::load and geom::save_mesh, whole-file reads and atomic writes.
#include "geom/io.hpp"

#include "geom/files.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <system_error>

#include "io/io_internal.hpp"

namespace geom {
namespace io {

Result<std::string> read_file(const std::filesystem::path& path) {
  return read_whole_file(path);
}

Scene single_mesh_scene(Mesh mesh, const std::string& file) {
  Scene scene;
  mesh.name = std::filesystem::path(file).stem().string();
  Instance instance;
  instance.name = mesh.name;
  instance.mesh = 0;
  scene.meshes.push_back(std::move(mesh));
  scene.instances.push_back(std::move(instance));
  return scene;
}

}  // namespace io

std::string extension_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Result<Scene> load(const std::filesystem::path& path, const LoadOptions& options) {
  const std::string file = path.string();
  const std::string ext = extension_of(path);
  if (ext == ".gltf" || ext == ".glb") {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      return io::make_error(ErrorCode::kIo, file, "", "no such file");
    }
    return io::read_gltf(path, options);
  }
  using Reader = Result<Scene> (*)(std::string_view, const std::string&);
  Reader reader = nullptr;
  if (ext == ".obj") reader = io::read_obj;
  if (ext == ".ply") reader = io::read_ply;
  if (ext == ".off") reader = io::read_off;
  if (ext == ".stl") reader = io::read_stl;
  if (!reader) {
    return io::make_error(
        ErrorCode::kUnsupported, file, "",
        "unknown extension '" + ext + "' (expected .gltf, .glb, .obj, .ply, .off, .stl)");
  }
  auto data = io::read_file(path);
  if (!data) return data.error();
  if (data->empty()) return io::make_error(ErrorCode::kEmpty, file, "", "empty file");
  return reader(*data, file);
}

Status save_mesh(const Mesh& mesh, const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string ext = extension_of(path);
  if (ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".stl" && ext != ".glb") {
    return io::make_error(ErrorCode::kUnsupported, file, "",
                          "cannot write '" + ext + "' (expected .obj, .ply, .off, .stl, .glb)");
  }
  if (mesh.indices.size() % 3 != 0) {
    return io::make_error(ErrorCode::kInvalidMesh, file, "", "index count is not a multiple of 3");
  }
  if (mesh.indices.empty()) {
    // Every reader rejects a file without faces, so writing one would make a file we refuse.
    return io::make_error(ErrorCode::kEmpty, file, "", "mesh has no faces");
  }
  const size_t vertex_count = mesh.positions.size();
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= vertex_count) {
      return io::make_error(ErrorCode::kInvalidMesh, file, "face " + std::to_string(i / 3),
                            "vertex index " + std::to_string(mesh.indices[i]) + " out of range (" +
                                std::to_string(vertex_count) + " vertices)");
    }
  }

  if (ext == ".glb") return io::write_glb(mesh, path);
  std::string bytes;
  if (ext == ".obj") bytes = io::write_obj(mesh);
  if (ext == ".ply") bytes = io::write_ply(mesh);
  if (ext == ".off") bytes = io::write_off(mesh);
  if (ext == ".stl") bytes = io::write_stl(mesh);
  return write_whole_file(path, bytes);
}

}  // namespace geom
