// SPDX-License-Identifier: GPL-3.0-or-later
// Culling of CC shadow volumes (Lloyd et al. 2004 §3.1).
#include "cc/culling.hpp"

#include <algorithm>
#include <array>

#include <glm/matrix.hpp>

#include "eye_depth.hpp"
#include "light_view.hpp"

namespace shadow::cc {
namespace {

// Occlusion queries sample at texel centres like any rasterization; pulling the query boxes
// a little toward the viewer keeps a box face that lies on a visible surface passing the
// nearer-or-equal test despite depth rounding (the boxes' padding does most of that). Units
// only: a slope factor would pull faces seen edge-on arbitrarily far, and every such box
// would pass. The eye's depth is reversed (eye_depth.hpp), the light's is not: toward the
// viewer is +units there and -units here.
constexpr float kPullUnits = 16.0f;

// The 12 triangles of a box over corners numbered as light_view.hpp corners().
constexpr uint32_t kBoxIndices[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                      2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};

glm::dmat4 rows(glm::dvec4 r0, glm::dvec4 r1, glm::dvec4 r2, glm::dvec4 r3) {
  return glm::transpose(glm::dmat4(r0, r1, r2, r3));
}

// Inside the frustum of clip_from_world unless all corners are beyond one side plane; a
// corner at or behind the near plane (w small) makes the box reach the eye.
Culling::Eye eye_test(const glm::dmat4& clip_from_world, const geom::Bounds& box, double znear) {
  std::array<int, 5> outside{};  // -x, +x, -y, +y, near
  bool near_eye = false;
  for (const glm::dvec3& c : corners(box)) {
    const glm::dvec4 p = clip_from_world * glm::dvec4(c, 1.0);
    outside[0] += p.x < -p.w;
    outside[1] += p.x > p.w;
    outside[2] += p.y < -p.w;
    outside[3] += p.y > p.w;
    outside[4] += p.z > p.w;  // nearer than the near plane: reversed depth above 1
    near_eye = near_eye || p.w < 2.0 * znear;
  }
  for (int k : outside) {
    if (k == 8) return Culling::kOutside;
  }
  return near_eye ? Culling::kVisible : Culling::kQuery;
}

}  // namespace

glm::dmat4 light_clip_from_world(const geom::LightView& view, const double znear,
                                 const double zfar) {
  const geom::Rect& w = view.window;
  const double sx = 2.0 / (double(w.max_x) - w.min_x), ox = -(double(w.max_x) + w.min_x) * 0.5 * sx;
  const double sy = 2.0 / (double(w.max_y) - w.min_y), oy = -(double(w.max_y) + w.min_y) * 0.5 * sy;
  if (view.projection == geom::LightProjection::kOrthographic) {
    const double sz = 2.0 / (zfar - znear);
    return rows({sx * view.u, ox}, {sy * view.v, oy}, {sz * view.axis, -znear * sz - 1.0},
                {0.0, 0.0, 0.0, 1.0});
  }
  // Image (x, y) = (u.d, v.d) / z with d = p - origin and z = axis.d: clip x = sx u.d + ox z.
  const glm::dvec3& o = view.origin;
  const double a = (zfar + znear) / (zfar - znear), b = -2.0 * zfar * znear / (zfar - znear);
  const glm::dvec3 rx = sx * view.u + ox * view.axis, ry = sy * view.v + oy * view.axis;
  return rows({rx, -glm::dot(rx, o)}, {ry, -glm::dot(ry, o)},
              {a * view.axis, -a * glm::dot(view.axis, o) + b},
              {view.axis, -glm::dot(view.axis, o)});
}

void Culling::prepare(std::span<const geom::Bounds> boxes, int light_size) {
  boxes_.assign(boxes.begin(), boxes.end());
  const std::vector<glm::vec4> corners_world = box_corners(boxes_);
  const size_t bytes = corners_world.size() * sizeof(glm::vec4);
  corners_ = gl::make_buffer(corners_world.data(), bytes);
  grown_corners_ = gl::make_buffer(corners_world.data(), bytes);
  indices_ = gl::make_buffer(kBoxIndices, sizeof(kBoxIndices));
  items_ = gl::make_buffer(nullptr, boxes_.size() * sizeof(uint32_t));
  visible_ = gl::make_buffer(nullptr, boxes_.size() * sizeof(uint32_t));
  vao_ = gl::VertexArray::create();
  glVertexArrayElementBuffer(vao_.id(), indices_.id());
  light_size_ = light_size;
  light_depth_ = gl::Renderbuffer::create();
  glNamedRenderbufferStorage(light_depth_.id(), GL_DEPTH24_STENCIL8, light_size, light_size);
  light_target_ = gl::Framebuffer::create();
  glNamedFramebufferRenderbuffer(light_target_.id(), GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                 light_depth_.id());
  glNamedFramebufferDrawBuffer(light_target_.id(), GL_NONE);
  glNamedFramebufferReadBuffer(light_target_.id(), GL_NONE);
}

std::vector<glm::vec4> Culling::box_corners(std::span<const geom::Bounds> boxes) {
  std::vector<glm::vec4> out;
  out.reserve(8 * boxes.size());
  for (const geom::Bounds& box : boxes) {
    for (const glm::dvec3& c : corners(box)) out.emplace_back(glm::vec3(c), 1.0f);
  }
  return out;
}

std::vector<uint8_t> Culling::draw_boxes(const gl::Program& program, const gl::Buffer& corners,
                                         std::span<const uint8_t> flagged, bool read) {
  std::vector<uint32_t> items;
  for (uint32_t i = 0; i < flagged.size(); ++i) {
    if (flagged[i]) items.push_back(i);
  }
  std::vector<uint8_t> passed(flagged.size(), 0);
  if (items.empty()) return passed;
  glNamedBufferSubData(items_.id(), 0, static_cast<GLsizeiptr>(items.size() * sizeof(uint32_t)),
                       items.data());
  const uint32_t zero = 0;
  glClearNamedBufferData(visible_.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, corners.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, items_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, visible_.id());
  glUseProgram(program.id());
  glBindVertexArray(vao_.id());
  glDrawElementsInstanced(GL_TRIANGLES, 36, GL_UNSIGNED_INT, nullptr,
                          static_cast<GLsizei>(items.size()));
  if (!read) return passed;
  // Reading the flags waits for the GPU: the paper issues these queries first for that
  // reason (§4), before the volumes that depend on them.
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<uint32_t> visible(flagged.size());
  glGetNamedBufferSubData(
      visible_.id(), 0, static_cast<GLsizeiptr>(visible.size() * sizeof(uint32_t)), visible.data());
  for (size_t i = 0; i < visible.size(); ++i) passed[i] = visible[i] != 0;
  return passed;
}

std::vector<uint8_t> Culling::frustum_test(const Frame& frame) const {
  const glm::dmat4 clip = clip_from_world(frame);
  std::vector<uint8_t> out(boxes_.size());
  for (size_t i = 0; i < boxes_.size(); ++i) {
    out[i] = static_cast<uint8_t>(eye_test(clip, boxes_[i], frame.camera.znear));
  }
  return out;
}

geom::Result<std::vector<uint8_t>> Culling::eye_visible(FrameContext& ctx,
                                                        std::span<const uint8_t> frustum) {
  auto program = ctx.programs.get(
      {{GL_VERTEX_SHADER, "cc_boxes.vert"}, {GL_FRAGMENT_SHADER, "cc_boxes.frag"}});
  if (!program) return program.error();
  std::vector<uint8_t> query(frustum.size());
  for (size_t i = 0; i < frustum.size(); ++i) query[i] = frustum[i] == kQuery;
  ctx.bind_gbuffer_for_stencil();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(eye_depth::kNearerOrEqual);
  glDepthMask(GL_FALSE);
  glDisable(GL_STENCIL_TEST);
  // Front faces only: where a back face passes, the front face over it is nearer and passes
  // too (boxes around the eye never get here), and the pass rasterizes half the area.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(0.0f, eye_depth::kTowardEye * kPullUnits);
  gl::set_uniform(**program, "u_clip_from_world", ctx.clip_from_world);
  ctx.timer.begin("cc_eye_queries");
  std::vector<uint8_t> visible = draw_boxes(**program, corners_, query, true);
  ctx.timer.end();
  glDisable(GL_CULL_FACE);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDepthFunc(eye_depth::kNearer);
  for (size_t i = 0; i < visible.size(); ++i) visible[i] = visible[i] || frustum[i] == kVisible;
  return visible;
}

geom::Result<std::vector<uint8_t>> Culling::light_visible(FrameContext& ctx,
                                                          const glm::dmat4& light_clip_from_world,
                                                          std::span<const geom::Bounds> grown,
                                                          std::span<const uint8_t> candidates,
                                                          std::span<const uint8_t> psr) {
  auto depth_program = ctx.programs.get(
      {{GL_VERTEX_SHADER, "shadow_map.vert"}, {GL_FRAGMENT_SHADER, "shadow_map.frag"}});
  auto box_program = ctx.programs.get(
      {{GL_VERTEX_SHADER, "cc_boxes.vert"}, {GL_FRAGMENT_SHADER, "cc_boxes.frag"}});
  if (!depth_program) return depth_program.error();
  if (!box_program) return box_program.error();
  const glm::mat4 light_clip(light_clip_from_world);
  const eye_depth::ClipDepthScope light_view = eye_depth::light_view();
  glBindFramebuffer(GL_FRAMEBUFFER, light_target_.id());
  glViewport(0, 0, light_size_, light_size_);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glDepthMask(GL_TRUE);
  glStencilMask(0xFF);
  glClearDepth(1.0);
  glClearStencil(0);
  glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_POLYGON_OFFSET_FILL);
  ctx.timer.begin("cc_light_depth");
  glUseProgram((*depth_program)->id());
  gl::set_uniform(**depth_program, "u_light_clip_from_world", light_clip);
  ctx.scene.draw_casters();
  ctx.timer.end();

