// SPDX-License-Identifier: GPL-3.0-or-later
// Shadow-volume geometry of every blocker for one light, on the GPU, and the untimed counting
// passes that measure its fill. Shared by the volume methods (sv-*, hybrid, cc).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "frame_context.hpp"
#include "gl/gl.hpp"
#include "gpu_scene.hpp"

namespace shadow {

// One index buffer laid out [sides | front caps | back caps] over vec4 positions (w = 0 at
// infinity), world space, counter-clockwise seen from outside each volume.
struct VolumeBuffers {
  gl::Buffer positions;
  gl::Buffer indices;
  gl::VertexArray vao;
  GLsizei side_index_count = 0;
  GLsizei cap_index_count = 0;  // front + back caps, after the sides

  uint64_t triangle_count(bool caps) const {
    return static_cast<uint64_t>(side_index_count + (caps ? cap_index_count : 0)) / 3;
  }
};

// Silhouettes (geom::find_silhouette) and extrusions (geom::build_shadow_volume) of every
// blocker for the homogeneous world-space light, in parallel, uploaded.
VolumeBuffers build_volume_buffers(const GpuScene& scene, glm::dvec4 light_world);

// Uploads world-space positions and the side and cap triangles as one [sides | caps] buffer.
VolumeBuffers upload_volume_buffers(const std::vector<glm::vec4>& positions,
                                    std::vector<uint32_t> sides, const std::vector<uint32_t>& caps);

// Draws the sides, and the caps when `caps`, with the bound program and state.
void draw_volume_buffers(const VolumeBuffers& volumes, bool caps);

struct VolumeCounts {
  uint64_t fragments = 0;           // every rasterized fragment (depth test off)
  uint64_t pixels = 0;              // distinct pixels with at least one fragment
  uint64_t depth_pass = 0;          // fragments in front of the G-buffer depth (LESS)
  std::vector<uint32_t> per_pixel;  // fragments per pixel, row 0 at the top
};

// Two counting passes over the volumes against the frame's G-buffer depth (image atomics,
// so exact whatever the driver's pipeline statistics do). Untimed; leaves stencil alone.
geom::Result<VolumeCounts> count_volume_fragments(FrameContext& ctx, const VolumeBuffers& volumes,
                                                  bool caps);

}  // namespace shadow
