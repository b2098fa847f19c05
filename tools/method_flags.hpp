// SPDX-License-Identifier: GPL-3.0-or-later
// The per-method flags that render and bench share (--pcf, --hybrid-*, --izb-*, --cc-*,
// --asm-*, --dsm-*), declared once and bound to the shadow::MethodOptions they set.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "shadow/method.hpp"

namespace tools {

// Binds the flags to the options they set, in place: the defaults shown are the options'
// own. Leaves the others (shadow-map size, viz, ...) alone.
void add_method_flags(CLI::App& app, shadow::MethodOptions& options);

}  // namespace tools