  glDepthMask(GL_FALSE);
  gl::set_uniform(**box_program, "u_clip_from_world", light_clip);
  const std::vector<glm::vec4> grown_corners = box_corners(grown);
  glNamedBufferSubData(grown_corners_.id(), 0,
                       static_cast<GLsizeiptr>(grown_corners.size() * sizeof(glm::vec4)),
                       grown_corners.data());
  ctx.timer.begin("cc_light_queries");
  glEnable(GL_POLYGON_OFFSET_FILL);
  if (!psr.empty()) {
    // The shadowed regions of PSR: texels where a PSR box lies behind the nearest blocker
    // (pushed away from the light, which only marks more texels).
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_REPLACE, GL_KEEP);
    glDepthFunc(GL_LESS);
    glPolygonOffset(0.0f, kPullUnits);
    draw_boxes(**box_program, grown_corners_, psr, false);
    glStencilFunc(GL_EQUAL, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  }
  glDepthFunc(GL_LEQUAL);
  glPolygonOffset(0.0f, -kPullUnits);
  std::vector<uint8_t> passed = draw_boxes(**box_program, grown_corners_, candidates, true);
  ctx.timer.end();
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_STENCIL_TEST);
  glDepthFunc(eye_depth::kNearer);
  return passed;
}

}  // namespace shadow::cc
