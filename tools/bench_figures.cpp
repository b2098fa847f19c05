// SPDX-License-Identifier: GPL-3.0-or-later
#include "bench_figures.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <optional>
#include <system_error>
#include <vector>

#include "plot_script_path.hpp"

extern char** environ;

namespace tools {
namespace {

namespace fs = std::filesystem;

// plot_bench.py's exit status when its interpreter has no matplotlib (the script says so too).
constexpr int kExitNoMatplotlib = 3;
// A shell's status for a command it could not find or run.
constexpr int kExitNotFound = 127;

std::optional<fs::path> find_script() {
  std::error_code ec;
  const fs::path executable = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = executable.parent_path() / kPlotScriptFromBinDir;
    if (fs::is_regular_file(installed, ec)) return installed.lexically_normal();
  }
  if (fs::is_regular_file(kPlotScriptInSource, ec)) return fs::path(kPlotScriptInSource);
  return std::nullopt;
}

std::vector<std::string> interpreters() {
  if (const char* chosen = std::getenv("SHADOWKIT_PYTHON"); chosen && *chosen) return {chosen};
  return {"/usr/bin/python3", "python3"};
}

struct ChildRun {
  bool started = false;  // false: the program could not be run (not found, not executable)
  int exit_code = -1;    // -1: ended by a signal
  std::string err;       // all it wrote to stderr
};

std::string read_all(int fd) {
  std::string text;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      text.append(buffer, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      return text;
    }
  }
}

// Runs `args` (the program looked up on PATH when it has no slash) with stdin and stdout on
// /dev/null, since bench's own stdout is its table or its JSON, and stderr captured. The
// pipe is close-on-exec, so no other child started meanwhile keeps it open.
ChildRun run_quietly(std::vector<std::string> args) {
  int pipe_ends[2];
  if (::pipe2(pipe_ends, O_CLOEXEC) != 0) return {};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_ends[1], STDERR_FILENO);
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  const int spawned = ::posix_spawnp(&child, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_ends[1]);
  ChildRun run;
  if (spawned == 0) {
    run.err = read_all(pipe_ends[0]);
    int status = 0;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.started = run.exit_code != kExitNotFound;
  }
  ::close(pipe_ends[0]);
  return run;
}

std::string last_line(const std::string& text) {
  const size_t end = text.find_last_not_of("\n\r \t");
  if (end == std::string::npos) return "no message";
  const size_t begin = text.find_last_of('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end - begin);
}

std::string joined(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
  return text;
}

}  // namespace

geom::Result<FiguresDrawn> draw_figures(const fs::path& bench_json) {
  const std::optional<fs::path> script = find_script();
  if (!script) {
    return FiguresDrawn{.why_not = std::string("figures not drawn: plot_bench.py is neither in ") +
                                   kPlotScriptFromBinDir + " beside the executable nor at " +
                                   kPlotScriptInSource};
  }
  const std::vector<std::string> tried = interpreters();
  for (const std::string& python : tried) {
    const ChildRun run = run_quietly({python, script->string(), bench_json.string()});
    if (!run.started || run.exit_code == kExitNoMatplotlib) continue;
    if (run.exit_code == 0) return FiguresDrawn{.drawn = true};
    return geom::Error{.code = geom::ErrorCode::kIo,
                       .message = "figures: " + python + " " + script->string() +
                                  " failed: " + last_line(run.err)};
  }
  return FiguresDrawn{.why_not = "figures not drawn: no Python with matplotlib (tried " +
                                 joined(tried) +
                                 "); to draw them, apt-get install python3-matplotlib (or set "
                                 "SHADOWKIT_PYTHON) and run: python3 " +
                                 script->string() + " " + bench_json.string()};
}

}  // namespace tools
