// SPDX-License-Identifier: GPL-3.0-or-later
// The `shadowkit check` command as a user and a script see it: exit codes, the JSON
// interface, one-line errors, and the whole corpus without a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "support/cli_runner.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"

namespace {

using testing_support::CliResult;
using testing_support::run_cli;
namespace fs = std::filesystem;

// A closed tetrahedron, outward, as OBJ.
const char* kTetrahedron =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

// The same tetrahedron with every face on its own three vertices (as STL stores it).
const char* kTetrahedronSoup =
    "v 0 0 0\nv 0 1 0\nv 1 0 0\n"
    "v 0 0 0\nv 1 0 0\nv 0 0 1\n"
    "v 0 0 0\nv 0 0 1\nv 0 1 0\n"
    "v 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 2 3\nf 4 5 6\nf 7 8 9\nf 10 11 12\n";

// Three faces of the tetrahedron: one boundary loop.
const char* kOpenTetrahedron = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n";

// Each test gets its own empty directory dir_, with path() and write().
using CheckCli = testing_support::TempDirTest;

TEST_F(CheckCli, ValidBlockerExitsZeroWithDocumentedJsonKeys) {
  const std::string file = write("tet.obj", kTetrahedron);
  CliResult r = run_cli({"check", "--json", file});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["files"].size(), 1u);
  const nlohmann::json& f = doc["files"][0];
  EXPECT_EQ(f["file"], file);
  ASSERT_EQ(f["meshes"].size(), 1u);
  const nlohmann::json& m = f["meshes"][0];
  for (const char* key :
       {"name", "vertices", "faces", "merged_vertices", "degenerate_faces", "duplicate_faces",
        "boundary_edges", "boundary_loops", "nonmanifold_edges", "nonmanifold_vertices",
        "orientation_consistent", "outward", "components", "self_intersecting_pairs",
        "valid_blocker", "problems"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  EXPECT_EQ(m["vertices"], 4);
  EXPECT_EQ(m["faces"], 4);
  EXPECT_EQ(m["boundary_edges"], 0);
  EXPECT_EQ(m["outward"], true);
  EXPECT_EQ(m["components"], 1);
  EXPECT_EQ(m["self_intersecting_pairs"], 0);
  EXPECT_EQ(m["valid_blocker"], true);
  EXPECT_TRUE(m["problems"].empty());
}

TEST_F(CheckCli, OpenMeshExitsOneAndLocatesTheBoundary) {
  const std::string file = write("open.obj", kOpenTetrahedron);
  CliResult r = run_cli({"check", "--json", file});
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json m = nlohmann::json::parse(r.out)["files"][0]["meshes"][0];
  EXPECT_EQ(m["valid_blocker"], false);
  EXPECT_EQ(m["boundary_edges"], 3);
  EXPECT_EQ(m["boundary_loops"], 1);
  EXPECT_TRUE(m["outward"].is_null());
  bool found = false;
  for (const nlohmann::json& p : m["problems"]) {
    if (p["kind"] != "boundary_edges") continue;
    found = true;
    EXPECT_EQ(p["count"], 3);
    ASSERT_FALSE(p["samples"].empty());
    EXPECT_EQ(p["samples"][0]["position"].size(), 3u);
  }
  EXPECT_TRUE(found) << r.out;
}

TEST_F(CheckCli, TableIsTheDefaultAndNamesTheVerdict) {
  const std::string file = write("open.obj", kOpenTetrahedron);
  CliResult r = run_cli({"check", file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("boundary loops"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("NOT a blocker"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("triangle-soup"), std::string::npos) << r.out;
}

TEST_F(CheckCli, WeldByPositionUnlessAskedNotTo) {
  const std::string file = write("soup.obj", kTetrahedronSoup);
  CliResult welded = run_cli({"check", "--json", file});
  ASSERT_EQ(welded.exit_code, 0) << welded.out << welded.err;
  const nlohmann::json m = nlohmann::json::parse(welded.out)["files"][0]["meshes"][0];
  EXPECT_EQ(m["merged_vertices"], 8);
  EXPECT_EQ(m["valid_blocker"], true);

  CliResult raw = run_cli({"check", "--json", "--no-weld", file});
  ASSERT_EQ(raw.exit_code, 1);
  const nlohmann::json n = nlohmann::json::parse(raw.out)["files"][0]["meshes"][0];
  EXPECT_EQ(n["merged_vertices"], 0);
  EXPECT_EQ(n["boundary_edges"], 12);
  EXPECT_EQ(n["components"], 4);
}

TEST_F(CheckCli, UnreadableInputIsOneLineNamingTheFileAndExitTwo) {
  const std::string good = write("tet.obj", kTetrahedron);
  const std::string missing = (dir_ / "missing.obj").string();
  const std::string bad = write("bad.obj", "v 0 0 0\nf 1 2 3\n");
  CliResult r = run_cli({"check", "--json", good, missing, bad});
  EXPECT_EQ(r.exit_code, 2);
  const std::vector<std::string> lines = testing_support::lines_of(r.err);
  ASSERT_EQ(lines.size(), 2u) << r.err;
  EXPECT_NE(lines[0].find(missing), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find(bad), std::string::npos) << lines[1];
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["files"].size(), 3u);
  EXPECT_TRUE(doc["files"][0].contains("meshes"));
  EXPECT_TRUE(doc["files"][1].contains("error"));
  EXPECT_TRUE(doc["files"][2].contains("error"));
}

TEST_F(CheckCli, BadUsageExitsTwo) {
  EXPECT_EQ(run_cli({"check"}).exit_code, 2);
  EXPECT_EQ(run_cli({"check", "--samples", "-4", "x.obj"}).exit_code, 2);
  EXPECT_EQ(run_cli({"no-such-command"}).exit_code, 2);
  CliResult help = run_cli({"check", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Exit codes"), std::string::npos);
}

// Every corpus file, broken on purpose or not: a report or a one-line error, never a crash.
TEST(CheckCorpus, EveryFileGivesAReportOrOneLineError) {
  const auto corpus = testing_support::corpus_dir();
  if (!corpus) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  CliResult r = run_cli({"check", "--json", corpus->string()});
  ASSERT_EQ(r.signal, 0) << "crashed: " << r.err;
  ASSERT_EQ(r.exit_code, 2) << "the corpus holds unreadable files on purpose";
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  const std::vector<std::string> lines = testing_support::lines_of(r.err);
  size_t errors = 0;
  std::set<std::string> erroring;
  for (const nlohmann::json& f : doc["files"]) {
    const std::string file = f["file"];
    if (f.contains("error")) {
      ++errors;
      erroring.insert(fs::path(file).filename().string());
      const std::string message = f["error"];
      EXPECT_NE(message.find(file), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    } else {
      EXPECT_FALSE(f["meshes"].empty()) << file;
    }
  }
  EXPECT_EQ(lines.size(), errors) << r.err;
  for (const char* name :
       {"empty.obj", "empty.ply", "empty.stl", "points_ascii.ply", "points_bin.ply"}) {
    EXPECT_TRUE(erroring.count(name)) << name << " should be an error";
  }
  EXPECT_FALSE(erroring.count("spot.obj"));
  EXPECT_FALSE(erroring.count("igea.ply")) << "triangle strips must be read";
}

}  // namespace
