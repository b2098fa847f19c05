// SPDX-License-Identifier: GPL-3.0-or-later
#include "shadow/image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>

#include "geom/files.hpp"
#include "geom/io.hpp"

// stb's PNG decoder and encoder are libgeom's (io/images.cpp): geom::encode_png.
#define STBI_NO_STDIO  // we read files ourselves, so errors name the file
#include <stb/stb_image.h>

namespace shadow {
namespace {

// Frames are at most 16384 pixels a side (shadow::make_frame), and so is every PNG that
// compare reads; a PNG of that size compresses to far less than this many bytes.
constexpr int kMaxImageSide = 16384;
constexpr uint64_t kMaxPngBytes = uint64_t{1} << 31;

geom::Error error(geom::ErrorCode code, std::string message, const std::filesystem::path& path) {
  return geom::Error{.code = code, .message = std::move(message), .file = path.string()};
}

bool well_formed(const Image& image) {
  return image.width > 0 && image.height > 0 && image.channels >= 1 && image.channels <= 4 &&
         image.pixels.size() ==
             static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * image.channels;
}

// RGBA of pixel i, whatever the channel count.
void rgba(const Image& image, size_t i, int out[4]) {
  const uint8_t* p = &image.pixels[i * image.channels];
  switch (image.channels) {
    case 1:
      out[0] = out[1] = out[2] = p[0], out[3] = 255;
      break;
    case 2:
      out[0] = out[1] = out[2] = p[0], out[3] = p[1];
      break;
    case 3:
      out[0] = p[0], out[1] = p[1], out[2] = p[2], out[3] = 255;
      break;
    default:
      out[0] = p[0], out[1] = p[1], out[2] = p[2], out[3] = p[3];
      break;
  }
}

}  // namespace

Image to_image(const Mask& mask) {
  return Image{.width = mask.width, .height = mask.height, .channels = 1, .pixels = mask.pixels};
}

Image to_image(const VisibilityImage& visibility) {
  Image image{.width = visibility.width, .height = visibility.height, .channels = 1};
  image.pixels.resize(visibility.values.size());
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    image.pixels[i] =
        static_cast<uint8_t>(std::lround(std::clamp(visibility.values[i], 0.0f, 1.0f) * 255.0f));
  }
  return image;
}

VisibilityImage to_visibility(const Image& image) {
  VisibilityImage out{.width = image.width, .height = image.height};
  out.values.resize(static_cast<size_t>(image.width) * image.height);
  for (size_t i = 0; i < out.values.size(); ++i) {
    out.values[i] = static_cast<float>(image.pixels[i * image.channels]) / 255.0f;
  }
  return out;
}

VisibilityError visibility_error(const VisibilityImage& a, const VisibilityImage& b) {
  SHADOWKIT_ASSERT(a.values.size() == b.values.size());
  VisibilityError error{.pixel_count = a.values.size()};
  double sum = 0.0;
  for (size_t i = 0; i < a.values.size(); ++i) {
    const double d = std::abs(static_cast<double>(a.values[i]) - b.values[i]);
    sum += d * d;
    error.max = std::max(error.max, d);
  }
  if (!a.values.empty()) error.rms = std::sqrt(sum / static_cast<double>(a.values.size()));
  return error;
}

