// SPDX-License-Identifier: GPL-3.0-or-later
#include "shadow/frame.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "geom/framing.hpp"
#include "geom/winding_number.hpp"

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

geom::Error usage(std::string message) {
  return geom::Error{.code = geom::ErrorCode::kUsage, .message = std::move(message)};
}

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The renderer draws in float: a coordinate finite in double but not in float is infinity.
bool fits_float(const glm::dvec3& v) {
  const double limit = std::numeric_limits<float>::max();
  return finite(v) && std::abs(v.x) <= limit && std::abs(v.y) <= limit && std::abs(v.z) <= limit;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

std::string point(const glm::dvec3& v) {
  return "(" + number(v.x) + ", " + number(v.y) + ", " + number(v.z) + ")";
}

std::string camera_name(const geom::Camera& c) {
  return c.name.empty() ? std::string("the camera") : "camera '" + c.name + "'";
}

// What no image can be made from: a view angle, near plane or aspect that projects nothing
// (or everything), a camera or light placed outside float's range.
geom::Status check_view(const geom::Scene& scene, const Frame& frame) {
  const geom::Camera& c = frame.camera;
  const std::string who = camera_name(c);
  if (!(c.yfov > 0.0 && c.yfov < std::numbers::pi)) {
    return usage(who + ": yfov " + number(c.yfov) + " is not an angle in (0, pi)");
  }
  if (!(c.znear > 0.0) || !std::isfinite(c.znear)) {
    return usage(who + ": znear " + number(c.znear) +
                 " must be positive (the near plane of a perspective view)");
  }
  if (c.aspect && !(*c.aspect > 0.0 && std::isfinite(*c.aspect))) {
    return usage(who + ": aspect ratio " + number(*c.aspect) + " must be positive");
  }
  const double det = glm::determinant(glm::dmat3(c.world_from_camera));
  if (!fits_float(glm::dvec3(c.world_from_camera[3])) || !(std::abs(det) > 0.0) ||
      !std::isfinite(det)) {
    return usage(who + ": its transform is singular or beyond the float range");
  }
  const geom::Light& l = frame.light;
  const std::string light = l.name.empty() ? std::string("the light") : "light '" + l.name + "'";
  if (!fits_float(l.position) || !finite(l.direction) || glm::length(l.direction) == 0.0) {
    return usage(light + ": its position or direction is not finite in float");
  }
  const geom::Bounds bounds = geom::world_bounds(scene);
  if (!bounds.empty() && (!fits_float(bounds.min) || !fits_float(bounds.max))) {
    return usage("the scene's coordinates reach beyond the float range the renderer draws in");
  }
  return {};
}

// Where a camera or light placed without a target looks: the centre of the scene's bounds
// (the origin for an empty scene).
glm::dvec3 scene_centre(const geom::Scene& scene) {
  const geom::Bounds bounds = geom::world_bounds(scene);
  return bounds.empty() ? glm::dvec3(0.0) : bounds.center();
}

// +Y, unless the camera looks along it: then the up a level camera has after pitching 90
// degrees down (-Z) or up (+Z).
glm::dvec3 camera_up(const glm::dvec3& forward) {
  const glm::dvec3 f = glm::normalize(forward);
  if (glm::length(glm::cross(f, glm::dvec3(0.0, 1.0, 0.0))) > 1e-6) return {0.0, 1.0, 0.0};
  return {0.0, 0.0, f.y < 0.0 ? -1.0 : 1.0};
}

geom::Status override_camera(const geom::Scene& scene, const FrameOptions& options,
                             geom::Camera& camera) {
  if (!options.camera_position && !options.look_at) return {};
  const glm::dvec3 eye = options.camera_position.value_or(glm::dvec3(camera.world_from_camera[3]));
  const glm::dvec3 target = options.look_at.value_or(scene_centre(scene));
  if (!finite(eye)) return usage("camera position " + point(eye) + " is not finite");
  if (!finite(target)) return usage("look-at point " + point(target) + " is not finite");
  const glm::dvec3 forward = target - eye;
  if (!(glm::length(forward) > 0.0)) {
    return usage("camera position and look-at point are both " + point(eye) +
                 ": the camera has no direction to look in");
  }
  camera.world_from_camera = glm::inverse(glm::lookAt(eye, target, camera_up(forward)));
  return {};
}

// The light's kind in words for an error message: "light 'key' (point)".
std::string light_label(const geom::Light& l) {
  return (l.name.empty() ? std::string("the light") : "light '" + l.name + "'") + " (" +
         geom::light_kind_name(l.kind) + ")";
}

// The overrides given, each finite, a direction nonzero.
geom::Status check_light_overrides(const FrameOptions& options) {
  if (options.light_position && !finite(*options.light_position)) {
    return usage("light position " + point(*options.light_position) + " is not finite");
  }
  if (const std::optional<glm::dvec3>& d = options.light_direction) {
    if (!finite(*d)) return usage("light direction " + point(*d) + " is not finite");
    if (!(glm::length(*d) > 0.0)) return usage("light direction (0, 0, 0) points nowhere");
  }
  return {};
}

// A point or spot light's position: the given one, or the chosen light's unless it is
// directional and has none.
geom::Result<glm::dvec3> light_position(const FrameOptions& options, const geom::Light& chosen,
                                        geom::LightKind kind) {
  if (options.light_position) return *options.light_position;
  if (chosen.kind != geom::LightKind::kDirectional) return chosen.position;
  return usage(std::string("a ") + geom::light_kind_name(kind) +
               " light needs a light position: " + light_label(chosen) + " has none");
}

// Unit direction from `from` toward the scene's centre; nullopt when `from` is the centre.
std::optional<glm::dvec3> toward_centre(const geom::Scene& scene, const glm::dvec3& from) {
  const glm::dvec3 d = scene_centre(scene) - from;
  if (!(glm::length(d) > 0.0) || !finite(glm::normalize(d))) return std::nullopt;
  return glm::normalize(d);
}

geom::Status override_light(const geom::Scene& scene, const FrameOptions& options,
                            geom::Light& light) {
  if (!options.light_kind && !options.light_position && !options.light_direction) return {};
  if (geom::Status valid = check_light_overrides(options); !valid) return valid;
  const geom::Light chosen = light;
  const geom::LightKind kind = options.light_kind.value_or(chosen.kind);
  const char* kind_name = geom::light_kind_name(kind);
  // Named after the chosen light when its kind was kept, so the user sees where it came from.
  const std::string subject =
      options.light_kind ? std::string("a ") + kind_name + " light" : light_label(chosen);
  if (kind == geom::LightKind::kDirectional && options.light_position) {
    return usage(subject + " has no position: a light position needs light kind point or spot");
  }
  if (kind == geom::LightKind::kPoint && options.light_direction) {
    return usage(subject +
                 " shines every way: a light direction needs light kind spot or "
                 "directional");
  }
  light.kind = kind;
  if (kind != geom::LightKind::kDirectional) {
    geom::Result<glm::dvec3> position = light_position(options, chosen, kind);
    if (!position) return position.error();
    light.position = *position;
  }
  if (kind == geom::LightKind::kPoint) return {};
  if (options.light_direction) {
    light.direction = glm::normalize(*options.light_direction);
    return {};
  }
  // A directional light keeps any direction it had (a point light has none: it shines from
  // where it was); a moved spot light turns to the scene, an unmoved one keeps its aim.
  const bool keep = kind == geom::LightKind::kDirectional
                        ? chosen.kind != geom::LightKind::kPoint
                        : chosen.kind == geom::LightKind::kSpot && !options.light_position;
  if (keep) return {};
  if (std::optional<glm::dvec3> aim = toward_centre(scene, light.position)) {
    light.direction = *aim;
  } else if (kind == geom::LightKind::kDirectional) {
    light.direction = glm::dvec3(0.0, -1.0, 0.0);
  } else {
    return usage(std::string("a ") + kind_name + " light at the scene's centre " +
                 point(light.position) + " needs a light direction");
  }
  return {};
}

// Distance from p to triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
double distance_to_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                            const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return glm::length(ap);
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return glm::length(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return glm::length(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  }
  const double denom = 1.0 / (va + vb + vc);
  return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

}  // namespace

std::vector<std::string> frame_warnings(const geom::Scene& scene, const Frame& frame) {
  std::vector<std::string> warnings;
  const bool positional = frame.light.kind != geom::LightKind::kDirectional;
  const glm::dvec3 eye(frame.camera.world_from_camera[3]);
  const geom::Bounds bounds = geom::world_bounds(scene);
  const double tolerance = 1e-6 * glm::length(bounds.max - bounds.min);
  bool on_surface = false;
  for (const geom::Instance& instance : scene.instances) {
    const geom::Mesh world = geom::world_mesh(scene, instance);
    if (world.face_count() == 0) continue;
    const std::string name = "'" + world.name + "' (instance '" + instance.name + "')";
    if (positional && !on_surface) {
      for (size_t f = 0; f < world.face_count() && !on_surface; ++f) {
        const uint32_t* t = &world.indices[3 * f];
        on_surface =
            distance_to_triangle(frame.light.position, world.positions[t[0]], world.positions[t[1]],
                                 world.positions[t[2]]) <= tolerance;
      }
      if (on_surface) {
        warnings.push_back("the light lies on the surface of " + name +
                           ": whether points there are lit is not defined");
      }
    }
    // A closed, outward mesh around both the eye and the light is a solid seen from inside:
    // every face the eye sees faces away from it, and the volume methods count the whole
    // view as inside a blocker (a room must face inward, or be open).
    if (positional && geom::winding_number(world, eye) > 0.5 &&
        geom::winding_number(world, frame.light.position) > 0.5) {
      warnings.push_back("the camera and the light are inside the closed solid " + name +
                         ", which faces outward: shadows inside a solid are not defined "
                         "(model a room with inward faces)");
    }
  }
  return warnings;
}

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
  if (geom::Status camera = override_camera(scene, options, frame.camera); !camera) {
    return camera.error();
  }
  if (geom::Status light = override_light(scene, options, frame.light); !light) {
    return light.error();
  }
  if (geom::Status view = check_view(scene, frame); !view) return view.error();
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

double near_plane_reach(const Frame& frame) {
  const glm::dmat4 projection = clip_from_camera(frame);
  const double znear = projection[3][2];
  const glm::dvec3 eye(frame.camera.world_from_camera[3]);
  double reach = 0.0;
  for (const double x : {-1.0, 1.0}) {
    for (const double y : {-1.0, 1.0}) {
      // The corner's camera-space point: znear deep, through NDC (x, y).
      const glm::dvec4 corner(x * znear / projection[0][0], y * znear / projection[1][1], -znear,
                              1.0);
      reach =
          std::max(reach, glm::length(glm::dvec3(frame.camera.world_from_camera * corner) - eye));
    }
  }
  return reach;
}

glm::dvec4 light_homogeneous(const geom::Light& light) {
  if (light.kind == geom::LightKind::kDirectional) return glm::dvec4(-light.direction, 0.0);
  return glm::dvec4(light.position, 1.0);
}

}  // namespace shadow
