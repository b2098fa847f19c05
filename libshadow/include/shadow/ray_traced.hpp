// SPDX-License-Identifier: GPL-3.0-or-later
// The ray-traced reference (Embree 3): exact shadow rays from each visible surface point,
// the ground truth every other method's mask is compared with. No Embree types here.
#pragma once

#include "geom/scene.hpp"
#include "shadow/mask.hpp"

namespace shadow {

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

// Primary visibility by ray casting, in the image conventions every mask shares: the ray of
// pixel (x, y) passes through its centre (x + 0.5, y + 0.5) from the top-left, the camera
// looks down its -Z with +Y up, row 0 is the top; the vertical field of view is yfov and
// the aspect is camera.aspect or width / height. Hits nearer than znear (view depth) are
// skipped, like the rasterizer's near plane; zfar = 0 means no far limit. The normal is
// the hit triangle's unit geometric normal turned toward the eye. Runs in parallel.
SurfaceBuffer trace_primary(const geom::Scene& scene, const geom::Camera& camera, int width,
                            int height);

}  // namespace shadow
