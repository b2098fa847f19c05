// SPDX-License-Identifier: GPL-3.0-or-later
// Discrete clamping of CC shadow volumes (Lloyd et al. 2004 §3.2.2, with §3.2.3's
// conservative variant): k slicing planes through the eye, facing the light, split the view
// frustum into strips of equal width on the image; one GPU pass finds, per caster, the slices
// that hold a visible receiver point inside the caster's shadow region, and the caster's
// volume is then clamped to the wedge between the first and the last occupied slice's
// planes (sides projected onto the planes with M = c (x) p - (p.c) I, cc/volumes.cpp). The
// paper draws no caps there, since they lie in planes through the eye; here the planes are
// moved off the eye by the padding and the caps kept (cc/pipeline.cpp kSliceOffset: ends
// exactly on such planes left isolated wrong pixels).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec4.hpp>

#include "cc/volumes.hpp"
#include "frame_context.hpp"
#include "geom/error.hpp"
#include "geom/light_space.hpp"
#include "gl/gl.hpp"

namespace shadow::cc {

// The slicing planes of one frame: plane k (k = 0..count) is the world plane whose image is
// the line dot(direction, ndc) = s0 + k ds; slice k lies between planes k and k + 1.
struct Slicing {
  int count = 0;
  glm::dvec2 direction{1.0, 0.0};  // NDC, unit
  double s0 = -1.0;
  double ds = 2.0;
  std::vector<glm::dvec4> planes;  // world, count + 1, positive on the side of larger s
};

// Planes through the eye facing the light: strips perpendicular to the light's image
// direction (the direction in which shadows run across the image), covering the NDC square.
Slicing make_slicing(const glm::dmat4& clip_from_world, glm::dvec4 light_world, int count);

struct SliceQuery {
  // The light's views (1, or a point light's 6 cube faces) and each caster's view; empty
  // view_of: view 0 for all.
  std::span<const geom::LightView> views;
  std::span<const int> view_of;
  std::span<const geom::LightSpaceBox> light_boxes;  // per caster, in its own view
  std::span<const uint8_t> candidates;               // per caster
  // Per caster, a light depth (in its view) beyond every receiver in its volume.
  std::span<const double> far_depths;
  double depth_margin = 0.0;  // world units
};

// Occupied slices per caster (flags[caster * count + slice]), by one compute pass over the
// G-buffer positions (shaders/cc_slices.comp): each pixel tests the casters that a grid
// over the light's image lists at its point. The paper's occlusion queries rasterize one
// region per caster; per pixel the work is the casters near the point, not the regions'
// screen area (measured: corridor close 1280x1024, 2396 ms rasterized -> see the note).
// Timed as "cc_slice_queries".
class SliceQueries {
 public:
  void prepare(size_t caster_count, int slices);
  geom::Result<std::vector<uint8_t>> occupied(FrameContext& ctx, const Slicing& slicing,
                                              const SliceQuery& query);

 private:
  size_t caster_count_ = 0;
  int slices_ = 0;
  gl::Buffer regions_;  // 2 vec4 per caster
  gl::Buffer flags_;
};

// The wedge of the occupied slices in `flags` (one caster's `count` flags); none when no
// slice is occupied (the caster casts no visible shadow) or when every slice is.
Wedge occupied_wedge(const Slicing& slicing, std::span<const uint8_t> flags);

}  // namespace shadow::cc
