// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit demo: the whole pipeline on a built-in broken mesh, no input files needed.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "command.hpp"
#include "geom/io.hpp"
#include "geom/repair.hpp"
#include "geom/validate.hpp"
#include "report.hpp"
#ifdef SHADOWKIT_HAVE_RENDERER
#include "demo_render.hpp"
#endif

namespace tools {
namespace {

struct DemoOptions {
  std::string out_dir = "shadowkit-demo";
  int width = 800;
  int height = 600;
  bool no_render = false;
};

// An icosphere (closed, outward) of 20 * 4^levels faces.
geom::Mesh make_icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  geom::Mesh m;
  m.name = "broken_sphere";
  for (glm::dvec3 p :
       {glm::dvec3(-1, t, 0), glm::dvec3(1, t, 0), glm::dvec3(-1, -t, 0), glm::dvec3(1, -t, 0),
        glm::dvec3(0, -1, t), glm::dvec3(0, 1, t), glm::dvec3(0, -1, -t), glm::dvec3(0, 1, -t),
        glm::dvec3(t, 0, -1), glm::dvec3(t, 0, 1), glm::dvec3(-t, 0, -1), glm::dvec3(-t, 0, 1)}) {
    m.positions.push_back(glm::normalize(p));
  }
  m.indices = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
               4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
               6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
  for (int level = 0; level < levels; ++level) {
    std::vector<uint32_t> next;
    for (size_t f = 0; f < m.indices.size(); f += 3) {
      uint32_t v[3] = {m.indices[f], m.indices[f + 1], m.indices[f + 2]};
      uint32_t mid[3];
      // Midpoints are appended per face (not shared): the soup gets split vertices, which
      // the position weld in check and repair must merge.
      for (int e = 0; e < 3; ++e) {
        mid[e] = static_cast<uint32_t>(m.positions.size());
        m.positions.push_back(glm::normalize(m.positions[v[e]] + m.positions[v[(e + 1) % 3]]));
      }
      const uint32_t faces[4][3] = {{v[0], mid[0], mid[2]},
                                    {v[1], mid[1], mid[0]},
                                    {v[2], mid[2], mid[1]},
                                    {mid[0], mid[1], mid[2]}};
      for (const auto& face : faces) next.insert(next.end(), face, face + 3);
    }
    m.indices = std::move(next);
  }
  return m;
}

// The kinds of damage real assets arrive with: a hole, flipped faces, a degenerate face,
// a duplicated face.
geom::Mesh make_broken_mesh() {
  geom::Mesh m = make_icosphere(2);
  m.indices.erase(m.indices.begin() + 30, m.indices.begin() + 39);  // a hole of 3 faces
  for (size_t f : {50, 51, 90}) std::swap(m.indices[3 * f + 1], m.indices[3 * f + 2]);
  m.indices.insert(m.indices.end(), {m.indices[0], m.indices[0], m.indices[1]});
  m.indices.insert(m.indices.end(), m.indices.begin() + 60, m.indices.begin() + 63);
  return m;
}

struct Column {
  std::string label;
  geom::ValidationReport report;
};

void print_before_after(const geom::ValidationReport& before, const geom::ValidationReport& after) {
  auto yes_no = [](bool b) { return std::string(b ? "yes" : "no"); };
  auto opt = [&](const std::optional<bool>& b) { return b ? yes_no(*b) : std::string("n/a"); };
  auto num = [](size_t n) { return std::to_string(n); };
  const std::pair<const char*, std::pair<std::string, std::string>> rows[] = {
      {"vertices", {num(before.vertex_count), num(after.vertex_count)}},
      {"faces", {num(before.face_count), num(after.face_count)}},
      {"merged vertices", {num(before.merged_vertex_count), num(after.merged_vertex_count)}},
      {"degenerate faces", {num(before.degenerate_face_count), num(after.degenerate_face_count)}},
      {"duplicate faces", {num(before.duplicate_face_count), num(after.duplicate_face_count)}},
      {"boundary edges", {num(before.boundary_edge_count), num(after.boundary_edge_count)}},
      {"boundary loops", {num(before.boundary_loop_count), num(after.boundary_loop_count)}},
      {"non-manifold edges",
       {num(before.nonmanifold_edge_count), num(after.nonmanifold_edge_count)}},
      {"non-manifold vertices",
       {num(before.nonmanifold_vertex_count), num(after.nonmanifold_vertex_count)}},
      {"orientation consistent",
       {yes_no(before.orientation_consistent), yes_no(after.orientation_consistent)}},
      {"outward", {opt(before.outward), opt(after.outward)}},
      {"components", {num(before.component_count), num(after.component_count)}},
      {"self-intersecting pairs",
       {num(before.self_intersecting_pair_count.value_or(0)),
        num(after.self_intersecting_pair_count.value_or(0))}},
      {"valid blocker", {yes_no(before.valid_blocker), yes_no(after.valid_blocker)}},
  };
  std::printf("\n  %-24s %12s %12s\n", "property", "before", "after");
  for (const auto& [label, values] : rows) {
    std::printf("  %-24s %12s %12s\n", label, values.first.c_str(), values.second.c_str());
  }
}

int run_demo(const DemoOptions& opts) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(opts.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "shadowkit demo: %s: cannot create folder: %s\n", opts.out_dir.c_str(),
                 ec.message().c_str());
    return kExitBadInput;
  }
  const fs::path broken_path = fs::path(opts.out_dir) / "broken_sphere.obj";
  const fs::path repaired_path = fs::path(opts.out_dir) / "repaired_sphere.obj";

  std::printf(
      "1. making a broken mesh (an icosphere with a hole, flipped, degenerate and\n"
      "   duplicated faces, split vertices) -> %s\n",
      broken_path.c_str());
  if (geom::Status s = geom::save_mesh(make_broken_mesh(), broken_path); !s) {
    std::fprintf(stderr, "shadowkit demo: %s\n", s.error().to_string().c_str());
    return kExitBadInput;
  }
  geom::Result<geom::Scene> loaded = geom::load(broken_path);
  if (!loaded) {
    std::fprintf(stderr, "shadowkit demo: %s\n", loaded.error().to_string().c_str());
    return kExitBadInput;
  }
  const geom::Mesh& broken = loaded->meshes.front();

  std::printf("\n2. shadowkit check %s\n", broken_path.c_str());
  const geom::ValidationReport before = geom::validate(broken);
  print_report(stdout, before, 3);

  std::printf("\n3. shadowkit repair %s -o %s\n", broken_path.c_str(), repaired_path.c_str());
  const geom::RepairResult repaired = geom::repair(broken);
  for (const geom::RepairStep& step : repaired.steps) {
    std::printf("   %-28s %zu\n", step.step.c_str(), step.count);
  }
  if (geom::Status s = geom::save_mesh(repaired.mesh, repaired_path); !s) {
    std::fprintf(stderr, "shadowkit demo: %s\n", s.error().to_string().c_str());
    return kExitBadInput;
  }

  std::printf("\n4. shadowkit check %s\n", repaired_path.c_str());
  geom::Result<geom::Scene> reloaded = geom::load(repaired_path);
  if (!reloaded) {
    std::fprintf(stderr, "shadowkit demo: %s\n", reloaded.error().to_string().c_str());
    return kExitBadInput;
  }
  const geom::ValidationReport after = geom::validate(reloaded->meshes.front());
  print_report(stdout, after, 3);

  print_before_after(before, after);
  std::printf("\n%s\n",
              after.valid_blocker
                  ? "The repaired mesh is a valid blocker: safe for z-fail shadow volumes."
                  : ("Repair did not produce a valid blocker: " + repaired.reason).c_str());
  if (!after.valid_blocker) return kExitInvalid;
