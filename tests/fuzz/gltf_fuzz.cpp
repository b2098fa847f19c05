// SPDX-License-Identifier: GPL-3.0-or-later
// geom::load on .gltf text or a .glb container (by the GLB magic), with images decoded as
// the renderer asks for them. The input is the only file in its folder, so every URI it
// names either resolves to itself or must fail cleanly.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "geom/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto path = fuzz::write_input(fuzz::is_glb(bytes) ? "scene.glb" : "scene.gltf", bytes);
  fuzz::check_result(geom::load(path, {.images = geom::ImageData::kDecoded}));
  return 0;
}
