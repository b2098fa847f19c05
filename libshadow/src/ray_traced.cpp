// SPDX-License-Identifier: GPL-3.0-or-later
// The ray-traced reference, the ground truth every other method's mask is compared with:
// Embree 3 shadow rays from every visible surface point. Everything Embree lives in this file.
#include "shadow/ray_traced.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include "geom/error.hpp"

namespace shadow {

float surface_opacity(const geom::Scene& scene, uint32_t material, glm::vec2 uv) {
  if (material >= scene.materials.size()) return 1.0f;
  const geom::Material& m = scene.materials[material];
  if (m.alpha_mode == geom::AlphaMode::kOpaque) return 1.0f;
  double alpha = m.base_color_factor.a;
  const geom::TextureRef& t = m.base_color_texture;
  if (t.image < scene.images.size() && !scene.images[t.image].rgba.empty()) {
    const geom::Image& image = scene.images[t.image];
    auto texel = [](float coord, int size, int wrap) {
      const float scaled = coord * static_cast<float>(size);
      int i = static_cast<int>(std::floor(scaled));
      if (wrap == 33071) return std::clamp(i, 0, size - 1);  // CLAMP_TO_EDGE
      if (wrap == 33648) {                                   // MIRRORED_REPEAT
        const int period = 2 * size;
        i = ((i % period) + period) % period;
        return i < size ? i : period - 1 - i;
      }
      return ((i % size) + size) % size;  // REPEAT
    };
    const int x = texel(uv.x, image.width, t.sampler.wrap_s);
    const int y = texel(uv.y, image.height, t.sampler.wrap_t);  // uv (0, 0): the top left
    alpha *= image.rgba[4 * (static_cast<size_t>(y) * image.width + x) + 3] / 255.0;
  }
  if (m.alpha_mode == geom::AlphaMode::kMask) return alpha >= m.alpha_cutoff ? 1.0f : 0.0f;
  return static_cast<float>(std::clamp(alpha, 0.0, 1.0));
}

namespace rt {

// What the filter functions of one semi-transparent instance read: its faces' materials and
// uvs (world_mesh's), and the scene's materials and images.
struct AlphaGeometry {
  const geom::Scene* scene = nullptr;
  geom::Mesh mesh;
  float opacity(unsigned face, float u, float v) const {
    const glm::vec2 uv = (1.0f - u - v) * mesh.uvs[3 * face] + u * mesh.uvs[3 * face + 1] +
                         v * mesh.uvs[3 * face + 2];
    return surface_opacity(*scene, mesh.material_of(face), uv);
  }
};

// Whether some face of `world` can let light through: only those instances get filters, so
// an opaque scene traces exactly as without them.
bool may_transmit(const geom::Scene& scene, const geom::Mesh& world) {
  if (world.face_materials.empty() || !geom::surface_attributes_consistent(world)) return false;
  for (uint32_t m : world.face_materials) {
    if (m < scene.materials.size() && scene.materials[m].alpha_mode != geom::AlphaMode::kOpaque)
      return true;
  }
  return false;
}

// The context every ray of a scene with filters carries. `base` comes first: Embree hands
// the filters a pointer to it.
struct LayerContext {
  RTCIntersectContext base;
  float transmittance = 1.0f;
  std::vector<RayLayer>* layers = nullptr;  // intersect rays: every semi-transparent hit
  // Occlusion rays: the semi-transparent triangles already counted. A triangle referenced
  // from several BVH leaves (spatial splits) may be reported more than once.
  static constexpr int kSeen = 32;
  uint64_t seen[kSeen];
  int seen_count = 0;

