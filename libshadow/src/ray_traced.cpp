// SPDX-License-Identifier: GPL-3.0-or-later
// The ray-traced reference, the ground truth every other method's mask is compared with:
// Embree 3 shadow rays from every visible surface point. Everything Embree lives in this file.
#include "shadow/ray_traced.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include "geom/error.hpp"

namespace shadow {
namespace rt {

// One Embree device and a committed scene of every instance's world-space triangles, one
// Embree geometry per instance. Move-only; releases both on destruction.
class EmbreeScene {
 public:
  explicit EmbreeScene(const geom::Scene& scene) {
    // Robust mode: rays through shared edges and vertices never slip between triangles,
    // which matters for a reference that closed blockers are compared against.
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("Embree: cannot create a device");
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    for (const geom::Instance& instance : scene.instances) {
      const geom::Mesh world = geom::world_mesh(scene, instance);
      if (world.face_count() == 0 || world.vertex_count() == 0) continue;
      RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* vertices = static_cast<float*>(
          rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                  3 * sizeof(float), world.vertex_count()));
      auto* indices = static_cast<unsigned*>(
          rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                  3 * sizeof(unsigned), world.face_count()));
      if (!vertices || !indices) {
        rtcReleaseGeometry(geometry);
        throw std::runtime_error("Embree: out of memory for " + world.name);
      }
      for (size_t v = 0; v < world.vertex_count(); ++v) {
        for (int c = 0; c < 3; ++c) vertices[3 * v + c] = static_cast<float>(world.positions[v][c]);
      }
      for (size_t i = 0; i < world.indices.size(); ++i) indices[i] = world.indices[i];
      rtcCommitGeometry(geometry);
      rtcAttachGeometry(scene_, geometry);
      rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(scene_);
    const RTCError status = rtcGetDeviceError(device_);
    if (status != RTC_ERROR_NONE) {
      release();
      throw std::runtime_error("Embree: scene build failed (error " + std::to_string(status) + ")");
    }
  }
  ~EmbreeScene() { release(); }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  EmbreeScene(EmbreeScene&& other) noexcept
      : device_(std::exchange(other.device_, nullptr)),
        scene_(std::exchange(other.scene_, nullptr)) {}
  EmbreeScene& operator=(EmbreeScene&& other) noexcept {
    if (this != &other) {
      release();
      device_ = std::exchange(other.device_, nullptr);
      scene_ = std::exchange(other.scene_, nullptr);
    }
    return *this;
  }

  // True when the open segment origin + t * direction, t in (0, far), hits a triangle.
  bool occluded(const glm::vec3& origin, const glm::vec3& direction, float far) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray = make_ray(origin, direction, 0.0f, far);
    rtcOccluded1(scene_, &context, &ray);
    // Embree marks an occluded ray by setting tfar to -inf.
    return ray.tfar < 0.0f;
  }

  // The nearest hit in [near, far): ray parameter and unnormalized geometric normal.
  bool intersect(const glm::vec3& origin, const glm::vec3& direction, float near, float far,
                 float& t, glm::vec3& normal) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit hit;
    hit.ray = make_ray(origin, direction, near, far);
    hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    hit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context, &hit);
    if (hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    t = hit.ray.tfar;
    normal = glm::vec3(hit.hit.Ng_x, hit.hit.Ng_y, hit.hit.Ng_z);
    return true;
  }

 private:
  static RTCRay make_ray(const glm::vec3& origin, const glm::vec3& direction, float near,
                         float far) {
    RTCRay ray;
    ray.org_x = origin.x, ray.org_y = origin.y, ray.org_z = origin.z;
    ray.dir_x = direction.x, ray.dir_y = direction.y, ray.dir_z = direction.z;
    ray.tnear = near;
    ray.tfar = far;
    ray.time = 0.0f;
    ray.mask = 0xffffffffu;
    ray.id = 0;
    ray.flags = 0;
    return ray;
  }

  void release() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
    scene_ = nullptr;
    device_ = nullptr;
  }

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

// How far a shadow ray's origin moves off its surface, in units in the last place of each
// coordinate. A G-buffer position is the GPU's float interpolation of float vertices, off the
// true plane by a few ULPs of its coordinates: a scene far from the origin (coordinates near
// 10,000, one ULP 0.001) needs a move that grows with them, where a fixed fraction of the
// scene's size shadowed every lit face with acne. Measured on the `rt` method at 160x120, a
// hand-built scene and the knot 10,000 from the origin, pixels of acne of 19,200: the fixed
// offset alone 7,383 and 5,402; 1 ULP 2,436 and 2,912; 4 ULPs 10 and 20; 8 ULPs 0 and 5; 16
// none. Much more starts rays past thin blockers (a cubes view lost 56 shadowed pixels at 128).
constexpr int kOffsetUlps = 16;

// Wachter and Binder, "A Fast and Robust Method for Avoiding Self-Intersection" (Ray Tracing
// Gems, 2019, ch. 6): p moved along the unit geometric normal n (on the light's side), each
// coordinate by kOffsetUlps * n[c] ULPs by stepping its integer representation, or by
// epsilon * n[c] where that moves further. The second is the paper's absolute offset near
// the origin, where ULPs vanish; below `small` it always moves further, and the integer
// step, which would cross zero or step denormals there, is not taken.
glm::vec3 offset_ray_origin(const glm::vec3& p, const glm::vec3& n, float epsilon) {
  const float small = epsilon * static_cast<float>(1 << 23) / kOffsetUlps;
  glm::vec3 out;
  for (int c = 0; c < 3; ++c) {
    const float moved = p[c] + epsilon * n[c];
    if (!(std::abs(p[c]) >= small) || !std::isnormal(p[c])) {
      out[c] = moved;
      continue;
    }
    const auto ulps = static_cast<int32_t>(static_cast<float>(kOffsetUlps) * n[c]);
    const int32_t bits = std::bit_cast<int32_t>(p[c]);
    const float stepped = std::bit_cast<float>(p[c] < 0.0f ? bits - ulps : bits + ulps);
    out[c] = n[c] > 0.0f ? std::max(moved, stepped) : std::min(moved, stepped);
  }
  return out;
}

}  // namespace rt

