// SPDX-License-Identifier: GPL-3.0-or-later
// Shadow-volume geometry of every blocker for one light, on the GPU, and the untimed counting
// passes that measure its fill. Shared by the volume methods (sv-*, hybrid, cc).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec4.hpp>

#include "frame_context.hpp"
#include "geom/shadow_volume.hpp"
#include "gl/gl.hpp"
#include "gpu_scene.hpp"
#include "light_view.hpp"
#include "shadow/stats.hpp"
#include "volumes/passes.hpp"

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
// blocker for the homogeneous world-space light, in parallel, uploaded: each ends on the
// plane past the scene's bounds (geom::volume_end) where the light allows, else at infinity.
VolumeBuffers build_volume_buffers(const GpuScene& scene, glm::dvec4 light_world);

// The triangle-soup casters' volumes (GpuScene::soups, geom/soup_volume.hpp) for the
// homogeneous world-space light, one per soup. Counted z-fail like any infinite volume.
std::vector<geom::VolumeGeometry> build_soup_volumes(const GpuScene& scene, glm::dvec4 light_world);

// Appends `part` with its indices moved past `positions`: its sides to `sides`, both caps
// to `caps`.
void append_volume(const geom::VolumeGeometry& part, std::vector<glm::vec4>& positions,
                   std::vector<uint32_t>& sides, std::vector<uint32_t>& caps);

// build_volume_buffers for the frame's light, built again only when the light moves. Adds the
// CPU time this frame spent on it ("volume_geometry", 0 when kept) to the stats.
class VolumeBufferCache {
 public:
  const VolumeBuffers& get(const FrameContext& ctx, Stats& stats);

 private:
  std::optional<geom::Light> light_;
  VolumeBuffers buffers_;
};

// Uploads world-space positions and the side, cap and z-pass triangles as one
// [sides | caps | zpass] buffer.
VolumeBuffers upload_volume_buffers(const std::vector<glm::vec4>& positions,
                                    std::vector<uint32_t> sides, const std::vector<uint32_t>& caps,
                                    const std::vector<uint32_t>& zpass = {});

// Draws the first group's sides, and its caps when `caps`, with the bound program and state
// (a row of volumes/passes.hpp: they need its depth clamp).
void draw_volume_buffers(const VolumeBuffers& volumes, bool caps);
// Draws the z-pass group, with the bound program and state.
void draw_zpass_volume_buffers(const VolumeBuffers& volumes);

// Stencil counts wrap: the volumes' 8 bits count modulo 256 (the hybrid's rasterized mask
// leaves it 6 bits, modulo 64), and a pixel that as many volumes hold reads as lit. A bound
// on the count decides per frame whether the stencil can be trusted.
inline constexpr uint64_t kStencilRange = 256;

// An upper bound on the number of `scene`'s shadow volumes for `light` that hold one point,
// which bounds every stencil count of the frame (z-fail's behind the surface, z-pass's in
// front, and the clamped volumes', which are parts of these). A volume holds a point as many
// times as the point's ray to the light crosses the caster's light-facing side (a soup's
// turned triangles): once at most for a convex piece of a caster
// (GpuScene::Blocker::pieces); for the rest, at most the number of light-facing triangles
// whose light image covers the point's, which is the winding number there of their boundary
// (volumes/buffers.cpp). Summed per cell of a 256x256 grid per light view, the largest cell.
// Directions outside a spot's view are outside its cone, where nothing is lit.
uint64_t volume_count_bound(const GpuScene& scene, const geom::Light& light,
                            glm::dvec4 light_world);

// volume_count_bound of the last light it was computed for.
struct CountBoundCache {
  std::optional<geom::Light> light;
  uint64_t bound = 0;
};

// Whether this frame's stencil counts may reach `range`, with the bound ("volume_count_bound"),
// the choice ("stencil_wide", 1 when counting in 32 bits) and its time ("count_bound" CPU, 0
// when `cache` holds this frame's light) in the stats.
bool needs_wide_count(const FrameContext& ctx, uint64_t range, Stats& stats,
                      CountBoundCache& cache);

// One draw of volumes for count_volumes_wide: z-fail (counted where the depth test fails,
// back faces +1 and front faces -1) or z-pass (where it passes, front +1 and back -1).
struct WideDraw {
  bool zfail = true;
  std::function<void()> draw;
};

// The wider counter for when the stencil could wrap: the draws counted with atomics in the
// frame's 32-bit counter image (FrameContext::clear_and_bind_counts) against the G-buffer
// depth, each in its row of `passes` (the hybrid's under its computation mask), then the
// stencil bits of `passes.mark` set wherever the count is not 0, so that the usual stencil
// resolve reads the same classes.
geom::Status count_volumes_wide(FrameContext& ctx, std::span<const WideDraw> draws,
                                const WidePasses& passes);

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
