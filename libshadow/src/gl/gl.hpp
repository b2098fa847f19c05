// SPDX-License-Identifier: GPL-3.0-or-later
// RAII, move-only GL object handles. The only place GL names are created and deleted.
#pragma once

#include <epoxy/gl.h>

#include <string>
#include <utility>

namespace shadow::gl {

// One GL object name owned by a handle; Kind supplies create and destroy.
template <class Kind>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  template <class... Args>
  static Handle create(Args... args) {
    return Handle(Kind::create(args...));
  }
  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_ != 0) Kind::destroy(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

struct BufferKind {
  static GLuint create();
  static void destroy(GLuint id);
};
struct VertexArrayKind {
  static GLuint create();
  static void destroy(GLuint id);
};
struct TextureKind {
  static GLuint create(GLenum target);
  static void destroy(GLuint id);
};
struct RenderbufferKind {
  static GLuint create();
  static void destroy(GLuint id);
};
struct FramebufferKind {
  static GLuint create();
  static void destroy(GLuint id);
};
struct QueryKind {
  static GLuint create(GLenum target);
  static void destroy(GLuint id);
};
struct ProgramKind {
  static GLuint create();
  static void destroy(GLuint id);
};

using Buffer = Handle<BufferKind>;
using VertexArray = Handle<VertexArrayKind>;
using Texture = Handle<TextureKind>;
using Renderbuffer = Handle<RenderbufferKind>;
using Framebuffer = Handle<FramebufferKind>;
using Query = Handle<QueryKind>;
using Program = Handle<ProgramKind>;

// A buffer holding `bytes` bytes copied from `data` (immutable storage, dynamic updates allowed).
Buffer make_buffer(const void* data, size_t bytes);

// A 2D texture with immutable storage of `format`, nearest filtering, clamped edges.
Texture make_texture_2d(GLenum internal_format, int width, int height);
// A view of `texture`'s one level (make_texture_2d's) as `internal_format` of its view class:
// the same texels read with another encoding (an sRGB target's bytes as RGBA8 for image
// load/store, which takes no sRGB format).
Texture make_texture_view(const Texture& texture, GLenum internal_format);

// The current context's GL_RENDERER ("" when the driver gives none).
std::string renderer_name();

}  // namespace shadow::gl
