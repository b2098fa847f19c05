// SPDX-License-Identifier: GPL-3.0-or-later
// A headless OpenGL 4.5 core context over EGL: the device platform first, Mesa surfaceless next.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "geom/error.hpp"

namespace shadow {

struct ContextOptions {
  bool try_device_platform = true;  // EGL_EXT_device_enumeration + EGL_PLATFORM_DEVICE_EXT
  bool try_surfaceless = true;      // EGL_PLATFORM_SURFACELESS_MESA (llvmpipe here)
  // KHR_debug output collected into log(); on by default in debug builds only.
#ifdef NDEBUG
  bool debug = false;
#else
  bool debug = true;
#endif
};

struct ContextInfo {
  std::string platform;  // "egl-device" or "egl-surfaceless"
  std::string vendor;
  std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;
  bool timer_query = false;          // GL_TIME_ELAPSED (core in 4.5)
  bool pipeline_statistics = false;  // ARB_pipeline_statistics_query
  bool depth_bounds_test = false;    // EXT_depth_bounds_test (absent on llvmpipe)
};

// Owns the EGL display and context and keeps it current on the creating thread. Move-only.
// Every other libshadow object needs a current Context and must die before it.
class Context {
 public:
  // Tries the EGL device platform (hardware devices first), then surfaceless Mesa, and
  // returns the first display that gives a 4.5 core context without a surface (FBOs only).
  // Error (kUnsupported) when none can: the message lists what each platform said, so
  // a user sees e.g. "no EGL device; surfaceless: eglInitialize failed".
  static geom::Result<Context> create(const ContextOptions& options = {});

  Context(Context&& other) noexcept;
  Context& operator=(Context&& other) noexcept;
  ~Context();

  const ContextInfo& info() const;
  // Makes this context current on the calling thread (creation already does).
  void make_current() const;
  // GL debug messages received since the last call (empty unless options.debug).
  std::vector<std::string> take_log();

  struct State;

 private:
  explicit Context(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace shadow