Mask trace_shadow_mask(const geom::Scene& scene, const geom::Light& light,
                       const SurfaceBuffer& surface, const RayTraceOptions& options) {
  const size_t pixel_count =
      static_cast<size_t>(surface.width) * static_cast<size_t>(surface.height);
  SHADOWKIT_ASSERT(surface.covered.size() == pixel_count &&
                   surface.position.size() == pixel_count && surface.normal.size() == pixel_count);
  Mask mask{.width = surface.width, .height = surface.height};
  mask.pixels.assign(pixel_count, kMaskBackground);
  if (pixel_count == 0) return mask;

  const rt::EmbreeScene embree(scene);
  const geom::Bounds bounds = geom::world_bounds(scene);
  const float offset =
      bounds.empty() ? 0.0f : static_cast<float>(options.offset_scale * bounds.diagonal());
  const bool directional = light.kind == geom::LightKind::kDirectional;
  const glm::vec3 light_position(light.position);
  const glm::vec3 light_direction(glm::normalize(light.direction));
  const float cos_outer = static_cast<float>(std::cos(light.outer_cone));
  constexpr float kInfinity = std::numeric_limits<float>::infinity();

  tbb::parallel_for(
      tbb::blocked_range<int>(0, surface.height), [&](const tbb::blocked_range<int>& rows) {
        for (int y = rows.begin(); y != rows.end(); ++y) {
          for (int x = 0; x < surface.width; ++x) {
            const size_t i = static_cast<size_t>(y) * surface.width + x;
            if (!surface.covered[i]) continue;
            const glm::vec3 p = surface.position[i];
            const glm::vec3 n = surface.normal[i];
            glm::vec3 to_light = directional ? -light_direction : light_position - p;
            const float distance = directional ? kInfinity : glm::length(to_light);
            if (!directional) {
              if (!(distance > 0.0f)) {  // the light sits on the surface: call it lit
                mask.pixels[i] = kMaskLit;
                continue;
              }
              to_light /= distance;
            }
            if (glm::dot(n, to_light) <= 0.0f) {
              mask.pixels[i] = kMaskFacingAway;
              continue;
            }
            if (light.kind == geom::LightKind::kSpot &&
                glm::dot(-to_light, light_direction) < cos_outer) {
              mask.pixels[i] = kMaskFacingAway;
              continue;
            }
            // n faces the light here (the facing test above), as the offset needs.
            const glm::vec3 origin = rt::offset_ray_origin(p, n, offset);
            // To the light itself for point and spot lights (computed from the moved origin).
            const float far = directional ? kInfinity : glm::length(light_position - origin);
            const glm::vec3 direction = directional ? to_light : (light_position - origin) / far;
            mask.pixels[i] = embree.occluded(origin, direction, far) ? kMaskShadowed : kMaskLit;
          }
        }
      });
  return mask;
}

SurfaceBuffer trace_primary(const geom::Scene& scene, const geom::Camera& camera, int width,
                            int height) {
  SHADOWKIT_ASSERT(width >= 0 && height >= 0);
  SurfaceBuffer surface{.width = width, .height = height};
  const size_t pixel_count = static_cast<size_t>(width) * static_cast<size_t>(height);
  surface.covered.assign(pixel_count, 0);
  surface.position.assign(pixel_count, glm::vec3(0.0f));
  surface.normal.assign(pixel_count, glm::vec3(0.0f));
  if (pixel_count == 0) return surface;

  const rt::EmbreeScene embree(scene);
  const double aspect = camera.aspect.value_or(static_cast<double>(width) / height);
  const double tan_half = std::tan(camera.yfov * 0.5);
  const glm::dmat3 rotation(camera.world_from_camera);
  const glm::vec3 eye(camera.world_from_camera[3]);
  // The camera-space direction has z = -1, so the ray parameter is the view depth and the
  // near and far planes are plain bounds on t, as in the rasterizer's clip space.
  const float near = static_cast<float>(camera.znear);
  const float far =
      camera.zfar > 0.0 ? static_cast<float>(camera.zfar) : std::numeric_limits<float>::infinity();

  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const double ndc_y = 1.0 - 2.0 * (y + 0.5) / height;
      for (int x = 0; x < width; ++x) {
        const double ndc_x = 2.0 * (x + 0.5) / width - 1.0;
        const glm::vec3 direction(rotation *
                                  glm::dvec3(ndc_x * tan_half * aspect, ndc_y * tan_half, -1.0));
        float t = 0.0f;
        glm::vec3 normal;
        if (!embree.intersect(eye, direction, near, far, t, normal)) continue;
        const float length = glm::length(normal);
        if (!(length > 0.0f)) continue;  // a degenerate triangle: no usable normal, skip it
        normal /= length;
        if (glm::dot(normal, direction) > 0.0f) normal = -normal;
        const size_t i = static_cast<size_t>(y) * width + x;
        surface.covered[i] = 1;
        surface.position[i] = eye + direction * t;
        surface.normal[i] = normal;
      }
    }
  });
  return surface;
}

}  // namespace shadow
