// SPDX-License-Identifier: GPL-3.0-or-later
// Shadow masks: the per-pixel classification every method produces and every test compares.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace shadow {

// Values of the 8-bit grey mask PNG, spaced so that the classes stay apart in a viewer and
// survive any lossless conversion.
enum MaskValue : uint8_t {
  kMaskBackground = 0,   // no geometry at this pixel
  kMaskFacingAway = 64,  // the surface faces away from the light, or lies outside a spot cone
  kMaskShadowed = 128,   // faces the light but is occluded
  kMaskLit = 255,
};

// What the eye sees at each pixel centre, in world space: the primary visibility that every
// method shares. Row 0 is the TOP row of the image (the PNG convention); pixel (x, y) is
// index y * width + x and its centre is at (x + 0.5, y + 0.5) in window coordinates
// measured from the top-left. `normal` is the geometric (face) normal of the visible
// triangle, pointing to the side the eye sees (so dot(normal, eye - position) >= 0).
struct SurfaceBuffer {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> covered;     // 1 where geometry is visible
  std::vector<glm::vec3> position;  // world-space surface point
  std::vector<glm::vec3> normal;    // unit geometric normal, facing the eye
};

// A mask image, row 0 at the top, one MaskValue per pixel.
struct Mask {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;
};

// The light's visibility at each pixel's surface point, row 0 at the top: the fraction of the
// light that reaches it, 1 lit, 0 fully shadowed, in between behind semi-transparent casters
// (rt's transmittance, dsm's visibility functions) or where a filter blends (sm's PCF). 0 where
// the mask is background or facing away. The mask is this thresholded: shadowed below 0.5.
struct VisibilityImage {
  int width = 0;
  int height = 0;
  std::vector<float> values;
};

// How far two visibility images are apart, over all their pixels.
struct VisibilityError {
  size_t pixel_count = 0;
  double rms = 0.0;  // root mean square of the differences
  double max = 0.0;  // the largest absolute difference
};

// Precondition: equal sizes.
VisibilityError visibility_error(const VisibilityImage& a, const VisibilityImage& b);

}  // namespace shadow
