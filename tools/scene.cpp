// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit scene NAME -o FILE: writes one of the papers' procedural test scenes as glTF.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "geom/scene_writer.hpp"
#include "samples/scenes.hpp"

namespace tools {
namespace {

struct SceneOptions {
  std::string name;
  std::string output;
  std::string light;  // empty: the scene's own light kind
  bool json = false;
};

int run_scene(const SceneOptions& opts) {
  const samples::SceneEntry* entry = samples::find_scene(opts.name);
  if (!entry) {
    std::string names;
    for (std::span<const samples::SceneEntry> table :
         {samples::scenes(), samples::translucent_scenes()}) {
      for (const samples::SceneEntry& e : table) names += std::string(" ") + e.name;
    }
    std::fprintf(stderr, "shadowkit scene: unknown scene '%s'; the scenes are:%s\n",
                 opts.name.c_str(), names.c_str());
    return kExitBadInput;
  }
  std::optional<geom::LightKind> light;
  if (opts.light == "point") light = geom::LightKind::kPoint;
  if (opts.light == "spot") light = geom::LightKind::kSpot;
  if (opts.light == "directional") light = geom::LightKind::kDirectional;
  const geom::Scene scene = entry->make(light);
  const geom::Status written = geom::save_scene(scene, opts.output);
  if (!written) {
    std::fprintf(stderr, "shadowkit scene: %s\n", written.error().to_string().c_str());
    return kExitBadInput;
  }
  size_t triangles = 0;
  for (const geom::Instance& instance : scene.instances) {
    triangles += scene.meshes[instance.mesh].face_count();
  }
  if (opts.json) {
    nlohmann::json cameras = nlohmann::json::array();
    for (const geom::Camera& camera : scene.cameras) cameras.push_back(camera.name);
    const nlohmann::json doc = {{"scene", entry->name},
                                {"file", opts.output},
                                {"triangles", triangles},
                                {"meshes", scene.meshes.size()},
                                {"instances", scene.instances.size()},
                                {"light", geom::light_kind_name(scene.lights.at(0).kind)},
                                {"cameras", cameras}};
    std::printf("%s\n", doc.dump(2).c_str());
  } else {
    std::string cameras;
    for (const geom::Camera& camera : scene.cameras)
      cameras += (cameras.empty() ? "" : ", ") + camera.name;
    std::printf(
        "%s: scene %s, %zu triangles in %zu meshes and %zu instances, %s light, cameras %s\n",
        opts.output.c_str(), entry->name, triangles, scene.meshes.size(), scene.instances.size(),
        geom::light_kind_name(scene.lights.at(0).kind), cameras.c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> setup_scene(CLI::App& app) {
  auto opts = std::make_shared<SceneOptions>();
  std::string description =
      "Write a procedural test scene as glTF 2.0 (.gltf, one self-contained file, or .glb).\n\n"
      "Every mesh is a valid blocker; each scene has one light (KHR_lights_punctual) and the\n"
      "cameras \"overview\" (the default, first), \"close\" and \"inside_shadow\" (an eye inside\n"
      "a shadow volume, where z-pass fails).\n\nScenes:\n";
  auto list = [&description](std::span<const samples::SceneEntry> table) {
    for (const samples::SceneEntry& e : table) {
      description += "  " + std::string(e.name) +
                     std::string(10 - std::string(e.name).size(), ' ') + e.summary + "\n";
    }
  };
  list(samples::scenes());
  description +=
      "\nWith semi-transparent casters (open sheets, BLEND and MASK materials; for rt and dsm,\n"
      "cameras \"overview\" and \"close\"):\n";
  list(samples::translucent_scenes());
  description +=
      "\nExit codes: 0 written, 2 unknown scene, bad option or unwritable file.\n\n"
      "Examples:\n"
      "  shadowkit scene cage -o cage.gltf\n"
      "  shadowkit scene cubes -o cubes.glb --light directional";
  app.description(description);
  app.add_option("name", opts->name, "Scene name")->required();
  app.add_option("-o,--output", opts->output, "Output file (.gltf or .glb)")->required();
  app.add_option("--light", opts->light, "Light kind instead of the scene's own")
      ->check(CLI::IsMember({"point", "spot", "directional"}));
  app.add_flag("--json", opts->json, "Print what was written as JSON");
  return [opts] { return run_scene(*opts); };
}

}  // namespace tools
