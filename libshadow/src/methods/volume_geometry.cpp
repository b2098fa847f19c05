// SPDX-License-Identifier: GPL-3.0-or-later
#include "methods/volume_geometry.hpp"

#include <tbb/parallel_for.h>

#include <utility>

#include <glm/matrix.hpp>

#include "eye_depth.hpp"
#include "geom/shadow_volume.hpp"
#include "geom/silhouette.hpp"

namespace shadow {

VolumeBuffers build_volume_buffers(const GpuScene& scene, glm::dvec4 light_world) {
  const size_t n = scene.blockers.size();
  std::vector<geom::VolumeGeometry> parts(n);
  // Blockers are world-space meshes, so the light needs no per-object transform.
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    const GpuScene::Blocker& b = scene.blockers[i];
    geom::SilhouetteEdges silhouette = geom::find_silhouette(b.mesh, b.adjacency, light_world);
    parts[i] = geom::build_shadow_volume(b.mesh, b.adjacency, silhouette, light_world);
  });
  std::vector<glm::vec4> positions;
  std::vector<uint32_t> sides, caps;
  for (const geom::VolumeGeometry& part : parts) {
    const uint32_t base = static_cast<uint32_t>(positions.size());
    positions.insert(positions.end(), part.positions.begin(), part.positions.end());
    for (uint32_t i : part.side_indices) sides.push_back(base + i);
    for (uint32_t i : part.front_cap_indices) caps.push_back(base + i);
    for (uint32_t i : part.back_cap_indices) caps.push_back(base + i);
  }
  return upload_volume_buffers(positions, std::move(sides), caps);
}

VolumeBuffers upload_volume_buffers(const std::vector<glm::vec4>& positions,
                                    std::vector<uint32_t> sides, const std::vector<uint32_t>& caps,
                                    const std::vector<uint32_t>& zpass) {
  VolumeBuffers out;
  out.side_index_count = static_cast<GLsizei>(sides.size());
  out.cap_index_count = static_cast<GLsizei>(caps.size());
  out.zpass_index_count = static_cast<GLsizei>(zpass.size());
  sides.insert(sides.end(), caps.begin(), caps.end());
  sides.insert(sides.end(), zpass.begin(), zpass.end());
  out.positions = gl::make_buffer(positions.data(), positions.size() * sizeof(glm::vec4));
  out.indices = gl::make_buffer(sides.data(), sides.size() * sizeof(uint32_t));
  out.vao = make_position_vao(out.positions, &out.indices);
  return out;
}

namespace {

// Volumes are drawn with depth clamping (Everitt and Kilgard 2002 name it as the alternative
// to the infinite far plane): no near or far clipping, depths clamped. A cap at infinity whose
// directions are nearly coplanar (a face whose plane nearly holds a point light subtends
// almost a hemisphere) is clipped into pieces whose depth rounds past the far plane, and
// those pieces were lost: measured 1,484 wrong pixels of 19,200 on a cubes view with the
// light 0.003 off a face. Near the eye nothing changes for z-fail, which counts only depths
// behind the surface; z-pass now also counts faces between the eye and its near plane.
void draw_clamped(GLsizei count, size_t first) {
  glEnable(GL_DEPTH_CLAMP);
  glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT,
                 reinterpret_cast<const void*>(first * sizeof(uint32_t)));
  glDisable(GL_DEPTH_CLAMP);
}

}  // namespace

void draw_volume_buffers(const VolumeBuffers& volumes, bool caps) {
  const GLsizei count = volumes.side_index_count + (caps ? volumes.cap_index_count : 0);
  if (count == 0) return;
  glBindVertexArray(volumes.vao.id());
  draw_clamped(count, 0);
}

void draw_zpass_volume_buffers(const VolumeBuffers& volumes) {
  if (volumes.zpass_index_count == 0) return;
  const size_t first = static_cast<size_t>(volumes.side_index_count + volumes.cap_index_count);
  glBindVertexArray(volumes.vao.id());
  draw_clamped(volumes.zpass_index_count, first);
}

geom::Result<VolumeCounts> count_volume_fragments(FrameContext& ctx, const VolumeBuffers& volumes,
                                                  bool caps) {
  VolumeCounts counts;
  // Every fragment, then those in front of the visible surface; the same two for the
  // z-pass group alone, when it has any.
  const bool zpass = volumes.zpass_index_count > 0;
  for (int pass = 0; pass < (zpass ? 4 : 2); ++pass) {
    const bool depth_test = pass % 2 == 1;
    const bool zpass_only = pass >= 2;
    std::vector<std::string> defines = {"COUNT"};
    if (depth_test) defines.push_back("COUNT_EARLY_DEPTH");
    auto program = ctx.programs.get(
        {{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "stencil_volume.frag"}}, defines);
    if (!program) return program.error();
    ctx.bind_gbuffer_for_stencil();
    ctx.clear_and_bind_counts();
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_FALSE);
    if (depth_test) {
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(eye_depth::kNearer);
    } else {
      glDisable(GL_DEPTH_TEST);
    }
    glUseProgram((*program)->id());
    gl::set_uniform(**program, "u_clip_from_world", ctx.clip_from_world);
    if (!zpass_only) draw_volume_buffers(volumes, caps);
    draw_zpass_volume_buffers(volumes);
    std::vector<uint32_t> per_pixel = ctx.read_counts();
    uint64_t sum = 0, covered = 0;
    for (uint32_t c : per_pixel) {
      sum += c;
      covered += c != 0 ? 1 : 0;
    }
    switch (pass) {
      case 0:
        counts.fragments = sum;
        counts.pixels = covered;
        counts.per_pixel = std::move(per_pixel);
        break;
      case 1:
        counts.depth_pass = sum;
        break;
      case 2:
        counts.zpass_fragments = sum;
        break;
      default:
        counts.zpass_depth_pass = sum;
        break;
    }
  }
  glEnable(GL_DEPTH_TEST);
  return counts;
}

}  // namespace shadow
