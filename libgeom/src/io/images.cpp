// SPDX-License-Identifier: GPL-3.0-or-later
// The images a scene's materials use: read from inside the scene's folder or from the file's
// own buffers, bounded, checked and decoded with stb_image; and PNG encoding with
// stb_image_write. stb's decoder and encoder live here only.
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO  // bytes come through read_whole_file, so that every rule on files holds
#include <stb/stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop
#include <tbb/parallel_for.h>

#include <string>
#include <vector>

#include "geom/files.hpp"
#include "geom/io.hpp"
#include "geom/uri.hpp"
#include "io/io_internal.hpp"

namespace geom::io {
namespace {

constexpr uint64_t kMaxImageBytes = uint64_t{256} << 20;
constexpr int kMaxImageSide = 16384;

// The MIME type glTF names for the bytes, by their signature; empty for anything else.
std::string mime_type_of(const std::string& bytes) {
  if (bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) return "image/png";
  if (bytes.size() >= 3 && bytes.compare(0, 3, "\xff\xd8\xff") == 0) return "image/jpeg";
  return {};
}

// Why the image's bytes cannot be used; empty when they can (and then decoded if asked).
std::string check_and_decode(Image& image, ImageData what) {
  image.mime_type = mime_type_of(image.encoded);
  if (image.mime_type.empty()) return "not a PNG or JPEG image";
  const auto* data = reinterpret_cast<const stbi_uc*>(image.encoded.data());
  const int length = static_cast<int>(image.encoded.size());
  int width = 0, height = 0, channels = 0;
  if (!stbi_info_from_memory(data, length, &width, &height, &channels)) {
    return std::string("cannot decode: ") + stbi_failure_reason();
  }
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide) {
    return std::to_string(width) + "x" + std::to_string(height) + " pixels is more than " +
           std::to_string(kMaxImageSide) + " a side";
  }
  image.width = width;
  image.height = height;
  if (what != ImageData::kDecoded) return {};
  stbi_uc* pixels = stbi_load_from_memory(data, length, &width, &height, &channels, 4);
  if (pixels == nullptr) return std::string("cannot decode: ") + stbi_failure_reason();
  image.rgba.assign(pixels, pixels + size_t(width) * size_t(height) * 4);
  stbi_image_free(pixels);
  return {};
}

std::string image_label(const Image& image, size_t index) {
  std::string label = "image " + std::to_string(index);
  if (!image.uri.empty()) return label + " '" + image.uri + "'";
  if (!image.name.empty()) return label + " '" + image.name + "'";
  return label;
}

}  // namespace

void read_used_images(Scene& scene, const std::map<int, std::string>& embedded,
                      const std::filesystem::path& path, ImageData what) {
  if (what == ImageData::kNone) return;
  std::vector<uint8_t> used(scene.images.size(), 0);
  for (const Material& m : scene.materials) {
    if (m.base_color_texture.image < used.size()) used[m.base_color_texture.image] = 1;
  }
  // The bytes first, in order; then the decoding, which dominates a textured model's load,
  // one image per thread.
  std::vector<std::string> why(scene.images.size());
  for (size_t i = 0; i < scene.images.size(); ++i) {
    if (!used[i]) continue;
    Image& image = scene.images[i];
    if (const auto it = embedded.find(static_cast<int>(i)); it != embedded.end()) {
      if (it->second.size() > kMaxImageBytes) why[i] = "more than 256 MiB";
      image.encoded = it->second;
    } else if (image.uri.empty()) {
      why[i] = "no image data";
    } else {
      Result<std::filesystem::path> file = resolve_uri(path, image.uri, image_label(image, i));
      Result<std::string> bytes =
          file ? read_whole_file(*file, kMaxImageBytes) : Result<std::string>(file.error());
      if (bytes) {
        image.encoded = std::move(bytes).value();
      } else {
        why[i] = bytes.error().message;
      }
    }
  }
  tbb::parallel_for(size_t{0}, scene.images.size(), [&](size_t i) {
    if (used[i] && why[i].empty()) why[i] = check_and_decode(scene.images[i], what);
  });
  for (size_t i = 0; i < scene.images.size(); ++i) {
    if (why[i].empty()) continue;
    Image& image = scene.images[i];
    image = Image{image.name, image.uri, {}, {}, 0, 0, {}};
    scene.warnings.push_back(image_label(image, i) + ": " + why[i] +
                             "; its materials use their base colour factor alone");
  }
}

}  // namespace geom::io

namespace geom {

namespace {
void append_png_bytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                             static_cast<size_t>(size));
}
}  // namespace

std::string encode_png(int width, int height, int channels, const uint8_t* pixels) {
  std::string encoded;
  if (!stbi_write_png_to_func(append_png_bytes, &encoded, width, height, channels, pixels,
                              width * channels)) {
    return {};
  }
  return encoded;
}

}  // namespace geom
