// SPDX-License-Identifier: GPL-3.0-or-later
#include "visibility_texture.hpp"

#include <vector>

namespace shadow {

void VisibilityTexture::upload(std::span<const uint8_t> lit, int width, int height) {
  std::vector<uint8_t> rows(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      rows[static_cast<size_t>(height - 1 - y) * width + x] =
          lit[static_cast<size_t>(y) * width + x] ? 255 : 0;
    }
  }
  if (!texture_ || width_ != width || height_ != height) {
    texture_ = gl::make_texture_2d(GL_R8, width, height);
    width_ = width;
    height_ = height;
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(texture_.id(), 0, 0, 0, width, height, GL_RED, GL_UNSIGNED_BYTE, rows.data());
}

}  // namespace shadow
