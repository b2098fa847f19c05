// SPDX-License-Identifier: GPL-3.0-or-later
// The ray-traced reference (Embree 3): exact shadow rays from each visible surface point,
// the ground truth every other method's mask is compared with. No Embree types here.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "geom/scene.hpp"
#include "shadow/mask.hpp"

namespace shadow {
namespace rt {
class EmbreeScene;
}

struct RayTraceOptions {
  // Shadow rays start at the surface point moved along its normal (toward the light side,
  // the side the eye sees) by offset_scale * the diagonal of the scene's world bounds, so
  // that a surface never shadows itself through rounding. 1e-4 of the diagonal is about
  // 1/10 of a pixel's footprint at 1024 pixels across the scene and well under any gap
  // between the sample scenes' parts; surfaces from a depth buffer may need more. Far from
  // the origin the move is at least a fixed number of float ULPs of each coordinate instead
  // (Wachter and Binder 2019), so that rounding there cannot self-shadow either.
  double offset_scale = 1e-4;
};

// Classifies every pixel of `surface` for `light` (world space):
//   not covered                                  -> kMaskBackground (0)
//   dot(normal, to_light) <= 0, or outside a spot light's outer cone -> kMaskFacingAway (64)
//   the shadow ray hits any triangle of `scene`  -> kMaskShadowed (128)
//   otherwise                                    -> kMaskLit (255)
// Point and spot rays end at the light's position; directional rays go toward -direction
// without end. Every instance's world triangles block (geom::world_mesh); valid blocker or
// not does not matter to a ray. Light range and intensity are ignored (hard shadows).
// Runs in parallel over rows (TBB). Precondition: the surface's arrays have width*height
// entries.
Mask trace_shadow_mask(const geom::Scene& scene, const geom::Light& light,
                       const SurfaceBuffer& surface, const RayTraceOptions& options = {});

// How much of the light a surface stops, 0..1, at texture coordinates `uv` of a face with
// `material` (a scene.materials index, or geom::kNoMaterial): 1 for OPAQUE materials and
// faces without one; baseColorFactor's alpha times the base colour texture's alpha (nearest
// texel, the sampler's wrap) for BLEND; that thresholded by alphaCutoff (1 at or above) for
// MASK. A texture without decoded pixels counts as alpha 1.
float surface_opacity(const geom::Scene& scene, uint32_t material, glm::vec2 uv);

// The mask and the light's visibility, from shadow rays that pass through semi-transparent
// surfaces (surface_opacity below 1, through Embree filter functions) and multiply the light
// by 1 - opacity for each: the transmittance. An opaque hit gives 0. The mask classes are
// trace_shadow_mask's, shadowed where the visibility is below 0.5, so that a scene without
// BLEND or MASK materials gets exactly trace_shadow_mask's mask (its geometry has no filter).
// `scene` needs its materials and images (decoded) for the alpha; meshes without face
// materials or uvs are opaque. Each semi-transparent triangle counts once per ray.
struct ShadowTrace {
  Mask mask;
  VisibilityImage visibility;
};
ShadowTrace trace_shadows(const geom::Scene& scene, const geom::Light& light,
                          const SurfaceBuffer& surface, const RayTraceOptions& options = {});

// One surface a light ray passes: ray parameter, opacity (surface_opacity), and which
// triangle (the Embree geometry, one per instance, and the face).
struct RayLayer {
  float t = 0.0f;
  float opacity = 1.0f;
  uint32_t geometry = 0;
  uint32_t primitive = 0;
};

// Every surface along rays through a scene (the deep shadow map's samples): built once,
// queried from many threads at once. Move-only.
class LayerTracer {
 public:
  // Errors as trace_shadow_mask's Embree scene: a std::runtime_error when Embree fails.
  explicit LayerTracer(const geom::Scene& scene);
  ~LayerTracer();
  LayerTracer(LayerTracer&&) noexcept;
  LayerTracer& operator=(LayerTracer&&) noexcept;

  // The surfaces that origin + t * direction, t in (0, far), passes, nearest first, up to and
  // including the first opaque one (opacity 1; none when the ray escapes), into `out`
  // (cleared first; reused as scratch). Surfaces of opacity 0 are left out.
  void layers(const glm::vec3& origin, const glm::vec3& direction, float far,
              std::vector<RayLayer>& out) const;

 private:
  std::unique_ptr<rt::EmbreeScene> scene_;
};

// Primary visibility by ray casting, in the image conventions every mask shares: the ray of
// pixel (x, y) passes through its centre (x + 0.5, y + 0.5) from the top-left, the camera
// looks down its -Z with +Y up, row 0 is the top; the vertical field of view is yfov and
// the aspect is camera.aspect or width / height. Hits nearer than znear (view depth) are
// skipped, like the rasterizer's near plane; zfar = 0 means no far limit. The normal is
// the hit triangle's unit geometric normal turned toward the eye. Runs in parallel.
SurfaceBuffer trace_primary(const geom::Scene& scene, const geom::Camera& camera, int width,
                            int height);

}  // namespace shadow