geom::Result<Image> read_png(const std::filesystem::path& path) {
  geom::Result<std::string> bytes = geom::read_whole_file(path, kMaxPngBytes);
  if (!bytes) return bytes.error();
  if (bytes->empty()) return error(geom::ErrorCode::kFormat, "empty file, not a PNG", path);
  const auto* encoded = reinterpret_cast<const stbi_uc*>(bytes->data());
  const int length = static_cast<int>(bytes->size());
  // The header's size is checked before anything is decoded: a few hundred bytes may
  // declare gigapixels.
  int declared_width = 0, declared_height = 0, declared_channels = 0;
  if (stbi_info_from_memory(encoded, length, &declared_width, &declared_height,
                            &declared_channels) &&
      (declared_width > kMaxImageSide || declared_height > kMaxImageSide)) {
    return error(geom::ErrorCode::kRange,
                 "declares " + std::to_string(declared_width) + "x" +
                     std::to_string(declared_height) + " pixels, more than the " +
                     std::to_string(kMaxImageSide) + "x" + std::to_string(kMaxImageSide) +
                     " any frame has",
                 path);
  }
  int width = 0, height = 0, channels = 0;
  stbi_uc* data = stbi_load_from_memory(encoded, length, &width, &height, &channels, 0);
  if (!data) {
    return error(geom::ErrorCode::kFormat,
                 std::string("not a readable PNG: ") + stbi_failure_reason(), path);
  }
  Image image{.width = width, .height = height, .channels = channels};
  image.pixels.assign(data, data + static_cast<size_t>(width) * height * channels);
  stbi_image_free(data);
  return image;
}

geom::Result<std::string> encode_png(const Image& image) {
  if (!well_formed(image)) {
    return geom::Error{.code = geom::ErrorCode::kUsage,
                       .message = "image of " + std::to_string(image.width) + "x" +
                                  std::to_string(image.height) + "x" +
                                  std::to_string(image.channels) + " with " +
                                  std::to_string(image.pixels.size()) + " bytes cannot be written"};
  }
  std::string encoded =
      geom::encode_png(image.width, image.height, image.channels, image.pixels.data());
  if (encoded.empty()) {
    return geom::Error{.code = geom::ErrorCode::kIo, .message = "PNG encoding failed"};
  }
  return encoded;
}

geom::Status write_png(const Image& image, const std::filesystem::path& path) {
  geom::Result<std::string> encoded = encode_png(image);
  if (!encoded) {
    geom::Error e = encoded.error();
    e.file = path.string();
    return e;
  }
  return geom::write_whole_file(path, *encoded);
}

geom::Status write_png(const Mask& mask, const std::filesystem::path& path) {
  return write_png(to_image(mask), path);
}

geom::Result<Comparison> compare(const Image& a, const Image& b, const CompareOptions& options) {
  if (!well_formed(a) || !well_formed(b)) {
    return geom::Error{.code = geom::ErrorCode::kUsage, .message = "malformed image"};
  }
  if (a.width != b.width || a.height != b.height) {
    return geom::Error{.code = geom::ErrorCode::kRange,
                       .message = "image sizes differ: " + std::to_string(a.width) + "x" +
                                  std::to_string(a.height) + " and " + std::to_string(b.width) +
                                  "x" + std::to_string(b.height)};
  }
  Comparison result;
  result.pixel_count = static_cast<size_t>(a.width) * a.height;
  result.diff = Image{.width = a.width, .height = a.height, .channels = 3};
  result.diff.pixels.resize(result.pixel_count * 3);
  for (size_t i = 0; i < result.pixel_count; ++i) {
    int pa[4], pb[4];
    rgba(a, i, pa);
    rgba(b, i, pb);
    int largest = 0;
    for (int c = 0; c < 4; ++c) largest = std::max(largest, std::abs(pa[c] - pb[c]));
    result.max_difference = std::max(result.max_difference, largest);
    uint8_t* out = &result.diff.pixels[3 * i];
    if (largest <= options.tolerance) {
      // Dimmed so that the red and blue of differences stand out.
      const uint8_t grey = static_cast<uint8_t>(32 + (pa[0] + pa[1] + pa[2]) / 6);
      out[0] = out[1] = out[2] = grey;
      continue;
    }
    ++result.differing_count;
    const int brightness_a = pa[0] + pa[1] + pa[2], brightness_b = pb[0] + pb[1] + pb[2];
    if (brightness_a > brightness_b) {
      ++result.a_brighter_count;
      out[0] = 255, out[1] = 0, out[2] = 0;
    } else if (brightness_b > brightness_a) {
      ++result.b_brighter_count;
      out[0] = 0, out[1] = 64, out[2] = 255;
    } else {
      out[0] = 255, out[1] = 0, out[2] = 255;
    }
  }
  return result;
}

}  // namespace shadow
