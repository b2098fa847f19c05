// SPDX-License-Identifier: GPL-3.0-or-later
// EGL headless context. <epoxy/egl.h> rather than <EGL/egl.h>, so that epoxy's GL header and
// its EGL dispatch agree (checked with Debian 12's packages: <EGL/egl.h> next to epoxy's GL
// header does not).
#include "shadow/context.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstring>
#include <mutex>
#include <string>
#include <vector>

namespace shadow {

struct Context::State {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  ContextInfo info;
  std::mutex log_mutex;
  std::vector<std::string> log;
};

namespace {

const char* egl_error_name(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error";
  }
}

bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

void GLAPIENTRY debug_callback(GLenum, GLenum type, GLuint, GLenum severity, GLsizei,
                               const GLchar* message, const void* user) {
  if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
  auto* state = static_cast<Context::State*>(const_cast<void*>(user));
  std::lock_guard lock(state->log_mutex);
  std::string prefix = type == GL_DEBUG_TYPE_ERROR ? "GL error: " : "GL: ";
  state->log.push_back(prefix + message);
}

// Initializes `display` and makes a 4.5 core context current on it without a surface.
// Returns an empty string on success, else what failed.
std::string try_display(EGLDisplay display, bool debug, Context::State& state) {
  if (display == EGL_NO_DISPLAY) return "no display";
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
    return std::string("eglInitialize failed (") + egl_error_name(eglGetError()) + ")";
  }
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  if (!has_extension(extensions, "EGL_KHR_surfaceless_context") ||
      !has_extension(extensions, "EGL_KHR_no_config_context")) {
    eglTerminate(display);
    return "lacks EGL_KHR_surfaceless_context or EGL_KHR_no_config_context";
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    eglTerminate(display);
    return "no desktop OpenGL API";
  }
  std::vector<EGLint> attributes = {
      EGL_CONTEXT_MAJOR_VERSION,       4,
      EGL_CONTEXT_MINOR_VERSION,       5,
      EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT};
  if (debug) {
    attributes.push_back(EGL_CONTEXT_OPENGL_DEBUG);
    attributes.push_back(EGL_TRUE);
  }
  attributes.push_back(EGL_NONE);
  EGLContext context =
      eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes.data());
  if (context == EGL_NO_CONTEXT) {
    std::string why =
        std::string("no OpenGL 4.5 core context (") + egl_error_name(eglGetError()) + ")";
    eglTerminate(display);
    return why;
  }
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    eglDestroyContext(display, context);
    eglTerminate(display);
    return "eglMakeCurrent without a surface failed";
  }
  state.display = display;
  state.context = context;
  return {};
}

}  // namespace

geom::Result<Context> Context::create(const ContextOptions& options) {
  auto state = std::make_unique<State>();
  std::string failures;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  bool made = false;
  if (options.try_device_platform) {
    if (has_extension(client, "EGL_EXT_device_enumeration") &&
        has_extension(client, "EGL_EXT_platform_device")) {
      EGLDeviceEXT devices[16];
      EGLint count = 0;
      eglQueryDevicesEXT(16, devices, &count);
      // Hardware devices first: Mesa also lists a software device, which surfaceless covers.
      std::vector<EGLDeviceEXT> ordered;
      for (int pass = 0; pass < 2; ++pass) {
        for (EGLint i = 0; i < count; ++i) {
          const char* ext = eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS);
          bool software = has_extension(ext, "EGL_MESA_device_software");
          if (software == (pass == 1)) ordered.push_back(devices[i]);
        }
      }
      for (EGLDeviceEXT device : ordered) {
        EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
        std::string why = try_display(display, options.debug, *state);
        if (why.empty()) {
          state->info.platform = "egl-device";
          made = true;
          break;
        }
        failures += "device: " + why + "; ";
      }
      if (ordered.empty()) failures += "no EGL device; ";
    } else {
      failures += "no EGL device enumeration; ";
    }
  }
  if (!made && options.try_surfaceless) {
    if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
      EGLDisplay display =
          eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      std::string why = try_display(display, options.debug, *state);
      if (why.empty()) {
        state->info.platform = "egl-surfaceless";
        made = true;
      } else {
        failures += "surfaceless: " + why;
      }
    } else {
      failures += "no EGL_MESA_platform_surfaceless";
    }
  }
  if (!made) {
    return geom::Error{.code = geom::ErrorCode::kUnsupported,
                       .message = "cannot create a headless OpenGL 4.5 context: " + failures};
  }
  ContextInfo& info = state->info;
  info.vendor = reinterpret_cast<const char*>(glGetString(GL_VENDOR));
  info.renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  info.version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  info.timer_query = epoxy_gl_version() >= 33 || epoxy_has_gl_extension("GL_ARB_timer_query");
  info.pipeline_statistics =
      epoxy_gl_version() >= 46 || epoxy_has_gl_extension("GL_ARB_pipeline_statistics_query");
  info.depth_bounds_test = epoxy_has_gl_extension("GL_EXT_depth_bounds_test");
  if (options.debug) {
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(debug_callback, state.get());
  }
  return Context(std::move(state));
}

Context::Context(std::unique_ptr<State> state) : state_(std::move(state)) {}
Context::Context(Context&& other) noexcept = default;
Context& Context::operator=(Context&& other) noexcept = default;

Context::~Context() {
  if (!state_) return;
  if (state_->context != EGL_NO_CONTEXT) {
    eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(state_->display, state_->context);
  }
  // Not eglTerminate: Mesa shares displays per platform, and another Context may use it.
}

const ContextInfo& Context::info() const {
  return state_->info;
}

void Context::make_current() const {
  eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, state_->context);
}

std::vector<std::string> Context::take_log() {
  std::lock_guard lock(state_->log_mutex);
  return std::exchange(state_->log, {});
}

}  // namespace shadow
