// SPDX-License-Identifier: GPL-3.0-or-later
// `shadowkit repair` on every mesh and scene file of the corpus (the public glTF sample
// models included), one test each: no crash and no hang (ctest's timeout), an exit code of
// 0, 1 or 2, a one-line error naming the file for 2, and for 0 an output that `check`
// calls a valid blocker. The output format turns with the file's place in the sorted list,
// so the sweep writes every format (float32 ones included) at the cost of one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "geom/io.hpp"
#include "support/cli_runner.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using testing_support::CliResult;
using testing_support::run_cli;

// The corpus files a user could hand to repair, relative to the corpus, sorted.
std::vector<std::string> corpus_files() {
  std::vector<std::string> files;
  const std::optional<fs::path> dir = testing_support::corpus_dir();
  if (!dir) return files;
  static const std::set<std::string> kFormats = {".obj", ".ply", ".off", ".stl", ".gltf", ".glb"};
  for (const auto& entry : fs::recursive_directory_iterator(*dir)) {
    if (entry.is_regular_file() && kFormats.count(geom::extension_of(entry.path()))) {
      files.push_back(fs::relative(entry.path(), *dir).generic_string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

class RepairSweep : public ::testing::TestWithParam<std::string> {};

std::string output_format(const std::string& file) {
  static const char* kFormats[] = {".ply", ".glb", ".stl", ".obj", ".gltf", ".off"};
  const std::vector<std::string> files = corpus_files();
  const size_t place = std::find(files.begin(), files.end(), file) - files.begin();
  return kFormats[place % std::size(kFormats)];
}

TEST_P(RepairSweep, EndsWithAnHonestExitCode) {
  const fs::path input = *testing_support::corpus_dir() / GetParam();
  const testing_support::TempDir dir("repair_sweep");
  const std::string out = (dir.path() / ("out" + output_format(GetParam()))).string();
  const CliResult r = run_cli({"repair", input.string(), "-o", out});
  ASSERT_EQ(r.signal, 0) << "crashed: " << r.err;
  ASSERT_GE(r.exit_code, 0);
  ASSERT_LE(r.exit_code, 2) << r.err;
  if (r.exit_code == 2) {
    EXPECT_EQ(testing_support::lines_of(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(input.filename().string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    return;
  }
  ASSERT_TRUE(fs::exists(out)) << r.out;
  if (r.exit_code == 0) {
    const CliResult check = run_cli({"check", out});
    EXPECT_EQ(check.exit_code, 0) << "repair called it valid, check does not: " << check.out;
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, RepairSweep, ::testing::ValuesIn(corpus_files()), test_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RepairSweep);

TEST(RepairSweepCorpus, IsThere) {
  if (corpus_files().empty()) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
}

}  // namespace
