// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit prep SCENE -o OUT.glb: validate every mesh, build adjacency, k-d sub-objects and
// the hierarchy, and write a prepared scene (glTF 2.0 + the SHADOWKIT_prepared extension).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "command.hpp"
#include "geom/io.hpp"
#include "geom/prepared.hpp"
#include "report.hpp"

namespace tools {
namespace {

struct PrepOptions {
  std::string input;
  std::string output;
  bool repair = false;
  uint32_t leaf_triangles = geom::KdSplitOptions{}.max_leaf_triangles;
  bool json = false;
  bool no_self_intersections = false;
  bool proxy = false;
  geom::ProxyOptions proxy_options;
};

// A blocker's proxy, or why it has none, for the summary.
nlohmann::json proxy_json(const geom::PreparedScene& prepared, size_t m) {
  const geom::PreparedMesh& pm = prepared.meshes[m];
  nlohmann::json j = {{"index", m},
                      {"name", prepared.scene.meshes[m].name},
                      {"faces", prepared.scene.meshes[m].face_count()}};
  if (pm.proxy) {
    j["proxy_faces"] = pm.proxy->mesh.face_count();
    j["deviation"] = pm.proxy->deviation;
  } else {
    j["reason"] = pm.proxy_reason;
  }
  return j;
}

void print_proxy(const nlohmann::json& p) {
  if (p.contains("proxy_faces")) {
    std::printf(
        "  mesh %zu '%s': shadow proxy of %zu of %zu faces, within %.3g%% of the diagonal\n",
        p["index"].get<size_t>(), p["name"].get<std::string>().c_str(),
        p["proxy_faces"].get<size_t>(), p["faces"].get<size_t>(),
        100.0 * p["deviation"].get<double>());
  } else {
    std::printf("  mesh %zu '%s': %s\n", p["index"].get<size_t>(),
                p["name"].get<std::string>().c_str(), p["reason"].get<std::string>().c_str());
  }
}

// Below this many triangles prep is quick enough that progress would only flicker.
constexpr size_t kProgressTriangles = 200000;

int run_prep(const PrepOptions& opts) {
  if (geom::extension_of(opts.output) != ".glb") {
    std::fprintf(stderr, "shadowkit prep: %s: the output must be a .glb file\n",
                 opts.output.c_str());
    return kExitBadInput;
  }
  if (auto refused = refuse_outputs(opts.input, {{"-o", opts.output}})) {
    std::fprintf(stderr, "shadowkit prep: %s\n", refused->c_str());
    return kExitBadInput;
  }
  // Images as bytes: prep embeds what the materials use, it never looks at pixels.
  geom::Result<geom::Scene> scene = geom::load(opts.input, {.images = geom::ImageData::kEncoded});
  if (!scene) {
    std::fprintf(stderr, "shadowkit prep: %s\n", scene.error().to_string().c_str());
    return kExitBadInput;
  }
  size_t triangles = 0;
  for (const geom::Mesh& mesh : scene->meshes) triangles += mesh.face_count();
  geom::PrepareOptions options;
  options.repair = opts.repair;
  options.kd.max_leaf_triangles = opts.leaf_triangles;
  options.validate_options.self_intersections = !opts.no_self_intersections;
  if (opts.proxy) options.proxy = opts.proxy_options;
  const bool progress = progress_enabled() && triangles >= kProgressTriangles;
  if (progress) {
    options.progress = [](size_t done, size_t total) {
      std::fprintf(stderr, "\rprepared %zu/%zu meshes", done, total);
    };
  }
  geom::Result<geom::PreparedScene> prepared = geom::prepare(*scene, options);
  if (progress) std::fprintf(stderr, "\r\033[K");
  if (!prepared) {
    geom::Error e = prepared.error();
    if (e.file.empty()) e.file = opts.input;
    std::fprintf(stderr, "shadowkit prep: %s\n", e.to_string().c_str());
    return kExitBadInput;
  }
  for (const std::string& w : scene->warnings) {
    std::fprintf(stderr, "shadowkit prep: warning: %s: %s\n", opts.input.c_str(), w.c_str());
  }
  size_t blockers = 0, sub_objects = 0, edges = 0;
  for (size_t m = 0; m < prepared->meshes.size(); ++m) {
    const geom::PreparedMesh& pm = prepared->meshes[m];
    if (pm.verdict.blocker) {
      ++blockers;
      sub_objects += pm.split.sub_objects.size();
      edges += pm.adjacency.edge_count();
    } else {
      std::fprintf(stderr, "shadowkit prep: warning: mesh %zu '%s' is not a valid blocker: %s\n", m,
                   prepared->scene.meshes[m].name.c_str(), pm.verdict.reason.c_str());
    }
  }
  const geom::Status written = geom::write_prepared(*prepared, opts.output);
  if (!written) {
    std::fprintf(stderr, "shadowkit prep: %s\n", written.error().to_string().c_str());
    return kExitBadInput;
  }
  const size_t meshes = prepared->meshes.size();
  nlohmann::json proxies = nlohmann::json::array();
  for (size_t m = 0; opts.proxy && m < meshes; ++m) {
    if (prepared->meshes[m].verdict.blocker) proxies.push_back(proxy_json(*prepared, m));
  }
  if (opts.json) {
    nlohmann::json doc = {{"input", opts.input},
                          {"output", opts.output},
                          {"meshes", meshes},
                          {"blockers", blockers},
                          {"receivers_only", meshes - blockers},
                          {"sub_objects", sub_objects},
                          {"edges", edges},
                          {"hierarchy_nodes", prepared->hierarchy.nodes.size()},
                          {"receiver_only_meshes", nlohmann::json::array()}};
    if (opts.proxy) doc["proxies"] = proxies;
    for (size_t m = 0; m < meshes; ++m) {
      const geom::PreparedMesh& pm = prepared->meshes[m];
      if (!pm.verdict.blocker) {
        doc["receiver_only_meshes"].push_back({{"index", m},
                                               {"name", prepared->scene.meshes[m].name},
                                               {"reason", pm.verdict.reason}});
      }
    }
    std::printf("%s\n", doc.dump(2).c_str());
  } else {
    std::printf(
        "wrote %s: %zu mesh%s (%zu blocker%s, %zu others casting by their closed parts "
        "and as soups), %zu sub-object%s, %zu edges, %zu hierarchy nodes\n",
        opts.output.c_str(), meshes, meshes == 1 ? "" : "es", blockers, blockers == 1 ? "" : "s",
        meshes - blockers, sub_objects, sub_objects == 1 ? "" : "s", edges,
        prepared->hierarchy.nodes.size());
    for (const nlohmann::json& p : proxies) print_proxy(p);
  }
  return kExitOk;
}

}  // namespace

std::function<int()> setup_prep(CLI::App& app) {
  auto opts = std::make_shared<PrepOptions>();
  app.description(
      "Prepare a scene for shadow rendering.\n\n"
      "Validates every mesh as a shadow-volume blocker (with --repair, repairs the ones that\n"
      "fail), builds the edge adjacency of each blocker, splits large blockers into k-d\n"
      "sub-objects, builds a BVH over the scene, and writes a .glb that is still standard\n"
      "glTF 2.0 with the precomputed data in the SHADOWKIT_prepared extension. Meshes that\n"
      "cannot be blockers are named with the reason; the renderer casts them as triangle\n"
      "soups (their closed parts by their silhouettes). The JSON key receivers_only counts\n"
      "them.\n\n"
      "With --proxy, each blocker also gets a shadow proxy: OpenMesh's edge collapses (in\n"
      "quadric-error order, each original vertex kept within half the deviation) to about\n"
      "--proxy-ratio of its faces, moved inward until it lies inside the blocker, kept only\n"
      "when it is a valid blocker within --proxy-deviation. The renderer casts the proxy in\n"
      "the blocker's place (its shadows are the blocker's up to that deviation, and never\n"
      "fall on the blocker's own lit surface); the blocker itself still receives.\n\n"
      "Exit codes: 0 written, 2 unreadable input or bad usage.\n\n"
      "Examples:\n"
      "  shadowkit prep scene.gltf -o scene.prepared.glb\n"
      "  shadowkit prep --repair --leaf-triangles 2048 robots.glb -o robots.prepared.glb\n"
      "  shadowkit prep --proxy --proxy-ratio 0.1 bunny.ply -o bunny.prepared.glb");
  app.add_option("scene", opts->input, "Scene or mesh file (.gltf .glb .obj .ply .off .stl)")
      ->required();
  app.add_option("-o,--output", opts->output, "The prepared scene to write (.glb)")->required();
  app.add_flag("--repair", opts->repair, "Repair meshes that are not valid blockers");
  app.add_option("--leaf-triangles", opts->leaf_triangles,
                 "Largest sub-object of the k-d split, in triangles")
      ->default_val(opts->leaf_triangles)
      ->check(CLI::Range(1u, 1u << 30));
  app.add_flag("--no-self-intersections", opts->no_self_intersections,
               "Skip the self-intersection test when validating (faster; less strict)");
  app.add_flag("--proxy", opts->proxy,
               "Give every blocker a shadow proxy: a lighter mesh (OpenMesh edge collapses) "
               "that stays a valid blocker inside it and casts its shadow in its place");
  app.add_option("--proxy-ratio", opts->proxy_options.face_ratio,
                 "With --proxy: the share of faces to keep")
      ->capture_default_str()
      ->check(CLI::Range(0.0001, 0.75));
  app.add_option("--proxy-deviation", opts->proxy_options.max_deviation,
                 "With --proxy: the largest Hausdorff distance of a proxy from its blocker, as a "
                 "fraction of the blocker's diagonal")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 0.5));
  app.add_flag("--json", opts->json, "Print the summary as JSON");
  return [opts] { return run_prep(*opts); };
}

}  // namespace tools
