// SPDX-License-Identifier: GPL-3.0-or-later
#include "volumes/passes.hpp"

namespace shadow {
namespace {

void enable(GLenum capability, bool on) {
  if (on) {
    glEnable(capability);
  } else {
    glDisable(capability);
  }
}

bool has_depth_bounds() {
  static const bool has = epoxy_has_gl_extension("GL_EXT_depth_bounds_test");
  return has;
}

}  // namespace

void apply(const PassState& pass) {
  const GLboolean color = pass.color_write ? GL_TRUE : GL_FALSE;
  glColorMask(color, color, color, color);
  enable(GL_DEPTH_TEST, pass.depth_test);
  glDepthFunc(pass.depth_func);
  glDepthMask(pass.depth_write ? GL_TRUE : GL_FALSE);
  enable(GL_DEPTH_CLAMP, pass.depth_clamp);
  enable(GL_STENCIL_TEST, pass.stencil_test);
  glStencilFunc(pass.stencil_func, pass.stencil_ref, pass.stencil_read_mask);
  glStencilMask(pass.stencil_write_mask);
  glStencilOpSeparate(GL_FRONT, pass.front.stencil_fail, pass.front.depth_fail,
                      pass.front.depth_pass);
  glStencilOpSeparate(GL_BACK, pass.back.stencil_fail, pass.back.depth_fail, pass.back.depth_pass);
  const bool offset = pass.offset_factor != 0.0f || pass.offset_units != 0.0f;
  enable(GL_POLYGON_OFFSET_FILL, offset);
  if (offset) glPolygonOffset(pass.offset_factor, pass.offset_units);
  // A driver without the extension knows neither the enum nor the call.
  if (pass.depth_bounds) {
    glEnable(GL_DEPTH_BOUNDS_TEST_EXT);
    glDepthBoundsEXT(kDepthBoundsMin, 1.0);
  } else if (has_depth_bounds()) {
    glDisable(GL_DEPTH_BOUNDS_TEST_EXT);
  }
  enable(GL_BLEND, pass.blend);
  if (pass.blend) glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_CULL_FACE);
  glFrontFace(GL_CCW);
}

}  // namespace shadow
