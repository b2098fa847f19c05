// SPDX-License-Identifier: GPL-3.0-or-later
// Test helper: runs the Khronos glTF-Validator (tests/tools/gltf_validate.mjs) on a file.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace testing_gltf {

struct ValidatorRun {
  bool skipped = false;  // node or npm (or, when allowed, the package) is not installed
  int exit_code = 0;     // 0: zero errors
  std::string output;
};

inline bool have_program(const char* name) {
  const std::string cmd = std::string("command -v ") + name + " >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

// Skips when node or npm is missing, or when the validator package is missing and
// SHADOWKIT_ALLOW_MISSING_GLTF_VALIDATOR=1; otherwise a missing package (exit 77) is a
// failure with a message naming scripts/install-gltf-validator.sh.
inline ValidatorRun run_gltf_validator(const std::filesystem::path& file) {
  ValidatorRun run;
  if (!have_program("node") || !have_program("npm")) {
    run.skipped = true;
    return run;
  }
  const std::string cmd = std::string("node '") + SHADOWKIT_SOURCE_DIR +
                          "/tests/tools/gltf_validate.mjs' '" + file.string() + "' 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    run.exit_code = -1;
    return run;
  }
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) run.output.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (run.exit_code == 77) {
    // scripts/test.sh sets this only after the npm install failed (no registry reachable),
    // having said so; anywhere else a missing validator is a failure.
    if (const char* allow = std::getenv("SHADOWKIT_ALLOW_MISSING_GLTF_VALIDATOR");
        allow != nullptr && std::string(allow) == "1") {
      run.skipped = true;
      return run;
    }
    run.output += "\ngltf-validator is not installed: run scripts/install-gltf-validator.sh";
  }
  return run;
}

}  // namespace testing_gltf
