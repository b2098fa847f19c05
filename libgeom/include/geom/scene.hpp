// SPDX-License-Identifier: GPL-3.0-or-later
// A loaded scene: meshes in object space, instances placing them in the world, lights, cameras.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "geom/mesh.hpp"

namespace geom {

// One placement of a mesh. world_from_object may mirror (negative determinant); use
// world_mesh() to get triangles in world space with the winding corrected.
struct Instance {
  std::string name;
  uint32_t mesh = 0;
  glm::dmat4 world_from_object{1.0};
};

enum class LightKind { kPoint, kSpot, kDirectional };

// "point", "spot" or "directional": the KHR_lights_punctual type names.
const char* light_kind_name(LightKind kind);

// KHR_lights_punctual semantics. position/direction are in world space; direction is where
// the light shines (the light node's -Z). Cone angles in radians from the axis.
struct Light {
  std::string name;
  LightKind kind = LightKind::kPoint;
  glm::dvec3 position{0.0};
  glm::dvec3 direction{0.0, 0.0, -1.0};
  glm::dvec3 color{1.0};
  double intensity = 1.0;
  double range = 0.0;  // 0: unlimited
  double inner_cone = 0.0;
  double outer_cone = 0.7853981633974483;  // pi/4, the glTF default
};

// A perspective camera looking down its -Z with +Y up (glTF convention).
struct Camera {
  std::string name;
  glm::dmat4 world_from_camera{1.0};
  double yfov = 0.8;  // radians
  double znear = 0.01;
  double zfar = 0.0;             // 0: infinite
  std::optional<double> aspect;  // width / height; the output size decides when absent
};

// An image a material uses. `encoded` holds the file's bytes (PNG or JPEG) when the load
// asked for images (LoadOptions) and they could be read; `rgba` the decoded pixels when it
// asked for them and they decoded. Either may be empty: a material then falls back to its
// factors, with a warning in Scene::warnings naming the file.
struct Image {
  std::string name;
  std::string uri;        // as the scene named it; empty for embedded images
  std::string mime_type;  // "image/png", "image/jpeg"
  std::string encoded;
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, row 0 the top of the image
};

// glTF sampler values (OpenGL enums). A filter of 0 is unset: the viewer chooses.
struct Sampler {
  int mag_filter = 0;
  int min_filter = 0;
  int wrap_s = 10497;  // REPEAT
  int wrap_t = 10497;
  bool operator==(const Sampler&) const = default;
};

inline constexpr uint32_t kNoImage = 0xffffffffu;

struct TextureRef {
  uint32_t image = kNoImage;  // Scene::images index; kNoImage: no texture
  Sampler sampler;
  bool present() const { return image != kNoImage; }
};

enum class AlphaMode { kOpaque, kMask, kBlend };

// glTF 2.0 metallic-roughness material: what the renderer shades with (base colour factor
// times texture, both linear; the texture is sRGB-encoded) and what a writer must keep for
// other viewers to show the same surface. Alpha is loaded and carried, not rendered: every
// triangle is opaque to the shadow methods.
struct Material {
  std::string name;
  glm::dvec4 base_color_factor{1.0};
  TextureRef base_color_texture;
  double metallic_factor = 1.0;
  double roughness_factor = 1.0;
  glm::dvec3 emissive_factor{0.0};
  AlphaMode alpha_mode = AlphaMode::kOpaque;
  double alpha_cutoff = 0.5;
  bool double_sided = false;
};

struct Scene {
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<Light> lights;
  std::vector<Camera> cameras;
  std::vector<Material> materials;  // Mesh::face_materials index these
  std::vector<Image> images;        // TextureRef::image indexes these
  // Things the reader skipped or converted that a user should hear about
  // (non-triangle primitives, polygons triangulated). Never errors.
  std::vector<std::string> warnings;
};

// The instance's triangles in world space; winding is flipped when the transform mirrors,
// so that an outward mesh stays outward. Normals (world space by the inverse transpose,
// renormalized), uvs and face materials come along, their corners swapped with the winding.
Mesh world_mesh(const Scene& scene, const Instance& instance);

// `object` placed by `world_from_object` as world_mesh places an instance's mesh.
Mesh placed(const Mesh& object, const glm::dmat4& world_from_object);

// Bounds of all instances in world space.
Bounds world_bounds(const Scene& scene);

}  // namespace geom
