// SPDX-License-Identifier: GPL-3.0-or-later
// The R16 texture of resolve's Visibility::kTexture filled from the CPU, for the methods that
// decide each pixel's visibility off the GPU (rt's shadow rays, asm's tile lookups).
#pragma once

#include <cstdint>
#include <span>

#include "gl/gl.hpp"

namespace shadow {

class VisibilityTexture {
 public:
  // `lit` per pixel (nonzero lit), row 0 at the TOP as in masks; stored in GL rows (row 0 at
  // the bottom), as resolve reads it. Reallocates when the size changes.
  void upload(std::span<const uint8_t> lit, int width, int height);
  // The same from fractions of the light (0..1, rt's transmittance).
  void upload(std::span<const float> visibility, int width, int height);
  GLuint id() const { return texture_.id(); }

 private:
  // Per pixel 0..65535, row 0 at the top.
  template <class Value>
  void upload_rows(std::span<const Value> values, int width, int height, float scale);

  gl::Texture texture_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace shadow
