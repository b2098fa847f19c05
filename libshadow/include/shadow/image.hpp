// SPDX-License-Identifier: GPL-3.0-or-later
// 8-bit images: PNG reading and writing, and the pixel comparison behind `shadowkit compare`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "geom/error.hpp"
#include "shadow/mask.hpp"

namespace shadow {

// An 8-bit image, row 0 at the top (the PNG convention), `channels` interleaved samples
// per pixel: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA. pixels.size() == width*height*channels.
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<uint8_t> pixels;
};

// A mask as a one-channel image: the 8-bit grey PNG that `--mask` writes and compare reads.
Image to_image(const Mask& mask);

// A visibility image as 8-bit grey (round(v * 255)): what `render --visibility` writes. The
// 8 bits bound a round trip's error by 1/510.
Image to_image(const VisibilityImage& visibility);
// Back from grey (the first channel of any image) to visibility, v = grey / 255.
VisibilityImage to_visibility(const Image& image);

// Reads a PNG with its own channel count (16-bit files are reduced to 8 bits), only from a
// regular file, and only of at most 16384x16384 pixels (the header is checked before
// anything is decoded). Errors: kIo for a missing or unreadable file, kRange for a larger
// image, kFormat for data that is not a PNG (the decoder's reason in the message).
geom::Result<Image> read_png(const std::filesystem::path& path);

// The PNG file's bytes of `image`. Errors: kUsage for an image whose size does not match
// its pixels or whose channel count is not 1..4.
geom::Result<std::string> encode_png(const Image& image);

// Writes `image` as PNG through geom::write_whole_file: a failed write never leaves a
// partial file. Errors: those of encode_png, kIo when the file cannot be written.
geom::Status write_png(const Image& image, const std::filesystem::path& path);
geom::Status write_png(const Mask& mask, const std::filesystem::path& path);

struct CompareOptions {
  int tolerance = 0;  // pixels whose every channel differs by at most this count as equal
};

// Result of comparing two images of the same size. Both are seen as RGBA (grey g is
// (g, g, g, 255), a missing alpha is 255), so a grey mask compares with an RGB copy of it.
// `diff` is RGB: a dimmed grey copy of A where the pixels agree, red where A is brighter
// (sum of R, G, B), blue where B is brighter, magenta where they differ with equal
// brightness (e.g. only in alpha or hue).
struct Comparison {
  size_t pixel_count = 0;
  size_t differing_count = 0;
  size_t a_brighter_count = 0;
  size_t b_brighter_count = 0;
  int max_difference = 0;  // largest per-channel difference over all pixels
  Image diff;

  double differing_percent() const {
    return pixel_count ? 100.0 * static_cast<double>(differing_count) / pixel_count : 0.0;
  }
};

// Compares `a` and `b` pixel by pixel. Errors: kRange when the sizes differ (the message
// gives both), kUsage for a malformed image.
geom::Result<Comparison> compare(const Image& a, const Image& b,
                                 const CompareOptions& options = {});

}  // namespace shadow
