// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to libgeom/src/io: one reader and one writer per format, shared by io.cpp.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "geom/error.hpp"
#include "geom/io.hpp"
#include "geom/mesh.hpp"
#include "geom/scene.hpp"

namespace geom::io {

// The whole file in memory. Text readers rely on the trailing '\0' that std::string keeps
// past size(), so a scan can stop on it without a bounds check per character.
Result<std::string> read_file(const std::filesystem::path& path);

// Readers take the bytes of the file and its path (for messages); they return the raw soup.
Result<Scene> read_obj(std::string_view data, const std::string& file);
Result<Scene> read_ply(std::string_view data, const std::string& file);
Result<Scene> read_off(std::string_view data, const std::string& file);
Result<Scene> read_stl(std::string_view data, const std::string& file);
Result<Scene> read_gltf(const std::filesystem::path& path, const LoadOptions& options);

// Reads (and with ImageData::kDecoded decodes) the images of `scene` that its materials use,
// from `embedded` (index -> bytes of bufferView and data-URI images) or from files beside
// `path`; what fails is a warning, and the image stays empty.
void read_used_images(Scene& scene, const std::map<int, std::string>& embedded,
                      const std::filesystem::path& path, ImageData what);

// Writers produce the file's bytes (text or binary); the glb writer writes `path` itself.
std::string write_obj(const Mesh& mesh);
std::string write_ply(const Mesh& mesh);
std::string write_off(const Mesh& mesh);
std::string write_stl(const Mesh& mesh);
Status write_glb(const Mesh& mesh, const std::filesystem::path& path);

// glTF nests a few levels (extras and extensions a few more); the recursive parsers
// (tinygltf's conversion, nlohmann's dump) overflow the stack on deeply nested text, so
// every JSON text is checked against this bound before any of them sees it.
inline constexpr size_t kMaxJsonDepth = 64;
Status check_json_depth(std::string_view json, const std::string& file,
                        size_t limit = kMaxJsonDepth);

// Wraps a finished single mesh as the one-mesh, one-identity-instance scene of OBJ/PLY/OFF/STL.
Scene single_mesh_scene(Mesh mesh, const std::string& file);

inline Error make_error(ErrorCode code, const std::string& file, std::string location,
                        std::string message) {
  return Error{code, std::move(message), file, std::move(location)};
}

// The error of a mesh file that holds no face (OBJ, PLY: their readers know no more).
inline Error no_faces_error(const Mesh& mesh, const std::string& file) {
  return make_error(ErrorCode::kEmpty, file, "",
                    mesh.positions.empty()
                        ? "no vertices and no faces"
                        : "no faces (" + std::to_string(mesh.positions.size()) + " vertices only)");
}

// "line N" for the byte at `offset`: lines are counted only when an error is reported, so
// the hot loops never track them.
inline std::string line_of(std::string_view data, size_t offset) {
  size_t line = 1;
  const size_t end = offset < data.size() ? offset : data.size();
  for (size_t i = 0; i < end; ++i) line += data[i] == '\n';
  return "line " + std::to_string(line);
}

// Fan-triangulation notice for Scene::warnings; empty when nothing was split.
inline std::string polygon_warning(size_t polygon_count, size_t triangle_count) {
  if (polygon_count == 0) return {};
  return std::to_string(polygon_count) +
         " polygons with more than 3 vertices fan-triangulated into " +
         std::to_string(triangle_count) + " triangles";
}

}  // namespace geom::io
