// SPDX-License-Identifier: GPL-3.0-or-later
// One shadowkit subcommand: a name, a summary, its options, and what it runs.
#pragma once

#include <functional>
#include <span>

#include <CLI/CLI.hpp>

namespace tools {

// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;        // success; for check: every mesh is a valid blocker
inline constexpr int kExitInvalid = 1;   // the data is readable but fails (not a valid blocker)
inline constexpr int kExitBadInput = 2;  // unreadable input or bad usage

struct Command {
  const char* name;
  const char* summary;
  // Adds the subcommand's options to `app` and returns the function main calls after
  // parsing; the options live in state captured by that function.
  std::function<std::function<int()>(CLI::App& app)> setup;
};

// The table main walks; each entry is defined in its own file (check.cpp, repair.cpp, ...).
std::span<const Command> commands();

}  // namespace tools
