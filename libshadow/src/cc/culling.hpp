// SPDX-License-Identifier: GPL-3.0-or-later
// Culling of CC shadow volumes (Lloyd et al. 2004 §3.1, after Govindaraju et al. 2003):
// potential shadow receivers (PSR: boxes visible from the eye, by view-frustum culling and
// occlusion queries against the G-buffer depth) and potential shadow casters (PSC: boxes
// visible from the light, by occlusion queries against the blockers' depth in the light
// view; in the stencil variant only where that view sees a shadowed part of a PSR box).
// Everything works on objects' bounding boxes, one query per object, never per edge.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>

#include "frame_context.hpp"
#include "geom/light_space.hpp"
#include "geom/mesh.hpp"
#include "gl/gl.hpp"

namespace shadow::cc {

// The light view's clip space for culling queries: perspective over `view.window` (point
// and spot lights) or orthographic (directional), GL depth over planar depths [znear, zfar].
glm::dmat4 light_clip_from_world(const geom::LightView& view, double znear, double zfar);

class Culling {
 public:
  // Uploads one box per item (world space) and makes the light-view target (size^2 texels).
  void prepare(std::span<const geom::Bounds> boxes, int light_size);

  // The CPU half of PSR: per item, kOutside when its box lies beyond one side of the view
  // frustum, kVisible when it reaches the near plane (no query can tell then), else kQuery.
  enum Eye : uint8_t { kOutside = 0, kQuery = 1, kVisible = 2 };
  std::vector<uint8_t> frustum_test(const Frame& frame) const;

  // PSR: 1 for each kVisible item and each kQuery item whose box has a fragment that passes
  // LEQUAL against the G-buffer depth (boxes pulled toward the eye by polygon offset, so
  // that a face lying on a visible surface counts). Timed as "cc_eye_queries".
  geom::Result<std::vector<uint8_t>> eye_visible(FrameContext& ctx,
                                                 std::span<const uint8_t> frustum);

  // PSC among `candidates`: 1 for each candidate whose box in `grown` (the items' boxes
  // enlarged by a texel's footprint, so that a box peeking out by less than a texel still
  // covers a texel centre: the paper's "slightly enlarged bounding boxes", §5.1), drawn
  // from the light, passes against the blockers' light-view depth (boxes pulled toward the
  // light). With `psr`
  // non-empty (the stencil variant), the PSR boxes are drawn first, marking the stencil where
  // they lie behind that depth (the shadowed regions of PSR), and a caster passes only
  // over marked texels. Timed as "cc_light_depth" and "cc_light_queries".
  geom::Result<std::vector<uint8_t>> light_visible(FrameContext& ctx,
                                                   const glm::dmat4& light_clip_from_world,
                                                   std::span<const geom::Bounds> grown,
                                                   std::span<const uint8_t> candidates,
                                                   std::span<const uint8_t> psr);

  int light_size() const { return light_size_; }

 private:
  static std::vector<glm::vec4> box_corners(std::span<const geom::Bounds> boxes);
  // Draws the flagged items' boxes from `corners` in one instanced draw with the bound
  // depth-stencil state (cc_boxes.*: each fragment that passes the early tests marks its
  // box, the occlusion query of every box at once; one query per box cost about 30 us of
  // driver time each on llvmpipe). With `read`, returns 1 per marked item (waits for the GPU).
  std::vector<uint8_t> draw_boxes(const gl::Program& program, const gl::Buffer& corners,
                                  std::span<const uint8_t> flagged, bool read);

  std::vector<geom::Bounds> boxes_;
  gl::Buffer corners_;        // 8 per box, an SSBO for cc_boxes.vert
  gl::Buffer grown_corners_;  // light_visible's boxes, rewritten each frame
  gl::Buffer indices_;        // one box's 12 triangles
  gl::Buffer items_;          // the instances' box ids
  gl::Buffer visible_;        // one flag per box
  gl::VertexArray vao_;       // the index buffer only
  int light_size_ = 0;
  gl::Renderbuffer light_depth_;  // DEPTH24_STENCIL8
  gl::Framebuffer light_target_;
};

}  // namespace shadow::cc
