// SPDX-License-Identifier: GPL-3.0-or-later
// The rendering half of `shadowkit demo` (built with the renderer only).
#pragma once

#include <filesystem>

namespace tools {

struct RenderDemoOptions {
  std::filesystem::path out_dir;
  int width = 800;
  int height = 600;
};

// Makes the cage scene, prepares it, renders it with every registered method, writes each
// method's image and mask PNG to out_dir, and prints a table (method, GPU ms, overdraw,
// mask pixels differing from rt). Returns an exit code.
int run_render_demo(const RenderDemoOptions& options);

}  // namespace tools
