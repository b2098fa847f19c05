// SPDX-License-Identifier: GPL-3.0-or-later
// The `shadowkit repair` command as a user and a script see it: exit codes 0/1/2, the JSON
// interface, refusing OUT == IN, and the input left byte for byte as it was.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "geom/io.hpp"
#include "geom/scene_writer.hpp"
#include "support/cli_runner.hpp"
#include "support/obj_texts.hpp"
#include "support/temp_dir.hpp"
#include "test_meshes.hpp"

namespace {

using testing_support::CliResult;
using testing_support::run_cli;
namespace fs = std::filesystem;

// A unit cube with one triangle missing (z = 1 side): a one-triangle hole.
const char* kOpenCube = testing_support::kOpenCubeObj;

// A flat 2 x 2 grid of quads: an open sheet.
const char* kGrid =
    "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\n"
    "f 1 2 5\nf 1 5 4\nf 2 3 6\nf 2 6 5\nf 4 5 8\nf 4 8 7\nf 5 6 9\nf 5 9 8\n";

// Each test gets its own empty directory dir_, with path() and write().
using RepairCli = testing_support::TempDirTest;

// The patch over the open cube's hole (an eighth of a side) lies up to a sixth of the
// diagonal from any surface the input has: a user accepts that with --max-deviation.
const char* kAcceptPatch = "--max-deviation";
const char* kPatchDeviation = "0.5";

TEST_F(RepairCli, RepairableMeshExitsZeroAndTheOutputChecksValid) {
  const std::string in = write("open.obj", kOpenCube);
  const std::string out = path("fixed.ply");
  CliResult r = run_cli({"repair", in, "-o", out, kAcceptPatch, kPatchDeviation});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("fill_holes"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(out));
  CliResult check = run_cli({"check", out});
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
}

TEST_F(RepairCli, InputBytesAreUnchanged) {
  const std::string in = write("open.obj", kOpenCube);
  const std::string before = testing_support::read_file(in);
  CliResult r = run_cli({"repair", in, "-o", path("fixed.obj"), kAcceptPatch, kPatchDeviation});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing_support::read_file(in), before);
}

TEST_F(RepairCli, JsonHasTheDocumentedKeysAndTypes) {
  const std::string in = write("open.obj", kOpenCube);
  const std::string out = path("fixed.stl");
  CliResult r = run_cli({"repair", "--json", in, "-o", out, kAcceptPatch, kPatchDeviation});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc.at("input"), in);
  EXPECT_EQ(doc.at("output"), out);
  ASSERT_TRUE(doc.at("steps").is_array());
  ASSERT_FALSE(doc["steps"].empty());
  bool filled = false;
  for (const nlohmann::json& step : doc["steps"]) {
    ASSERT_TRUE(step.at("step").is_string());
    ASSERT_TRUE(step.at("count").is_number_unsigned());
    if (step["step"] == "fill_holes") filled = step["count"] == 1;
  }
  EXPECT_TRUE(filled);
  EXPECT_TRUE(doc.at("valid_blocker").is_boolean());
  EXPECT_TRUE(doc["valid_blocker"].get<bool>());
  EXPECT_TRUE(doc.at("reason").is_string());
  EXPECT_TRUE(doc.at("shape_kept").get<bool>());
  EXPECT_EQ(doc.at("shape_reason"), "");
  ASSERT_EQ(doc.at("meshes").size(), 1u);
  const nlohmann::json& mesh = doc["meshes"][0];
  EXPECT_FALSE(mesh.at("before").at("valid_blocker").get<bool>());
  EXPECT_TRUE(mesh.at("after").at("valid_blocker").get<bool>());
  EXPECT_TRUE(mesh.at("shape_kept").get<bool>());
  EXPECT_FALSE(mesh.at("wrapped").get<bool>());
  const nlohmann::json& fidelity = mesh.at("fidelity");
  for (const char* key : {"hausdorff", "input_to_output", "output_to_input", "error_bound",
                          "area_change", "dropped_area"}) {
    EXPECT_TRUE(fidelity.at(key).is_number()) << key;
  }
  EXPECT_TRUE(fidelity.at("volume_change").is_null());  // the input bounds no volume
  EXPECT_TRUE(fidelity.at("dropped_parts").is_array());
  EXPECT_GT(fidelity["hausdorff"].get<double>(), 0.1);
  EXPECT_EQ(fidelity["input_to_output"].get<double>(), 0.0);
}

