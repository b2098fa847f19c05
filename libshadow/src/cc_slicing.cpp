// SPDX-License-Identifier: GPL-3.0-or-later
// Discrete clamping of CC shadow volumes (Lloyd et al. 2004 §3.2.2, §3.2.3).
#include "cc_slicing.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "gl/program.hpp"

namespace shadow {
namespace {

// The 12 triangles of a hexahedron over corners numbered bit 0 x, bit 1 y, bit 2 z (both
// faces are drawn, so the winding does not matter).
constexpr uint32_t kHexIndices[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                      2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};

// §3.2.3's enlarged bounds. A pixel within this many pixels of a slice boundary marks the
// slices on both sides, so that a clamping plane keeps that far from every shadowed pixel
// (measured: with 1.5, one wrong pixel at an occupied slice's edge on robots, directional).
constexpr double kSliceMarginPixels = 4.0;
// Each caster's light rectangle grows by this fraction of the window (float round-off of
// the positions read back from the G-buffer).
constexpr double kRectMargin = 1e-3;

}  // namespace

CcSlicing make_slicing(const glm::dmat4& clip_from_world, const glm::dvec4 light_world,
                       const int count) {
  CcSlicing out;
  out.count = std::max(count, 1);
  const glm::dvec4 c = clip_from_world * light_world;
  // Shadows run across the image away from the light's image (or, for a light behind the
  // eye, from its vanishing point): the strips are perpendicular to that direction.
  glm::dvec2 dir(c.x, c.y);
  if (std::abs(c.w) > 1e-12) dir /= c.w;
  const double length = glm::length(dir);
  out.direction = length > 1e-9 ? dir / length : glm::dvec2(1.0, 0.0);
  const double extent = std::abs(out.direction.x) + std::abs(out.direction.y);
  out.s0 = -extent;
  out.ds = 2.0 * extent / out.count;
  const glm::dmat4 world_from_clip_planes = glm::transpose(clip_from_world);
  for (int k = 0; k <= out.count; ++k) {
    // Clip plane dot(direction, xy) - s w = 0: it holds the eye (clip x = y = w = 0).
    const double s = out.s0 + k * out.ds;
    const glm::dvec4 plane =
        world_from_clip_planes * glm::dvec4(out.direction.x, out.direction.y, 0.0, -s);
    out.planes.push_back(plane / glm::length(glm::dvec3(plane)));  // unit normal
  }
  return out;
}

CcWedge occupied_wedge(const CcSlicing& slicing, std::span<const uint8_t> flags) {
  CcWedge out;
  int first = -1, last = -1;
  for (int k = 0; k < slicing.count; ++k) {
    if (!flags[static_cast<size_t>(k)]) continue;
    if (first < 0) first = k;
    last = k;
  }
  if (first < 0) return out;
  // Slices [first, last] in front of the eye: dot(P_first, x) >= 0 and dot(P_last+1, x) <= 0
  // (together they imply clip w >= 0). The frustum's own sides need no plane.
  if (first > 0) out.planes[out.count++] = slicing.planes[static_cast<size_t>(first)];
  if (last < slicing.count - 1)
    out.planes[out.count++] = -slicing.planes[static_cast<size_t>(last) + 1];
  return out;
}

void CcSliceQueries::prepare(size_t caster_count, int slices) {
  caster_count_ = caster_count;
  slices_ = std::max(slices, 1);
  const size_t n = std::max<size_t>(caster_count, 1);
  corners_ = gl::make_buffer(nullptr, 8 * n * sizeof(glm::vec4));
  regions_ = gl::make_buffer(nullptr, 2 * n * sizeof(glm::vec4));
  indices_ = gl::make_buffer(kHexIndices, sizeof(kHexIndices));
  items_ = gl::make_buffer(nullptr, n * sizeof(uint32_t));
  flags_ = gl::make_buffer(nullptr, n * static_cast<size_t>(slices_) * sizeof(uint32_t));
  vao_ = gl::VertexArray::create();
  glVertexArrayElementBuffer(vao_.id(), indices_.id());
}

geom::Result<std::vector<uint8_t>> CcSliceQueries::occupied(FrameContext& ctx,
                                                            const CcSlicing& slicing,
                                                            const CcSliceQuery& query) {
  const size_t k = static_cast<size_t>(slices_);
  std::vector<uint8_t> out(caster_count_ * k, 0);
  auto program = ctx.programs.get(
      {{GL_VERTEX_SHADER, "cc_boxes.vert"}, {GL_FRAGMENT_SHADER, "cc_slices.frag"}});
  if (!program) return program.error();
  const geom::LightView& view = query.view;
  const bool perspective = view.projection == geom::LightProjection::kPerspective;
  const geom::Rect& w = view.window;
  const double rect_margin =
      kRectMargin * std::max(double(w.max_x) - w.min_x, double(w.max_y) - w.min_y);
  std::vector<glm::vec4> corners(8 * caster_count_), regions(2 * caster_count_);
  std::vector<uint32_t> items;
  for (uint32_t i = 0; i < caster_count_; ++i) {
    if (!query.candidates[i]) continue;
    items.push_back(i);
    const geom::LightSpaceBox& b = query.light_boxes[i];
    // The light-frustum piece over the caster's (grown) rectangle, from its zmin to zfar.
    const double x0 = b.rect.min_x - 2.0 * rect_margin, x1 = b.rect.max_x + 2.0 * rect_margin;
    const double y0 = b.rect.min_y - 2.0 * rect_margin, y1 = b.rect.max_y + 2.0 * rect_margin;
    const double z0 = b.zmin - 2.0 * query.depth_margin;
    const double z1 = std::max(query.zfar, b.zmax) + 2.0 * query.depth_margin;
    for (int c = 0; c < 8; ++c) {
      const double x = c & 1 ? x1 : x0, y = c & 2 ? y1 : y0, z = c & 4 ? z1 : z0;
      const glm::dvec3 world = perspective ? view.origin + z * (view.axis + x * view.u + y * view.v)
                                           : x * view.u + y * view.v + z * view.axis;
      corners[8 * i + static_cast<size_t>(c)] = glm::vec4(glm::vec3(world), 1.0f);
    }
    regions[2 * i] = glm::vec4(b.rect.min_x, b.rect.min_y, b.rect.max_x, b.rect.max_y);
    regions[2 * i + 1] = glm::vec4(static_cast<float>(b.zmin), 0.0f, 0.0f, 0.0f);
  }
  if (items.empty()) return out;
  glNamedBufferSubData(corners_.id(), 0,
                       static_cast<GLsizeiptr>(corners.size() * sizeof(glm::vec4)), corners.data());
  glNamedBufferSubData(regions_.id(), 0,
                       static_cast<GLsizeiptr>(regions.size() * sizeof(glm::vec4)), regions.data());
  glNamedBufferSubData(items_.id(), 0, static_cast<GLsizeiptr>(items.size() * sizeof(uint32_t)),
                       items.data());
  const uint32_t zero = 0;
  glClearNamedBufferData(flags_.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);

  const gl::Program& p = **program;
  ctx.bind_gbuffer_for_stencil();
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_CULL_FACE);  // both faces: every pixel the piece covers, eye inside or not
  glDisable(GL_POLYGON_OFFSET_FILL);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glUseProgram(p.id());
  gl::set_uniform(p, "u_clip_from_world", ctx.clip_from_world);
  glUniform2f(glGetUniformLocation(p.id(), "u_view_size"), static_cast<float>(ctx.width()),
              static_cast<float>(ctx.height()));
  glUniform2f(glGetUniformLocation(p.id(), "u_direction"), static_cast<float>(slicing.direction.x),
              static_cast<float>(slicing.direction.y));
  glUniform2f(glGetUniformLocation(p.id(), "u_margin"), static_cast<float>(rect_margin),
              static_cast<float>(query.depth_margin));
  gl::set_uniform(p, "u_s0", static_cast<float>(slicing.s0));
  gl::set_uniform(p, "u_ds", static_cast<float>(slicing.ds));
  const double pixel = 2.0 / std::min(ctx.width(), ctx.height());
  gl::set_uniform(p, "u_eps", static_cast<float>(kSliceMarginPixels * pixel));
  gl::set_uniform(p, "u_slices", slices_);
  gl::set_uniform(p, "u_orthographic", perspective ? 0 : 1);
  gl::set_uniform(p, "u_origin", glm::vec3(view.origin));
  gl::set_uniform(p, "u_u", glm::vec3(view.u));
  gl::set_uniform(p, "u_v", glm::vec3(view.v));
  gl::set_uniform(p, "u_axis", glm::vec3(view.axis));
  glBindTextureUnit(0, ctx.targets.position.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, corners_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, items_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, flags_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, regions_.id());
  glBindVertexArray(vao_.id());
  ctx.timer.begin("cc_slice_queries");
  glDrawElementsInstanced(GL_TRIANGLES, 36, GL_UNSIGNED_INT, nullptr,
                          static_cast<GLsizei>(items.size()));
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<uint32_t> flags(out.size());
  glGetNamedBufferSubData(flags_.id(), 0, static_cast<GLsizeiptr>(flags.size() * sizeof(uint32_t)),
                          flags.data());
  ctx.timer.end();
  glEnable(GL_DEPTH_TEST);
  for (size_t i = 0; i < flags.size(); ++i) out[i] = flags[i] != 0;
  return out;
}

}  // namespace shadow
