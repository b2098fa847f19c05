// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit: validate and repair shadow-volume blockers, prepare scenes, render hard shadows.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "command.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "shadowkit: validate and repair meshes as shadow-volume blockers, prepare scenes,\n"
      "and render hard shadows with every major method against a ray-traced reference.\n\n"
      "Exit codes: 0 success, 1 the data fails the check (e.g. not a valid blocker),\n"
      "2 unreadable input or bad usage.",
      "shadowkit"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "shadowkit 0.1.0");
  std::vector<std::function<int()>> runs;
  std::vector<CLI::App*> subs;
  for (const tools::Command& command : tools::commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.summary);
    runs.push_back(command.setup(*sub));
    // A subcommand's long description would flood the top-level list: keep the one-line
    // summary there and show the details below the subcommand's own options.
    const std::string details = sub->get_description();
    if (details != command.summary) {
      sub->description(command.summary);
      sub->footer("\n" + details);
    }
    subs.push_back(sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return tools::kExitBadInput;
  }
  for (size_t i = 0; i < subs.size(); ++i) {
    if (subs[i]->parsed()) {
      try {
        return runs[i]();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "shadowkit %s: internal error: %s\n", subs[i]->get_name().c_str(),
                     e.what());
        return tools::kExitBadInput;
      }
    }
  }
  return tools::kExitBadInput;
}
