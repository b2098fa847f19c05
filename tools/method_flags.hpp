// SPDX-License-Identifier: GPL-3.0-or-later
// The per-method flags that render and bench share (--pcf, --hybrid-*, --izb-*, --cc-*,
// --asm-*, --dsm-*): declared
// once, applied to shadow::MethodOptions once.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "shadow/method.hpp"

namespace tools {

struct MethodFlags {
  bool pcf = false;
  bool hybrid_plain = false;
  bool hybrid_gaps = false;
  std::string hybrid_mask = "auto";
  std::string izb_backend = "cpu";  // MethodOptions' default (measured faster here)
  int izb_logical = 0;
  int izb_physical = 0;
  bool cc_light_culling = false;
  std::string cc_clamping = "continuous";
  int cc_slices = 8;
  int cc_leaf_triangles = 256;
  bool cc_paper_bounds = false;
  bool cc_zfail = false;
  double asm_memory_mb = 16.0;
  int asm_refine_steps = 0;
  double asm_texels_per_pixel = 4.0;
  double asm_boundary_texels = 2048.0;
  int dsm_size = 768;
  int dsm_samples = 10;
  double dsm_error = 0.01;
};

void add_method_flags(CLI::App& app, MethodFlags& flags);

// Sets the options the flags name; leaves the others (shadow-map size, viz, ...) alone.
void apply_method_flags(const MethodFlags& flags, shadow::MethodOptions& options);

}  // namespace tools
