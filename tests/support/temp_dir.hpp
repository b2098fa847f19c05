// SPDX-License-Identifier: GPL-3.0-or-later
// Temporary directories for tests that write files: one per test program (TempDir) or one
// per test (the TempDirTest fixture). Both are made with make_temp_dir (cli_runner.hpp).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "support/cli_runner.hpp"

namespace testing_support {

// A fresh, empty directory that is removed, with everything in it, when this object goes.
// A function-local `static const TempDir` gives one directory for the whole test program,
// removed at exit.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix) : path_(make_temp_dir(prefix)) {}
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A fixture giving each test an empty directory `dir_` (named after the test suite),
// removed after the test. Use it by name: `using PrepCli = testing_support::TempDirTest;`.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        make_temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // The path of `name` inside the test's directory.
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Writes `text` to `name` inside the test's directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    write_file(dir_ / name, text);
    return path(name);
  }

  std::filesystem::path dir_;
};

}  // namespace testing_support
