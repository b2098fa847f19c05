// SPDX-License-Identifier: GPL-3.0-or-later
// The table of subcommands. Each entry's setup function lives in its own file.
#include "command.hpp"

namespace tools {

std::function<int()> setup_check(CLI::App& app);
std::function<int()> setup_repair(CLI::App& app);
std::function<int()> setup_demo(CLI::App& app);

std::span<const Command> commands() {
  static const Command kCommands[] = {
      {"check", "Validate meshes as shadow-volume blockers", setup_check},
      {"repair", "Repair a mesh into a valid blocker", setup_repair},
      {"demo", "Run the built-in demonstration", setup_demo},
  };
  return kCommands;
}

}  // namespace tools
