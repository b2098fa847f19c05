// SPDX-License-Identifier: GPL-3.0-or-later
#include "gl/program.hpp"

#include <glm/gtc/type_ptr.hpp>

#include "gl/shader_sources.hpp"

namespace shadow::gl {
namespace {

std::string_view raw_text(std::string_view file) {
  for (const ShaderSource& source : embedded_shaders()) {
    if (file == source.name) return source.text;
  }
  return {};
}

// One level of #include is all the shaders use; deeper nesting is expanded recursively.
std::string expand_includes(std::string_view text, int depth) {
  std::string out;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    constexpr std::string_view kInclude = "#include \"";
    if (depth < 4 && line.substr(0, kInclude.size()) == kInclude) {
      size_t close = line.find('"', kInclude.size());
      std::string_view name = line.substr(kInclude.size(), close - kInclude.size());
      out += expand_includes(raw_text(name), depth + 1);
    } else {
      out.append(line);
    }
    out += '\n';
    start = end + 1;
  }
  return out;
}

std::string with_defines(const std::string& text, const std::vector<std::string>& defines) {
  size_t version_end = text.find('\n');
  if (text.rfind("#version", 0) != 0 || version_end == std::string::npos) return text;
  std::string out = text.substr(0, version_end + 1);
  for (const std::string& define : defines) out += "#define " + define + "\n";
  // Keep the driver's line numbers pointing into the file.
  out += "#line 2\n";
  out += text.substr(version_end + 1);
  return out;
}

std::string info_log(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program) {
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  } else {
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  }
  std::string log(static_cast<size_t>(length > 0 ? length : 1), '\0');
  if (is_program) {
    glGetProgramInfoLog(object, length, nullptr, log.data());
  } else {
    glGetShaderInfoLog(object, length, nullptr, log.data());
  }
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

}  // namespace

std::string shader_text(std::string_view file) {
  std::string_view raw = raw_text(file);
  if (raw.empty()) return {};
  return expand_includes(raw, 0);
}

geom::Result<Program> build_program(std::initializer_list<Stage> stages,
                                    const std::vector<std::string>& defines) {
  Program program = Program::create();
  std::vector<GLuint> shaders;
  std::string defines_text;
  for (const std::string& d : defines) defines_text += (defines_text.empty() ? "" : " ") + d;
  geom::Error error{.code = geom::ErrorCode::kUnsupported};
  bool failed = false;
  for (const Stage& stage : stages) {
    std::string text = shader_text(stage.file);
    if (text.empty()) {
      error.message = "no embedded shader of that name";
      error.file = std::string(stage.file);
      failed = true;
      break;
    }
    text = with_defines(text, defines);
    GLuint shader = glCreateShader(stage.type);
    const char* source = text.c_str();
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    shaders.push_back(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
      error.message = "shader does not compile [" + defines_text + "]: " + info_log(shader, false);
      error.file = std::string(stage.file);
      failed = true;
      break;
    }
    glAttachShader(program.id(), shader);
  }
  if (!failed) {
    glLinkProgram(program.id());
    GLint ok = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
      error.message =
          "program does not link [" + defines_text + "]: " + info_log(program.id(), true);
      failed = true;
    }
  }
  for (GLuint shader : shaders) glDeleteShader(shader);
  if (failed) return error;
  return program;
}

void set_uniform(const Program& program, const char* name, const glm::mat4& value) {
  glProgramUniformMatrix4fv(program.id(), glGetUniformLocation(program.id(), name), 1, GL_FALSE,
                            glm::value_ptr(value));
}
void set_uniform(const Program& program, const char* name, const glm::vec4& value) {
  glProgramUniform4fv(program.id(), glGetUniformLocation(program.id(), name), 1,
                      glm::value_ptr(value));
}
void set_uniform(const Program& program, const char* name, const glm::vec3& value) {
  glProgramUniform3fv(program.id(), glGetUniformLocation(program.id(), name), 1,
                      glm::value_ptr(value));
}
void set_uniform(const Program& program, const char* name, float value) {
  glProgramUniform1f(program.id(), glGetUniformLocation(program.id(), name), value);
}
void set_uniform(const Program& program, const char* name, int value) {
  glProgramUniform1i(program.id(), glGetUniformLocation(program.id(), name), value);
}
void set_uniform(const Program& program, const char* name, const glm::ivec2& value) {
  glProgramUniform2i(program.id(), glGetUniformLocation(program.id(), name), value.x, value.y);
}

}  // namespace shadow::gl
