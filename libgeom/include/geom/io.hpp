// SPDX-License-Identifier: GPL-3.0-or-later
// Reading and writing mesh and scene files.
#pragma once

#include <filesystem>

#include "geom/error.hpp"
#include "geom/mesh.hpp"
#include "geom/scene.hpp"

namespace geom {

// Loads .gltf/.glb (tinygltf), .obj, .ply (ascii, binary little and big endian, faces as
// index lists or triangle strips), .off and .stl (ascii and binary), chosen by extension
// (case-insensitive). The mesh readers return the raw soup: every face of the file, with
// vertices as stored (no welding); polygons are fan-triangulated (counted in warnings) and
// nothing is dropped. glTF meshes keep object space, one Mesh per glTF mesh with all of
// its triangle primitives; nodes become instances; KHR_lights_punctual lights and
// perspective cameras are read. OBJ/PLY/OFF/STL give one mesh and one identity instance.
// Strips (PLY "tristrips", glTF TRIANGLE_STRIP) keep their alternating winding; a strip
// triangle that repeats a vertex only joins strips and is skipped (counted in warnings).
// Errors: missing or unreadable file, unknown extension, syntax errors, truncated data,
// indices out of range, faces with fewer than 3 vertices, non-finite coordinates, a file
// with no faces; the Error names the file and where ("line N", "byte N (face K)", ...).
//
// glTF surfaces: NORMAL and TEXCOORD_0 become the mesh's corner attributes (Mesh), each
// primitive's material its faces' material; materials keep the base colour factor and
// texture (with its sampler), metallic/roughness/emissive factors, alpha mode and cutoff,
// doubleSided. A POSITION accessor that several glTF meshes share gives each mesh only the
// vertices its primitives use. LoadOptions says what to read of the images.
enum class ImageData {
  kNone,     // no image is opened or copied: geometry only (check, repair)
  kEncoded,  // the bytes of every image a material uses, checked to be a PNG or JPEG
  kDecoded,  // and their RGBA8 pixels (the renderer)
};
struct LoadOptions {
  ImageData images = ImageData::kNone;
};
// An image that cannot be read or decoded (missing file, URI outside the scene's folder,
// not PNG/JPEG, over 256 MiB or 16384 pixels a side) is a warning naming it, never an
// error: its materials keep their factors.
Result<Scene> load(const std::filesystem::path& path, const LoadOptions& options = {});

// The PNG file's bytes of 8-bit pixels, `channels` (1..4) interleaved per pixel, row 0 the
// top; empty when stb's encoder fails. The one PNG encoder (stb's, beside its decoder):
// shadow::encode_png and the sample scenes' generated textures use it.
std::string encode_png(int width, int height, int channels, const uint8_t* pixels);

// Writes one mesh, format by extension: .obj, .ply (binary little endian), .off, .stl
// (binary), .glb. Written to a temporary beside `path`, then renamed: a failed write
// never leaves a partial file.
Status save_mesh(const Mesh& mesh, const std::filesystem::path& path);

// Whether the file format of `path` stores positions as float32 (.stl, .glb, .gltf): what
// is written there is the mesh rounded to float. .obj, .off and .ply as written here keep
// every double exactly.
bool stores_float_positions(const std::filesystem::path& path);

// Lower-case extension with the dot (".obj"), the key every reader and writer uses.
std::string extension_of(const std::filesystem::path& path);

}  // namespace geom
