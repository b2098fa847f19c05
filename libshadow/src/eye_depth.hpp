// SPDX-License-Identifier: GPL-3.0-or-later
// The eye view's depth convention, in one place for every pass that tests against the frame's
// depth: reversed Z in a 32-bit float buffer. The camera's projection (frame.cpp) puts its
// near plane at window depth 1 and infinity at 0, and glClipControl's zero-to-one depth
// keeps clip z / w as it is: a float's exponent then spends its precision where the depths
// crowd, far from the eye, and a camera znear of 1e-4 (with 24-bit fixed-point depth and the
// standard projection, most of a view's surfaces fought over a few depth values) costs
// nothing. Nearer means GREATER here; the light's views (depth maps) keep the GL standard.
#pragma once

#include "gl/gl.hpp"

namespace shadow::eye_depth {

inline constexpr GLenum kFormat = GL_DEPTH32F_STENCIL8;
inline constexpr double kClear = 0.0;                 // infinity, behind everything
inline constexpr GLenum kNearer = GL_GREATER;         // the standard convention's GL_LESS
inline constexpr GLenum kNearerOrEqual = GL_GEQUAL;   // and its GL_LEQUAL
inline constexpr GLenum kFartherOrEqual = GL_LEQUAL;  // where kNearer fails (z-fail counts)
// glPolygonOffset's sign that moves a face toward the eye (a larger depth).
inline constexpr float kTowardEye = 1.0f;

// glClipControl's depth mode for the scope of one view, the previous one restored after:
// GL_ZERO_TO_ONE for the eye (Renderer::render), GL_NEGATIVE_ONE_TO_ONE for a light's
// depth-map pass inside it.
class ClipDepthScope {
 public:
  explicit ClipDepthScope(GLenum mode) {
    glGetIntegerv(GL_CLIP_DEPTH_MODE, &previous_);
    glClipControl(GL_LOWER_LEFT, mode);
  }
  ~ClipDepthScope() { glClipControl(GL_LOWER_LEFT, static_cast<GLenum>(previous_)); }
  ClipDepthScope(const ClipDepthScope&) = delete;
  ClipDepthScope& operator=(const ClipDepthScope&) = delete;

 private:
  GLint previous_ = GL_NEGATIVE_ONE_TO_ONE;
};

inline ClipDepthScope eye_view() {
  return ClipDepthScope(GL_ZERO_TO_ONE);
}
inline ClipDepthScope light_view() {
  return ClipDepthScope(GL_NEGATIVE_ONE_TO_ONE);
}

}  // namespace shadow::eye_depth
