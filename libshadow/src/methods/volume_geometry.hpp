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

// One index buffer laid out [sides | front caps | back caps | z-pass group] over vec4
// positions (w = 0 at infinity), world space, counter-clockwise seen from outside each
// volume. The first three are the volumes counted by z-fail (or, without caps, z-pass). The
// z-pass group (cc only; empty elsewhere) holds closed volumes that neither the eye nor any
// point of its near plane lies in, with their sides and only the caps z-pass needs: counting
// the faces in front of a visible point gives the same winding number as counting those
// behind it, so the two groups may add into one stencil count (each volume counted one way).
struct VolumeBuffers {
  gl::Buffer positions;
  gl::Buffer indices;
  gl::VertexArray vao;
  GLsizei side_index_count = 0;
  GLsizei cap_index_count = 0;    // front + back caps, after the sides
  GLsizei zpass_index_count = 0;  // after the caps

  // Triangles drawn: the first group's sides (and caps), and the z-pass group.
  uint64_t triangle_count(bool caps) const {
    return static_cast<uint64_t>(side_index_count + (caps ? cap_index_count : 0) +
                                 zpass_index_count) /
           3;
  }
};

// Silhouettes (geom::find_silhouette) and extrusions (geom::build_shadow_volume) of every
// blocker for the homogeneous world-space light, in parallel, uploaded.
VolumeBuffers build_volume_buffers(const GpuScene& scene, glm::dvec4 light_world);

// Uploads world-space positions and the side, cap and z-pass triangles as one
// [sides | caps | zpass] buffer.
VolumeBuffers upload_volume_buffers(const std::vector<glm::vec4>& positions,
                                    std::vector<uint32_t> sides, const std::vector<uint32_t>& caps,
                                    const std::vector<uint32_t>& zpass = {});

// Draws the first group's sides, and its caps when `caps`, with the bound program and state.
void draw_volume_buffers(const VolumeBuffers& volumes, bool caps);
// Draws the z-pass group, with the bound program and state.
void draw_zpass_volume_buffers(const VolumeBuffers& volumes);

struct VolumeCounts {
  uint64_t fragments = 0;           // every rasterized fragment (depth test off)
  uint64_t pixels = 0;              // distinct pixels with at least one fragment
  uint64_t depth_pass = 0;          // fragments in front of the G-buffer depth (LESS)
  uint64_t zpass_fragments = 0;     // of `fragments`, the z-pass group's
  uint64_t zpass_depth_pass = 0;    // of `depth_pass`, the z-pass group's
  std::vector<uint32_t> per_pixel;  // fragments per pixel, row 0 at the top

  // Stencil writes when the first group is counted by z-fail (`zfail`: its depth fails) or
  // by z-pass (its depth passes); the z-pass group always writes where the depth test passes.
  uint64_t stencil_updates(bool zfail) const {
    const uint64_t first = zfail ? (fragments - zpass_fragments) - (depth_pass - zpass_depth_pass)
                                 : depth_pass - zpass_depth_pass;
    return first + zpass_depth_pass;
  }
};

// Counting passes over the volumes (both groups) against the frame's G-buffer depth (image
// atomics, so exact whatever the driver's pipeline statistics do). Untimed; leaves stencil
// alone.
geom::Result<VolumeCounts> count_volume_fragments(FrameContext& ctx, const VolumeBuffers& volumes,
                                                  bool caps);

}  // namespace shadow