  bool first_time(unsigned geometry, unsigned primitive) {
    const uint64_t key = (uint64_t{geometry} << 32) | primitive;
    for (int i = 0; i < seen_count; ++i) {
      if (seen[i] == key) return false;
    }
    if (seen_count < kSeen) seen[seen_count++] = key;
    return true;
  }
};

// Shared by both filters: each hit of a semi-transparent surface is rejected (the ray goes
// on) after `record` has seen it; an opaque texel's hit stays, and ends or shortens the ray.
template <class Record>
void filter_hits(const RTCFilterFunctionNArguments* args, Record record) {
  const auto* geometry = static_cast<const AlphaGeometry*>(args->geometryUserPtr);
  auto* context = reinterpret_cast<LayerContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned primitive = RTCHitN_primID(args->hit, args->N, i);
    const float opacity = geometry->opacity(primitive, RTCHitN_u(args->hit, args->N, i),
                                            RTCHitN_v(args->hit, args->N, i));
    if (opacity >= 1.0f) continue;
    args->valid[i] = 0;
    if (opacity <= 0.0f) continue;
    record(*context, RayLayer{.t = RTCRayN_tfar(args->ray, args->N, i),
                              .opacity = opacity,
                              .geometry = RTCHitN_geomID(args->hit, args->N, i),
                              .primitive = primitive});
  }
}

void occlusion_filter(const RTCFilterFunctionNArguments* args) {
  filter_hits(args, [](LayerContext& context, const RayLayer& layer) {
    if (context.first_time(layer.geometry, layer.primitive))
      context.transmittance *= 1.0f - layer.opacity;
  });
}

void intersection_filter(const RTCFilterFunctionNArguments* args) {
  filter_hits(args, [](LayerContext& context, const RayLayer& layer) {
    if (context.layers != nullptr) context.layers->push_back(layer);
  });
}

// One Embree device and a committed scene of every instance's world-space triangles, one
// Embree geometry per instance. With `transmit`, the instances that may let light through
// get filter functions (AlphaGeometry), and every ray must carry a LayerContext. Move-only;
// releases both on destruction.
class EmbreeScene {
 public:
  explicit EmbreeScene(const geom::Scene& scene, bool transmit = false) {
    // Robust mode: rays through shared edges and vertices never slip between triangles,
    // which matters for a reference that closed blockers are compared against.
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("Embree: cannot create a device");
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    for (const geom::Instance& instance : scene.instances) {
      geom::Mesh world = geom::world_mesh(scene, instance);
      if (world.face_count() == 0 || world.vertex_count() == 0) continue;
      RTCGeometry geometry = new_geometry(world);
      if (transmit && may_transmit(scene, world)) {
        alpha_.push_back(std::make_unique<AlphaGeometry>(AlphaGeometry{&scene, std::move(world)}));
        rtcSetGeometryUserData(geometry, alpha_.back().get());
        rtcSetGeometryIntersectFilterFunction(geometry, intersection_filter);
        rtcSetGeometryOccludedFilterFunction(geometry, occlusion_filter);
      }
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
        scene_(std::exchange(other.scene_, nullptr)),
        alpha_(std::move(other.alpha_)) {}
  EmbreeScene& operator=(EmbreeScene&& other) noexcept {
    if (this != &other) {
      release();
      device_ = std::exchange(other.device_, nullptr);
      scene_ = std::exchange(other.scene_, nullptr);
      alpha_ = std::move(other.alpha_);
    }
    return *this;
  }

  // The light that passes the open segment origin + t * direction, t in (0, far): 0 when it
  // hits an opaque triangle, else the product of 1 - opacity over the semi-transparent ones.
  float transmittance(const glm::vec3& origin, const glm::vec3& direction, float far) const {
    LayerContext context;
    rtcInitIntersectContext(&context.base);
    RTCRay ray = make_ray(origin, direction, 0.0f, far);
    rtcOccluded1(scene_, &context.base, &ray);
    // Embree marks an occluded ray by setting tfar to -inf.
    return ray.tfar < 0.0f ? 0.0f : context.transmittance;
  }

  // Where p's own surface lies along its normal n: the nearest point of a triangle parallel
  // to it that a ray from p along n or -n meets within `reach`, else p.
  glm::vec3 on_surface(const glm::vec3& p, const glm::vec3& n, float reach) const {
    glm::vec3 out = p;
    float nearest = reach;
    for (const float side : {1.0f, -1.0f}) {
      float t = 0.0f;
      glm::vec3 normal;
      if (!intersect(p, side * n, 0.0f, nearest, t, normal)) continue;
      const float length = glm::length(normal);
      if (!(length > 0.0f) || !(std::abs(glm::dot(normal, n)) >= 0.999f * length)) continue;
      nearest = t;
      out = p + side * t * n;
    }
    return out;
  }

  // The nearest hit in [near, far) that the filters keep: ray parameter and unnormalized
  // geometric normal. `layers`: where the filters record the semi-transparent hits.
  bool intersect(const glm::vec3& origin, const glm::vec3& direction, float near, float far,
                 float& t, glm::vec3& normal, std::vector<RayLayer>* layers = nullptr) const {
    LayerContext context;
    rtcInitIntersectContext(&context.base);
    context.layers = layers;
    RTCRayHit hit;
    hit.ray = make_ray(origin, direction, near, far);
    hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    hit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context.base, &hit);
    if (hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    t = hit.ray.tfar;
    normal = glm::vec3(hit.hit.Ng_x, hit.hit.Ng_y, hit.hit.Ng_z);
    return true;
  }

 private:
  RTCGeometry new_geometry(const geom::Mesh& world) {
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
    return geometry;
  }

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
  std::vector<std::unique_ptr<AlphaGeometry>> alpha_;  // the filters' user data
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

// How far off its plane a G-buffer position may lie, in ULPs of its largest coordinate: on a
// large triangle seen far off and at a slant, the interpolation strays by more than
// kOffsetUlps (measured: OrientationTest's ground with --ground at 1280x1024, its side seen
// as a strip 3 pixels high, shadowed by its own top in 502 pixels that sv-zfail finds lit).
// The shadow ray starts from the plane itself (EmbreeScene::on_surface), found within this
// or kSurfaceSearchScale of the scene's diagonal, the nearer: far from the origin, where a
// ULP is coarse against the geometry, a wider search finds other surfaces (the knot 10,000
// from the origin at 1024 ULPs: its tube's far side).
constexpr float kSurfaceSearchUlps = 256.0f;
constexpr double kSurfaceSearchScale = 1e-3;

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

namespace {

// One shadow ray's setting: the light, and how far origins move off their surfaces.
struct ShadowRays {
  const rt::EmbreeScene& embree;
  const geom::Light& light;
  float offset = 0.0f;
  float search = 0.0f;  // kSurfaceSearchScale of the scene's diagonal
  bool directional = false;
  glm::vec3 light_position{0.0f};
  glm::vec3 light_direction{0.0f};
  float cos_outer = 0.0f;

  // The mask class and the light's visibility at surface point p with normal n.
  std::pair<uint8_t, float> classify(const glm::vec3& p, const glm::vec3& n) const {
    constexpr float kInfinity = std::numeric_limits<float>::infinity();
    glm::vec3 to_light = directional ? -light_direction : light_position - p;
    const float distance = directional ? kInfinity : glm::length(to_light);
    if (!directional) {
      if (!(distance > 0.0f)) return {kMaskLit, 1.0f};  // the light sits on the surface
      to_light /= distance;
    }
    if (glm::dot(n, to_light) <= 0.0f) return {kMaskFacingAway, 0.0f};
    if (light.kind == geom::LightKind::kSpot && glm::dot(-to_light, light_direction) < cos_outer) {
      return {kMaskFacingAway, 0.0f};
    }
    // n faces the light here (the facing test above), as the offset needs.
    const float largest = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    const float reach =
        std::max(offset, std::min(search, largest * rt::kSurfaceSearchUlps * 0x1p-23f));
    const glm::vec3 origin = rt::offset_ray_origin(embree.on_surface(p, n, reach), n, offset);
    // To the light itself for point and spot lights (computed from the moved origin).
    const float far = directional ? kInfinity : glm::length(light_position - origin);
    const glm::vec3 direction = directional ? to_light : (light_position - origin) / far;
    const float visibility = embree.transmittance(origin, direction, far);
    return {visibility < 0.5f ? kMaskShadowed : kMaskLit, visibility};
  }
};

}  // namespace

ShadowTrace trace_shadows(const geom::Scene& scene, const geom::Light& light,
                          const SurfaceBuffer& surface, const RayTraceOptions& options) {
  const size_t pixel_count =
      static_cast<size_t>(surface.width) * static_cast<size_t>(surface.height);
  SHADOWKIT_ASSERT(surface.covered.size() == pixel_count &&
                   surface.position.size() == pixel_count && surface.normal.size() == pixel_count);
  ShadowTrace out;
  out.mask = Mask{.width = surface.width, .height = surface.height};
  out.mask.pixels.assign(pixel_count, kMaskBackground);
  out.visibility = VisibilityImage{.width = surface.width, .height = surface.height};
  out.visibility.values.assign(pixel_count, 0.0f);
  if (pixel_count == 0) return out;

  const rt::EmbreeScene embree(scene, true);
  const geom::Bounds bounds = geom::world_bounds(scene);
  const ShadowRays rays{
      .embree = embree,
      .light = light,
      .offset =
          bounds.empty() ? 0.0f : static_cast<float>(options.offset_scale * bounds.diagonal()),
      .search =
          bounds.empty() ? 0.0f : static_cast<float>(rt::kSurfaceSearchScale * bounds.diagonal()),
      .directional = light.kind == geom::LightKind::kDirectional,
      .light_position = glm::vec3(light.position),
      .light_direction = glm::vec3(glm::normalize(light.direction)),
      .cos_outer = static_cast<float>(std::cos(light.outer_cone))};
  tbb::parallel_for(tbb::blocked_range<int>(0, surface.height),
                    [&](const tbb::blocked_range<int>& rows) {
                      for (int y = rows.begin(); y != rows.end(); ++y) {
                        for (int x = 0; x < surface.width; ++x) {
                          const size_t i = static_cast<size_t>(y) * surface.width + x;
                          if (!surface.covered[i]) continue;
                          std::tie(out.mask.pixels[i], out.visibility.values[i]) =
                              rays.classify(surface.position[i], surface.normal[i]);
                        }
                      }
                    });
  return out;
}

Mask trace_shadow_mask(const geom::Scene& scene, const geom::Light& light,
                       const SurfaceBuffer& surface, const RayTraceOptions& options) {
  return trace_shadows(scene, light, surface, options).mask;
}

LayerTracer::LayerTracer(const geom::Scene& scene)
    : scene_(std::make_unique<rt::EmbreeScene>(scene, true)) {}
LayerTracer::~LayerTracer() = default;
LayerTracer::LayerTracer(LayerTracer&&) noexcept = default;
LayerTracer& LayerTracer::operator=(LayerTracer&&) noexcept = default;

void LayerTracer::layers(const glm::vec3& origin, const glm::vec3& direction, float far,
                         std::vector<RayLayer>& out) const {
  out.clear();
  float t = 0.0f;
  glm::vec3 normal;
  const bool opaque = scene_->intersect(origin, direction, 0.0f, far, t, normal, &out);
  // The filters saw hits beyond the opaque one before Embree found it, and some twice.
  if (opaque) {
    std::erase_if(out, [t](const RayLayer& layer) { return layer.t >= t; });
  }
  std::sort(out.begin(), out.end(), [](const RayLayer& a, const RayLayer& b) {
    return a.t != b.t
               ? a.t < b.t
               : (a.geometry != b.geometry ? a.geometry < b.geometry : a.primitive < b.primitive);
  });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const RayLayer& a, const RayLayer& b) {
                          return a.geometry == b.geometry && a.primitive == b.primitive;
                        }),
            out.end());
  if (opaque) out.push_back({.t = t, .opacity = 1.0f});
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
