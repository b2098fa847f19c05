// SPDX-License-Identifier: GPL-3.0-or-later
#include "gl/gl.hpp"

namespace shadow::gl {
namespace {

// One name from a glCreate* call (the epoxy pointer it names).
GLuint created(void (*create)(GLsizei, GLuint*)) {
  GLuint id = 0;
  create(1, &id);
  return id;
}
GLuint created(GLenum target, void (*create)(GLenum, GLsizei, GLuint*)) {
  GLuint id = 0;
  create(target, 1, &id);
  return id;
}

}  // namespace

GLuint BufferKind::create() {
  return created(glCreateBuffers);
}
void BufferKind::destroy(GLuint id) {
  glDeleteBuffers(1, &id);
}

GLuint VertexArrayKind::create() {
  return created(glCreateVertexArrays);
}
void VertexArrayKind::destroy(GLuint id) {
  glDeleteVertexArrays(1, &id);
}

GLuint TextureKind::create(GLenum target) {
  return created(target, glCreateTextures);
}
void TextureKind::destroy(GLuint id) {
  glDeleteTextures(1, &id);
}

GLuint RenderbufferKind::create() {
  return created(glCreateRenderbuffers);
}
void RenderbufferKind::destroy(GLuint id) {
  glDeleteRenderbuffers(1, &id);
}

GLuint FramebufferKind::create() {
  return created(glCreateFramebuffers);
}
void FramebufferKind::destroy(GLuint id) {
  glDeleteFramebuffers(1, &id);
}

GLuint QueryKind::create(GLenum target) {
  return created(target, glCreateQueries);
}
void QueryKind::destroy(GLuint id) {
  glDeleteQueries(1, &id);
}

GLuint ProgramKind::create() {
  return glCreateProgram();
}
void ProgramKind::destroy(GLuint id) {
  glDeleteProgram(id);
}

Buffer make_buffer(const void* data, size_t bytes) {
  Buffer buffer = Buffer::create();
  // Zero-sized storage is an error in GL; keep one byte so empty geometry stays valid.
  glNamedBufferStorage(buffer.id(), bytes == 0 ? 1 : static_cast<GLsizeiptr>(bytes),
                       bytes == 0 ? nullptr : data, GL_DYNAMIC_STORAGE_BIT);
  return buffer;
}

Texture make_texture_2d(GLenum internal_format, int width, int height) {
  Texture texture = Texture::create(GL_TEXTURE_2D);
  glTextureStorage2D(texture.id(), 1, internal_format, width, height);
  glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

Texture make_texture_view(const Texture& texture, GLenum internal_format) {
  GLuint id = 0;
  glGenTextures(1, &id);  // a view needs a name that was never bound
  glTextureView(id, GL_TEXTURE_2D, texture.id(), internal_format, 0, 1, 0, 1);
  return Texture(id);
}

std::string renderer_name() {
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return name != nullptr ? name : "";
}

}  // namespace shadow::gl
