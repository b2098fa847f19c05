// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: a glTF document under construction (JSON + one binary buffer), the scene part
// every writer shares, and the GLB container read/write. Not a public header.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "geom/error.hpp"
#include "geom/scene.hpp"

namespace geom::gltf {

inline constexpr int kArrayBuffer = 34962;
inline constexpr int kElementArrayBuffer = 34963;
inline constexpr int kFloat = 5126;
inline constexpr int kUnsignedInt = 5125;

struct Document {
  nlohmann::json json = nlohmann::json::object();
  std::vector<uint8_t> bin;  // buffer 0
  // Per mesh: the mesh vertex that each written vertex past Mesh::vertex_count() repeats.
  // A vertex whose corners carry different normals or uvs (a seam, once positions are
  // welded) is written once per distinct set, since glTF attributes belong to vertices.
  std::vector<std::vector<uint32_t>> split_vertices;
};

// Appends `bytes` to the buffer, aligned to `align` bytes, and adds a bufferView
// (with `target` when non-zero). Returns the bufferView index.
int add_buffer_view(Document& doc, std::span<const uint8_t> bytes, size_t align, int target);

// The JSON and binary data of `scene` (asset, meshes, accessors, materials, textures,
// samplers, images with their bytes in bufferViews, nodes, lights, cameras, scene 0). The
// float positions and uint32 indices written are what a reader gets back, but for the
// split vertices above. A mesh is written once however many instances place it; each run of
// faces with one material is a primitive, all sharing the mesh's vertex accessors.
Result<Document> build_scene_document(const Scene& scene, const std::string& file);

// Writes .glb or .gltf (buffer as a data URI) by extension, through a temporary + rename.
// Sets buffers[0].byteLength.
Status write_document(Document doc, const std::filesystem::path& path);

// The two chunks of a GLB container, as views into its bytes (bin empty when absent).
struct GlbChunks {
  std::string_view json;
  std::string_view bin;
};

// Splits a GLB container, checking its header and every chunk length against the bytes.
Result<GlbChunks> split_glb(std::string_view bytes, const std::string& file);

// The bytes of a .glb container holding doc's JSON and (when not empty) its buffer as is.
std::string glb_bytes(const Document& doc);

// Reads a .glb container: the JSON chunk parsed, the BIN chunk as bytes. Only for the
// files we write ourselves (prepared scenes); general glTF reading is geom::load.
// parse_glb does the same on bytes already in memory; `file` names them in errors.
Result<Document> read_glb(const std::filesystem::path& path);
Result<Document> parse_glb(std::string_view bytes, const std::string& file);

// Whether the upper 3x4 of m is translation * rotation * scale (orthogonal columns) with
// a last row (0,0,0,1), which glTF requires of node matrices.
bool is_trs(const glm::dmat4& m);

}  // namespace geom::gltf
