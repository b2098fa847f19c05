// SPDX-License-Identifier: GPL-3.0-or-later
// Format dispatch for geom::load and geom::save_mesh, whole-file reads and atomic writes.
#include "geom/io.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <system_error>

#include <unistd.h>

#include "io/io_internal.hpp"

namespace geom {
namespace io {

Result<std::string> read_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return make_error(ErrorCode::kIo, file, "",
                      std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  }
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) return make_error(ErrorCode::kIo, file, "", "cannot open for reading");
  std::string data;
  // Read in chunks rather than trusting the size reported up front (files may change or be
  // pipes); the reserve is only a hint.
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) data.reserve(static_cast<size_t>(size));
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return make_error(ErrorCode::kIo, file, "", "read error");
  return data;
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

Result<Scene> load(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string ext = extension_of(path);
  if (ext == ".gltf" || ext == ".glb") {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      return io::make_error(ErrorCode::kIo, file, "", "no such file");
    }
    return io::read_gltf(path);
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

  // Beside the target so that the rename stays on one file system and is atomic.
  std::filesystem::path tmp = path;
  tmp += ".tmp" + std::to_string(::getpid());
  std::error_code ec;
  if (ext == ".glb") {
    Status status = io::write_glb(mesh, tmp, file);
    if (!status) {
      std::filesystem::remove(tmp, ec);
      return status;
    }
  } else {
    std::string bytes;
    if (ext == ".obj") bytes = io::write_obj(mesh);
    if (ext == ".ply") bytes = io::write_ply(mesh);
    if (ext == ".off") bytes = io::write_off(mesh);
    if (ext == ".stl") bytes = io::write_stl(mesh);
    std::FILE* f = std::fopen(tmp.string().c_str(), "wb");
    if (!f) return io::make_error(ErrorCode::kIo, file, "", "cannot create " + tmp.string());
    const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!wrote || !closed) {
      std::filesystem::remove(tmp, ec);
      return io::make_error(ErrorCode::kIo, file, "", "write failed (disk full?)");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return io::make_error(ErrorCode::kIo, file, "",
                          "cannot rename temporary file: " + ec.message());
  }
  return {};
}

}  // namespace geom
