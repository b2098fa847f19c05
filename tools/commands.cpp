// SPDX-License-Identifier: GPL-3.0-or-later
// The table of subcommands. Each entry's setup function lives in its own file.
#include "command.hpp"

namespace tools {

std::function<int()> setup_check(CLI::App& app);
std::function<int()> setup_repair(CLI::App& app);
std::function<int()> setup_demo(CLI::App& app);
std::function<int()> setup_scene(CLI::App& app);
std::function<int()> setup_prep(CLI::App& app);
std::function<int()> setup_info(CLI::App& app);
#ifdef SHADOWKIT_HAVE_RENDERER
std::function<int()> setup_compare(CLI::App& app);
std::function<int()> setup_render(CLI::App& app);
std::function<int()> setup_bench(CLI::App& app);
#endif

std::span<const Command> commands() {
  static const Command kCommands[] = {
      {"check", "Validate meshes as shadow-volume blockers", setup_check},
      {"repair", "Repair a mesh into a valid blocker", setup_repair},
      {"demo", "Run the built-in demonstration", setup_demo},
      {"scene", "Write a procedural test scene (glTF)", setup_scene},
      {"prep", "Prepare a scene: verdicts, adjacency, k-d sub-objects, hierarchy (.glb)",
       setup_prep},
      {"info", "Summarise a prepared scene", setup_info},
#ifdef SHADOWKIT_HAVE_RENDERER
      {"compare", "Compare two PNG images (masks): differing pixels and a diff image",
       setup_compare},
      {"render", "Render a scene headless with one shadow method: image, mask, stats",
       setup_render},
      {"bench", "Time shadow methods per pass and shadow-map size, vs rt; table, JSON, plots",
       setup_bench},
#endif
  };
  return kCommands;
}

}  // namespace tools
