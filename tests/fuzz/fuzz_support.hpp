// SPDX-License-Identifier: GPL-3.0-or-later
// What every harness checks beyond "no crash": a reader returns either a scene whose arrays
// can be indexed without checks, or a one-line Error. Anything else aborts, which libFuzzer
// reports as a finding with the input that caused it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "geom/error.hpp"
#include "geom/scene.hpp"

namespace fuzz {

// Prints "fuzz invariant broken: what" and aborts.
[[noreturn]] void fail(const std::string& what);

// Checks the Error form (one line, a message) or, for a scene, the index ranges the rest of
// shadowkit relies on: faces, instances, materials, textures, decoded images, finite
// positions.
void check_error(const geom::Error& error);
void check_scene(const geom::Scene& scene);
void check_result(const geom::Result<geom::Scene>& result);

// Writes `bytes` to `name` inside a folder of its own, made once per process (removed at
// exit), for the readers that take a path: the glTF reader resolves URIs inside the scene's
// folder, so that folder holds nothing but the input.
std::filesystem::path write_input(const std::string& name, std::string_view bytes);

// Whether bytes start with the GLB magic "glTF".
bool is_glb(std::string_view bytes);

}  // namespace fuzz