#ifdef SHADOWKIT_HAVE_RENDERER
  if (!opts.no_render) {
    return run_render_demo({.out_dir = opts.out_dir, .width = opts.width, .height = opts.height});
  }
#endif
  return kExitOk;
}

}  // namespace

std::function<int()> setup_demo(CLI::App& app) {
  auto opts = std::make_shared<DemoOptions>();
  app.description(
      "Run the built-in demonstration, no input needed: make a broken mesh, check it,\n"
      "repair it, check the result, and print the before/after table; then make the cage\n"
      "scene, prepare it, render it with every shadow method, write the PNGs, and print\n"
      "a table (method, GPU ms, overdraw, mask pixels differing from the ray-traced rt).\n"
      "Files go to --out.");
  app.add_option("--out", opts->out_dir, "Folder for the demo's files")->default_val(opts->out_dir);
  app.add_option("--width", opts->width, "Image width of the rendering part")
      ->default_val(opts->width)
      ->check(CLI::Range(16, 8192));
  app.add_option("--height", opts->height, "Image height of the rendering part")
      ->default_val(opts->height)
      ->check(CLI::Range(16, 8192));
  app.add_flag("--no-render", opts->no_render, "Stop after the mesh part (no OpenGL needed)");
  return [opts] { return run_demo(*opts); };
}

}  // namespace tools
