// SPDX-License-Identifier: GPL-3.0-or-later
// Writing a whole scene (meshes, instances, lights, cameras) as glTF 2.0.
#pragma once

#include <filesystem>

#include "geom/error.hpp"
#include "geom/scene.hpp"

namespace geom {

// Writes `scene` as glTF 2.0, format by extension: ".glb" (one binary chunk) or ".gltf"
// (JSON with the buffer embedded as a base64 data URI, so the scene stays one file).
// Meshes: one glTF mesh per Mesh, one triangle primitive, POSITION as float VEC3 (the
// doubles are rounded to float) and uint32 indices. Instances: one node each, with the
// matrix (omitted when identity). Lights: nodes with KHR_lights_punctual, translated to
// the position and rotated so that the node's -Z points along `direction`. Cameras:
// nodes with a perspective camera. Written to a temporary beside `path`, then renamed.
// Errors: a mesh without faces, indices out of range, non-finite coordinates, an
// instance matrix that is not translation*rotation*scale, a camera with znear <= 0 or
// zfar <= znear, an unknown extension, an unwritable path.
Status save_scene(const Scene& scene, const std::filesystem::path& path);

}  // namespace geom