// "Valid blocker" and "shape kept" are two lines and two keys: a patch too far from the
// input makes a valid blocker that is not accepted (exit 1), and says which way it ran.
TEST_F(RepairCli, ShapeNotKeptIsItsOwnVerdict) {
  const std::string in = write("open.obj", kOpenCube);
  const CliResult text = run_cli({"repair", in, "-o", path("fixed.ply")});
  EXPECT_EQ(text.exit_code, 1) << text.out;
  EXPECT_NE(text.out.find("\nvalid blocker: yes\n"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("\nshape kept:    NO (the result lies up to"), std::string::npos)
      << text.out;
  const CliResult json = run_cli({"repair", "--json", in, "-o", path("fixed.ply")});
  EXPECT_EQ(json.exit_code, 1);
  const nlohmann::json doc = nlohmann::json::parse(json.out);
  EXPECT_TRUE(doc.at("valid_blocker").get<bool>());
  EXPECT_EQ(doc.at("reason"), "");
  EXPECT_FALSE(doc.at("shape_kept").get<bool>());
  EXPECT_NE(doc.at("shape_reason").get<std::string>().find("0.500%"), std::string::npos);
  const CliResult checked = run_cli({"check", path("fixed.ply")});
  EXPECT_EQ(checked.exit_code, 0) << "the written file is a valid blocker: " << checked.out;
}

// Every output format: exit 0 only for a file `check` accepts as written (float32
// positions in .stl .glb .gltf, doubles in .obj .ply .off).
TEST_F(RepairCli, EveryOutputFormatIsAValidBlockerAsWritten) {
  const std::string in = write("open.obj", kOpenCube);
  for (const char* ext : {".obj", ".ply", ".off", ".stl", ".glb", ".gltf"}) {
    const std::string out = path(std::string("fixed") + ext);
    const CliResult r = run_cli({"repair", "--json", in, "-o", out, kAcceptPatch, kPatchDeviation});
    ASSERT_EQ(r.exit_code, 0) << ext << r.out << r.err;
    const CliResult check = run_cli({"check", out});
    EXPECT_EQ(check.exit_code, 0) << ext << check.out;
    bool rounded = false;
    const nlohmann::json doc = nlohmann::json::parse(r.out);
    for (const nlohmann::json& step : doc.at("steps")) {
      rounded = rounded || step.at("step") == "round_to_float";
    }
    EXPECT_EQ(rounded, geom::stores_float_positions(out)) << ext;
  }
}

// --wrap: an open sheet that the steps cannot close becomes its alpha wrap, a valid
// blocker within the offset of the sheet; `--wrap IN -o OUT` reads IN as the input.
TEST_F(RepairCli, WrapTurnsAnOpenSheetIntoABlocker) {
  const std::string in = write("grid.obj", kGrid);
  const std::string out = path("wrapped.glb");
  const CliResult r = run_cli({"repair", "--json", "--wrap", in, "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc.at("valid_blocker").get<bool>());
  EXPECT_TRUE(doc.at("shape_kept").get<bool>());
  EXPECT_TRUE(doc.at("meshes")[0].at("wrapped").get<bool>());
  EXPECT_LE(doc["meshes"][0].at("fidelity").at("hausdorff").get<double>(), 0.005);
  EXPECT_EQ(run_cli({"check", out}).exit_code, 0);
  const CliResult sized = run_cli({"repair", in, "--wrap", "0.02,0.003", "-o", out});
  EXPECT_EQ(sized.exit_code, 0) << sized.out << sized.err;
  EXPECT_NE(sized.out.find("alpha wrap"), std::string::npos) << sized.out;
  const CliResult bad = run_cli({"repair", in, "--wrap=0.02", "-o", out});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("ALPHA,OFFSET"), std::string::npos) << bad.err;
}

TEST_F(RepairCli, OpenSheetExitsOneWithAReasonAndStillWrites) {
  const std::string in = write("grid.obj", kGrid);
  const std::string out = path("grid_out.obj");
  CliResult r = run_cli({"repair", "--json", in, "-o", out});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_FALSE(doc.at("valid_blocker").get<bool>());
  EXPECT_NE(doc.at("reason").get<std::string>().find("open sheet"), std::string::npos)
      << doc["reason"];
  EXPECT_TRUE(fs::exists(out));
  CliResult text = run_cli({"repair", in, "-o", out});
  EXPECT_EQ(text.exit_code, 1);
  EXPECT_NE(text.out.find("open sheet"), std::string::npos) << text.out;
}

TEST_F(RepairCli, OutputOverInputIsRefused) {
  const std::string in = write("open.obj", kOpenCube);
  const std::string before = testing_support::read_file(in);
  CliResult same = run_cli({"repair", in, "-o", in});
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_NE(same.err.find("open.obj"), std::string::npos) << same.err;
  // Another spelling of the same path, and a hard link to it.
  CliResult spelled = run_cli({"repair", in, "-o", (dir_ / "." / "open.obj").string()});
  EXPECT_EQ(spelled.exit_code, 2);
  fs::create_hard_link(in, dir_ / "link.obj");
  CliResult linked = run_cli({"repair", in, "-o", path("link.obj")});
  EXPECT_EQ(linked.exit_code, 2);
  EXPECT_EQ(testing_support::read_file(in), before);
}

TEST_F(RepairCli, UnreadableInputIsOneLineNamingTheFile) {
  const std::string missing = path("missing.obj");
  CliResult r = run_cli({"repair", missing, "-o", path("out.obj")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(testing_support::lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out.obj")));

  const std::string broken = write("broken.obj", "v 0 0 0\nf 1 2 3\n");
  CliResult bad = run_cli({"repair", broken, "-o", path("out.obj")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("broken.obj"), std::string::npos) << bad.err;
}

TEST_F(RepairCli, BadUsageExitsTwo) {
  const std::string in = write("open.obj", kOpenCube);
  EXPECT_EQ(run_cli({"repair", in}).exit_code, 2);  // no -o
  EXPECT_EQ(run_cli({"repair", in, "-o", path("out.xyz")}).exit_code, 2);
  EXPECT_EQ(run_cli({"repair", in, "-o", path("out.obj"), "--max-hole-edges", "-3"}).exit_code, 2);
}

TEST_F(RepairCli, OptionsReachThePipeline) {
  const std::string in = write("open.obj", kOpenCube);
  CliResult r = run_cli({"repair", "--json", "--max-hole-edges", "2", in, "-o", path("o.obj")});
  EXPECT_EQ(r.exit_code, 1);
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_NE(doc.at("reason").get<std::string>().find("max_hole_edges"), std::string::npos)
      << doc["reason"];
}

TEST_F(RepairCli, HelpTeachesStepsAndExitCodes) {
  CliResult r = run_cli({"repair", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* word : {"weld", "fill_holes", "open sheet", "Exit codes", "--keep-largest"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
  }
}

// A crash inside a step (injected, SHADOWKIT_CRASH_AT_STEP) is a step failure a user can
// read: exit 1, one line naming the file, the mesh and the step, no output file, the input
// as it was; --json says the same under its keys.
TEST_F(RepairCli, ACrashedStepIsNamedAndNothingIsWritten) {
  const std::string in = write("open.obj", kOpenCube);
  const std::string before = testing_support::read_file(in);
  const std::string out = path("fixed.ply");
  ASSERT_EQ(::setenv("SHADOWKIT_CRASH_AT_STEP", "stitch", 1), 0);
  const CliResult r = run_cli({"repair", in, "-o", out});
  const CliResult json = run_cli({"repair", "--json", in, "-o", out});
  ::unsetenv("SHADOWKIT_CRASH_AT_STEP");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // One line of shadowkit's own (a sanitizer build adds its report of the child's crash).
  size_t own_lines = 0;
  for (const std::string& line : testing_support::lines_of(r.err)) {
    if (line.rfind("shadowkit repair:", 0) != 0) continue;
    ++own_lines;
    for (const char* word : {"open.obj", "'stitch' crashed (signal", "nothing written"}) {
      EXPECT_NE(line.find(word), std::string::npos) << word << " in " << line;
    }
  }
  EXPECT_EQ(own_lines, 1u) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(testing_support::read_file(in), before);
  EXPECT_EQ(json.exit_code, 1);
  const nlohmann::json doc = nlohmann::json::parse(json.out);
  EXPECT_EQ(doc.at("failed_step"), "stitch");
  EXPECT_EQ(doc.at("valid_blocker"), false);
  EXPECT_TRUE(doc.at("output").is_null());
}

// A scene like a public city model: 40 meshes of open boxes that overlap, touch along
// faces and edges and miss floors and walls. repair used to crash (SIGSEGV in CGAL's
// corefinement) or loop forever on such meshes; now every mesh ends, valid or reported.
TEST_F(RepairCli, ACityOfOpenCrossingBoxesRepairsWithoutACrash) {
  geom::Scene city;
  for (uint32_t m = 0; m < 40; ++m) {
    city.meshes.push_back(geom::test::make_box_block(m, 3 + static_cast<int>(m % 4)));
    glm::dmat4 at(1.0);
    at[3] = glm::dvec4(8.0 * (m % 8), 0.0, 8.0 * (m / 8), 1.0);
    city.instances.push_back({"building" + std::to_string(m), m, at});
  }
  const std::string in = path("city.glb");
  ASSERT_TRUE(geom::save_scene(city, in).ok());
  const std::string out = path("city_fixed.glb");
  const CliResult r = run_cli({"repair", "--json", in, "-o", out});
  ASSERT_EQ(r.signal, 0) << r.err;
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.exit_code << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc.at("meshes").size(), city.meshes.size());
  size_t valid = 0;
  for (const nlohmann::json& mesh : doc["meshes"]) {
    // Every mesh is either a valid blocker or says why not.
    valid += mesh.at("valid_blocker").get<bool>() ? 1 : 0;
    EXPECT_EQ(mesh.at("valid_blocker").get<bool>(), mesh.at("reason").get<std::string>().empty())
        << mesh.at("name");
  }
  EXPECT_GT(valid, 0u);
  const CliResult check = run_cli({"check", out});
  EXPECT_EQ(check.signal, 0);
  EXPECT_TRUE(check.exit_code == 0 || check.exit_code == 1) << check.err;
}

}  // namespace
