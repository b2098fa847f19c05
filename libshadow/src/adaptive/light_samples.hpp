// SPDX-License-Identifier: GPL-3.0-or-later
// Where each eye pixel of the frame falls in the light's views, and how fine a depth tile it
// needs: the view-driven half of the adaptive shadow map. A pixel's footprint is the light
// image area its neighbours span (the nearer neighbour on each axis, so that a depth
// discontinuity in the eye view does not make a pixel look huge); the level it wants is the
// first with at least `texels_per_pixel` texels across that footprint (the paper's rule is
// 1: texels no larger than pixels). Pixels whose surface faces away from the light (or lies
// outside a spot's cone) are marked: the map does not decide them. Each sample also carries
// its normal offset (normal offset shadows): a surface point looks up the map half a texel
// off its surface, so that a texel spanning a grazing surface and the edge in front of it (the
// terminators of curved casters, the sides of thin boxes) does not shadow its own surface.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "geom/scene.hpp"
#include "light_view.hpp"
#include "shadow/mask.hpp"

namespace shadow::adaptive {

struct LightSample {
  int face = -1;  // light view; -1: no surface, or outside every view (lit)
  double u = 0.0, v = 0.0;
  double window_depth = 0.0;  // GL [0,1] depth in that view
  int wanted_level = 0;       // the coarsest tree level whose texels fit the footprint
  // Whether the map decides the pixel: its surface faces the light and lies inside a spot's
  // cone (with a little slack either way, so that the GPU's own test never finds a pixel lit
  // that was taken to face away). Elsewhere the mask is "facing away" whatever the map says,
  // so such pixels ask for no tiles and are no shadow boundary's side.
  bool faces_light = false;
  // The lookup's normal offset at the root level, in (u, v, window depth): where the sample
  // moves when its surface point steps off the surface along its normal by half a root
  // texel's width times the sine of the light's incidence. At level L the step is 2^-L of
  // it: half a texel of the tile looked up. Zero where the map does not decide the pixel.
  glm::vec3 root_offset{0.0f};

  // The sample looked up in a tile of `level`: offset by its texel (Tile.depth_at's inputs).
  double u_at(int level) const { return u + std::ldexp(double(root_offset.x), -level); }
  double v_at(int level) const { return v + std::ldexp(double(root_offset.y), -level); }
  double depth_at(int level) const {
    return window_depth + std::ldexp(double(root_offset.z), -level);
  }
};

// One sample per pixel of `surface` (row 0 at the top), for the views of `light`.
std::vector<LightSample> project_samples(const SurfaceBuffer& surface, const LightViews& views,
                                         const geom::Light& light, double texels_per_pixel);

}  // namespace shadow::adaptive
