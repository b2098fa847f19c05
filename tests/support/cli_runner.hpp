// SPDX-License-Identifier: GPL-3.0-or-later
// Running the real shadowkit binary from tests, and finding the shared corpus.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace testing_support {

struct CliResult {
  int exit_code = -1;  // -1 when the process did not exit normally (crash, signal)
  int signal = 0;      // the signal that ended it, when it crashed
  std::string out;     // stdout
  std::string err;     // stderr
};

// Runs SHADOWKIT_CLI with `args` (no shell: arguments are passed as they are), stdin closed.
CliResult run_cli(const std::vector<std::string>& args);

// $SHADOWKIT_CORPUS, else SHADOWKIT_SOURCE_DIR/../shared/corpus; nullopt when absent.
std::optional<std::filesystem::path> corpus_dir();

// A fresh, empty temporary directory for one test (removed by the caller or left in /tmp).
std::filesystem::path make_temp_dir(const std::string& prefix);

// Whole file as bytes.
std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, const std::string& bytes);

// Non-empty lines of `text`.
std::vector<std::string> lines_of(const std::string& text);

}  // namespace testing_support
