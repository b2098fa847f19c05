// SPDX-License-Identifier: GPL-3.0-or-later
// Shader programs built from the embedded GLSL files, with variants by injected #defines.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>

#include "geom/error.hpp"
#include "gl/gl.hpp"

namespace shadow::gl {

struct Stage {
  GLenum type;            // GL_VERTEX_SHADER, GL_FRAGMENT_SHADER, GL_COMPUTE_SHADER, ...
  std::string_view file;  // an embedded shader's file name, e.g. "resolve.frag"
};

// Compiles and links the stages. Every stage gets "#define NAME" (or "NAME VALUE" when the
// string holds a space) for each of `defines`, inserted after its #version line, and
// `#include "file"` lines expanded from the embedded files. A compile or link failure
// returns an Error naming the file with the driver's log; it is a bug in our shaders or a
// driver without the features we need, never bad user input.
geom::Result<Program> build_program(std::initializer_list<Stage> stages,
                                    const std::vector<std::string>& defines = {});

// The text of one embedded file with #includes expanded; empty when there is no such file.
std::string shader_text(std::string_view file);

// Uniform setters by name (silently ignored when the uniform is optimised away).
void set_uniform(const Program& program, const char* name, const glm::mat4& value);
void set_uniform(const Program& program, const char* name, const glm::vec4& value);
void set_uniform(const Program& program, const char* name, const glm::vec3& value);
void set_uniform(const Program& program, const char* name, float value);
void set_uniform(const Program& program, const char* name, int value);
void set_uniform(const Program& program, const char* name, const glm::ivec2& value);

}  // namespace shadow::gl
