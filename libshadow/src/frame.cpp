// SPDX-License-Identifier: GPL-3.0-or-later
#include "shadow/frame.hpp"

#include <charconv>
#include <cmath>

#include <glm/matrix.hpp>

#include "geom/framing.hpp"

namespace shadow {
namespace {

// Index of the element called `name` (or with that decimal index); -1 when none.
template <class T>
int find_named(const std::vector<T>& items, const std::string& name) {
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return static_cast<int>(i);
  }
  int index = -1;
  auto [end, ec] = std::from_chars(name.data(), name.data() + name.size(), index);
  if (ec == std::errc() && end == name.data() + name.size() && index >= 0 &&
      static_cast<size_t>(index) < items.size()) {
    return index;
  }
  return -1;
}

template <class T>
std::string names_of(const std::vector<T>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (!out.empty()) out += ", ";
    out += items[i].name.empty() ? std::to_string(i) : "'" + items[i].name + "'";
  }
  return out;
}

}  // namespace

geom::Result<Frame> make_frame(const geom::Scene& scene, const FrameOptions& options) {
  if (options.width < 1 || options.height < 1 || options.width > 16384 || options.height > 16384) {
    return geom::Error{.code = geom::ErrorCode::kUsage,
                       .message = "image size " + std::to_string(options.width) + "x" +
                                  std::to_string(options.height) +
                                  " out of range (1x1 to 16384x16384)"};
  }
  Frame frame;
  frame.width = options.width;
  frame.height = options.height;
  const double aspect = static_cast<double>(options.width) / options.height;
  if (!options.camera.empty()) {
    int index = find_named(scene.cameras, options.camera);
    if (index < 0) {
      return geom::Error{
          .code = geom::ErrorCode::kUsage,
          .message = "no camera '" + options.camera + "' in the scene (cameras: " +
                     (scene.cameras.empty() ? std::string("none") : names_of(scene.cameras)) + ")"};
    }
    frame.camera = scene.cameras[index];
  } else if (!scene.cameras.empty()) {
    frame.camera = scene.cameras.front();
  } else {
    frame.camera = geom::frame_camera(geom::world_bounds(scene), aspect);
  }
  if (!options.light.empty()) {
    int index = find_named(scene.lights, options.light);
    if (index < 0) {
      return geom::Error{
          .code = geom::ErrorCode::kUsage,
          .message = "no light '" + options.light + "' in the scene (lights: " +
                     (scene.lights.empty() ? std::string("none") : names_of(scene.lights)) + ")"};
    }
    frame.light = scene.lights[index];
  } else if (!scene.lights.empty()) {
    frame.light = scene.lights.front();
  } else {
    frame.light = geom::frame_light(geom::world_bounds(scene));
  }
  return frame;
}

glm::dmat4 camera_from_world(const Frame& frame) {
  return glm::inverse(frame.camera.world_from_camera);
}

glm::dmat4 clip_from_camera(const Frame& frame) {
  const double aspect =
      frame.camera.aspect.value_or(static_cast<double>(frame.width) / frame.height);
  // Everitt & Kilgard 2002, "Practical and Robust Stenciled Shadow Volumes", §"infinite
  // projection", reversed (eye_depth.hpp): clip z = znear and w = view depth, so window depth
  // znear / depth runs from 1 at the near plane to 0 at infinity, where w = 0 vertices land
  // exactly, behind every finite surface (no epsilon needed).
  const double znear = frame.camera.znear > 0.0 ? frame.camera.znear : 0.01;
  const double f = 1.0 / std::tan(0.5 * frame.camera.yfov);
  glm::dmat4 m(0.0);
  m[0][0] = f / aspect;
  m[1][1] = f;
  m[2][3] = -1.0;
  m[3][2] = znear;
  return m;
}

glm::dmat4 clip_from_world(const Frame& frame) {
  return clip_from_camera(frame) * camera_from_world(frame);
}

glm::dvec4 light_homogeneous(const geom::Light& light) {
  if (light.kind == geom::LightKind::kDirectional) return glm::dvec4(-light.direction, 0.0);
  return glm::dvec4(light.position, 1.0);
}

}  // namespace shadow
