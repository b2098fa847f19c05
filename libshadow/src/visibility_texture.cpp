// SPDX-License-Identifier: GPL-3.0-or-later
#include "visibility_texture.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace shadow {

template <class Value>
void VisibilityTexture::upload_rows(std::span<const Value> values, int width, int height,
                                    float scale) {
  std::vector<uint16_t> rows(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const float v = std::clamp(
          static_cast<float>(values[static_cast<size_t>(y) * width + x]) * scale, 0.0f, 1.0f);
      rows[static_cast<size_t>(height - 1 - y) * width + x] =
          static_cast<uint16_t>(std::lround(v * 65535.0f));
    }
  }
  if (!texture_ || width_ != width || height_ != height) {
    texture_ = gl::make_texture_2d(GL_R16, width, height);
    width_ = width;
    height_ = height;
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
  glTextureSubImage2D(texture_.id(), 0, 0, 0, width, height, GL_RED, GL_UNSIGNED_SHORT,
                      rows.data());
}

void VisibilityTexture::upload(std::span<const uint8_t> lit, int width, int height) {
  // Any nonzero byte is lit: scaled far past 1, then clamped.
  upload_rows(lit, width, height, 65535.0f);
}

void VisibilityTexture::upload(std::span<const float> visibility, int width, int height) {
  upload_rows(visibility, width, height, 1.0f);
}

}  // namespace shadow
