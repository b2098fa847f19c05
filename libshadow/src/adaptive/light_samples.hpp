// SPDX-License-Identifier: GPL-3.0-or-later
// Where each eye pixel of the frame falls in the light's views, and how fine a depth tile it
// needs: the view-driven half of the adaptive shadow map. A pixel's footprint is the light
// image area its neighbours span (the nearer neighbour on each axis, so that a depth
// discontinuity in the eye view does not make a pixel look huge); the level it wants is the
// first with at least `texels_per_pixel` texels across that footprint (the paper's rule is
// 1: texels no larger than pixels).
#pragma once

#include <cstdint>
#include <vector>

#include "geom/scene.hpp"
#include "light_view.hpp"
#include "shadow/mask.hpp"

namespace shadow::adaptive {

struct LightSample {
  int face = -1;  // light view; -1: no surface, or outside every view (lit)
  double u = 0.0, v = 0.0;
  double window_depth = 0.0;  // GL [0,1] depth in that view
  int wanted_level = 0;       // the coarsest tree level whose texels fit the footprint
};

// One sample per pixel of `surface` (row 0 at the top), for the views of `light`.
std::vector<LightSample> project_samples(const SurfaceBuffer& surface, const LightViews& views,
                                         const geom::Light& light, double texels_per_pixel);

}  // namespace shadow::adaptive
