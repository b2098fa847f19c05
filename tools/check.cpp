// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit check FILE...: is every mesh a valid shadow-volume blocker?
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "geom/io.hpp"
#include "geom/validate.hpp"
#include "input_files.hpp"
#include "report.hpp"

namespace tools {
namespace {

struct CheckOptions {
  std::vector<std::string> inputs;
  bool json = false;
  bool no_weld = false;
  bool no_self_intersections = false;
  size_t samples = 5;
};

struct FileResult {
  std::string file;
  std::optional<geom::Error> error;
  std::vector<std::string> warnings;
  std::vector<geom::ValidationReport> reports;
};

FileResult check_file(const std::string& file, const geom::ValidateOptions& options) {
  FileResult result{.file = file};
  geom::Result<geom::Scene> scene = geom::load(file);
  if (!scene) {
    result.error = scene.error();
    return result;
  }
  result.warnings = scene->warnings;
  for (const geom::Mesh& mesh : scene->meshes) {
    result.reports.push_back(geom::validate(mesh, options));
  }
  return result;
}

nlohmann::json file_json(const FileResult& r) {
  if (r.error) return {{"file", r.file}, {"error", r.error->to_string()}};
  nlohmann::json meshes = nlohmann::json::array();
  for (const geom::ValidationReport& report : r.reports) meshes.push_back(report_json(report));
  return {{"file", r.file}, {"meshes", meshes}, {"warnings", r.warnings}};
}

void print_file(const FileResult& r) {
  std::printf("%s\n", r.file.c_str());
  for (const std::string& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
  for (const geom::ValidationReport& report : r.reports) print_report(stdout, report, 2);
}

int run_check(const CheckOptions& opts) {
  std::vector<std::string> files;
  if (!expand_inputs(opts.inputs, files)) return kExitBadInput;
  const geom::ValidateOptions validate_options{.weld = !opts.no_weld,
                                               .self_intersections = !opts.no_self_intersections,
                                               .max_samples = opts.samples};
  std::vector<FileResult> results(files.size());
  std::atomic<size_t> done{0};
  std::mutex progress_mutex;
  const bool progress = progress_enabled() && files.size() > 1;
  tbb::parallel_for(size_t{0}, files.size(), [&](size_t i) {
    results[i] = check_file(files[i], validate_options);
    if (progress) {
      std::lock_guard lock(progress_mutex);
      std::fprintf(stderr, "\rchecked %zu/%zu files", ++done, files.size());
    }
  });
  if (progress) std::fprintf(stderr, "\r\033[K");

  size_t meshes = 0, valid = 0, unreadable = 0;
  for (const FileResult& r : results) {
    if (r.error) {
      ++unreadable;
      std::fprintf(stderr, "shadowkit check: %s\n", r.error->to_string().c_str());
    }
    for (const geom::ValidationReport& report : r.reports) {
      ++meshes;
      valid += report.valid_blocker ? 1 : 0;
    }
  }
  if (opts.json) {
    nlohmann::json doc = {{"files", nlohmann::json::array()}};
    for (const FileResult& r : results) doc["files"].push_back(file_json(r));
    std::printf("%s\n", doc.dump(2).c_str());
  } else {
    for (const FileResult& r : results) {
      if (!r.error) print_file(r);
    }
    std::printf("%zu file%s, %zu mesh%s: %zu valid blocker%s, %zu not%s\n", files.size(),
                files.size() == 1 ? "" : "s", meshes, meshes == 1 ? "" : "es", valid,
                valid == 1 ? "" : "s", meshes - valid,
                unreadable ? (", " + std::to_string(unreadable) + " unreadable").c_str() : "");
  }
  if (unreadable > 0) return kExitBadInput;
  return valid == meshes ? kExitOk : kExitInvalid;
}

}  // namespace

std::function<int()> setup_check(CLI::App& app) {
  auto opts = std::make_shared<CheckOptions>();
  app.description(
      "Validate meshes as shadow-volume blockers.\n\n"
      "A valid blocker is closed, 2-manifold, consistently and outwardly oriented, has no\n"
      "degenerate or duplicate faces and no self-intersections: its z-fail shadow volume is\n"
      "exact. Anything else can only be a shadow receiver until `shadowkit repair` fixes it.\n"
      "Vertices with bit-identical positions are one vertex (glTF and STL split vertices at\n"
      "seams; that is not a defect). Each glTF mesh is checked separately, by name.\n"
      "Files are checked in parallel; a directory means every mesh file under it.\n\n"
      "Exit codes: 0 every mesh is a valid blocker, 1 some are not, 2 unreadable input.\n\n"
      "Examples:\n"
      "  shadowkit check bunny.obj\n"
      "  shadowkit check --json scene.glb part.stl > report.json");
  app.add_option("files", opts->inputs, "Mesh or scene files (.gltf .glb .obj .ply .off .stl)")
      ->required();
  app.add_flag("--json", opts->json, "Print the report as JSON (the documented interface)");
  app.add_flag("--no-weld", opts->no_weld,
               "Analyse the indices exactly as stored (no merging by position)");
  app.add_flag("--no-self-intersections", opts->no_self_intersections,
               "Skip the self-intersection test (the only super-linear check)");
  app.add_option("--samples", opts->samples, "Sample locations listed per problem")
      ->default_val(5)
      ->check(CLI::Range(0, 1000));
  return [opts] { return run_check(*opts); };
}

}  // namespace tools
