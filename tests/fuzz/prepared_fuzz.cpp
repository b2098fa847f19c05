// SPDX-License-Identifier: GPL-3.0-or-later
// geom::read_prepared on a .glb. A mutated prepared file almost never keeps its checksum,
// so when the input parses as a GLB with a SHADOWKIT_prepared object, the harness writes
// the checksum it needs; that lets mutations reach the array checks behind it. Inputs that
// do not parse go to the reader as they are.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "geom/prepared.hpp"
#include "gltf/glb.hpp"
#include "gltf/prepared_checksum.hpp"

namespace {

std::string with_valid_checksum(const std::string& bytes) {
  geom::Result<geom::gltf::Document> doc = geom::gltf::parse_glb(bytes, "fuzz-input");
  if (!doc) return bytes;
  nlohmann::json& json = doc->json;
  if (!json.contains("extensions") || !json["extensions"].is_object()) return bytes;
  nlohmann::json& extensions = json["extensions"];
  if (!extensions.contains(geom::kPreparedExtension) ||
      !extensions[geom::kPreparedExtension].is_object()) {
    return bytes;
  }
  extensions[geom::kPreparedExtension]["checksum"] = geom::gltf::prepared_checksum(json, doc->bin);
  return geom::gltf::glb_bytes(*doc);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const auto path = fuzz::write_input("scene.glb", with_valid_checksum(bytes));
  geom::Result<geom::PreparedScene> prepared = geom::read_prepared(path);
  if (prepared) {
    fuzz::check_scene(prepared->scene);
  } else {
    fuzz::check_error(prepared.error());
  }
  return 0;
}
