// SPDX-License-Identifier: GPL-3.0-or-later
// The GLSL files of libshadow/shaders, embedded at build time (embed_shaders.cmake).
#pragma once

#include <span>
#include <string_view>

namespace shadow::gl {

struct ShaderSource {
  const char* name;  // file name, e.g. "resolve.frag"
  const char* text;
};

// Every embedded shader file, in the order CMake lists them.
std::span<const ShaderSource> embedded_shaders();

}  // namespace shadow::gl
