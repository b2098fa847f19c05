// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: the checksum member of the SHADOWKIT_prepared extension, shared by its writer,
// its reader and the prepared-scene fuzz harness (which must pass it to reach past it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace geom::gltf {

// "fnv1a64:<16 hex digits>" of the document without its checksum member and of buffer 0.
// Precondition: doc["extensions"]["SHADOWKIT_prepared"] is an object.
std::string prepared_checksum(const nlohmann::json& doc, const std::vector<uint8_t>& bin);

}  // namespace geom::gltf
