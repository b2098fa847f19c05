// SPDX-License-Identifier: GPL-3.0-or-later
// geom::prepare: validation verdicts, adjacency, k-d sub-objects and the scene hierarchy.
#include "geom/prepared.hpp"

#include <string>

#include "geom/weld.hpp"

namespace geom {
namespace {

// glTF stores float positions: judge exactly what will be written and read back.
Mesh rounded_to_float(const Mesh& mesh) {
  Mesh out = mesh;
  for (glm::dvec3& p : out.positions) {
    p = glm::dvec3(static_cast<double>(static_cast<float>(p.x)),
                   static_cast<double>(static_cast<float>(p.y)),
                   static_cast<double>(static_cast<float>(p.z)));
  }
  return out;
}

Bounds world_box(const Bounds& b, const glm::dmat4& world_from_object) {
  Bounds out;
  if (b.empty()) return out;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 c(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y,
                       i & 4 ? b.max.z : b.min.z);
    out.extend(glm::dvec3(world_from_object * glm::dvec4(c, 1.0)));
  }
  return out;
}

}  // namespace

Result<PreparedScene> prepare(const Scene& scene, const PrepareOptions& options) {
  if (scene.meshes.empty()) return Error{ErrorCode::kEmpty, "the scene has no meshes", "", ""};
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    if (scene.instances[i].mesh >= scene.meshes.size()) {
      return Error{ErrorCode::kRange,
                   "names mesh " + std::to_string(scene.instances[i].mesh) + " of " +
                       std::to_string(scene.meshes.size()),
                   "", "instance " + std::to_string(i)};
    }
  }
  PreparedScene out;
  out.scene = scene;
  out.meshes.resize(scene.meshes.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    PreparedMesh& pm = out.meshes[m];
    const Mesh mesh = rounded_to_float(scene.meshes[m]);
    Mesh candidate = mesh;
    const ValidationReport report = validate(mesh, options.validate_options);
    pm.verdict.blocker = report.valid_blocker;
    pm.verdict.self_intersection_free = report.self_intersecting_pair_count.value_or(1) == 0;
    if (!report.valid_blocker) {
      pm.verdict.reason = shadow_meaning(report);
      if (options.repair) {
        RepairResult fixed = repair(mesh, options.repair_options);
        if (fixed.valid_blocker) {
          // Repair may place new vertices anywhere: round them, then make sure rounding did
          // not break what repair established.
          Mesh again = rounded_to_float(fixed.mesh);
          again.name = mesh.name;
          const ValidationReport after = validate(again, options.validate_options);
          if (after.valid_blocker) {
            candidate = std::move(again);
            pm.verdict = {true, true, "", true};
          } else {
            pm.verdict.reason =
                "repaired, but invalid once rounded to float: " + shadow_meaning(after);
          }
        } else if (!fixed.reason.empty()) {
          pm.verdict.reason = "repair failed: " + fixed.reason;
        }
      }
    }
    if (pm.verdict.blocker) {
      // Adjacency shares vertices by index: weld the bit-identical positions the validator
      // judged connected.
      candidate = weld(candidate).mesh;
      Result<EdgeAdjacency> adjacency = build_edge_adjacency(candidate);
      if (adjacency) {
        pm.adjacency = std::move(adjacency).value();
        pm.split = kd_split(candidate, pm.adjacency, options.kd);
        out.scene.meshes[m] = std::move(candidate);
      } else {
        pm.verdict = {false, false, "no edge adjacency: " + adjacency.error().to_string()};
        out.scene.meshes[m] = mesh;
      }
    } else {
      out.scene.meshes[m] = mesh;
    }
    pm.bounds = compute_bounds(out.scene.meshes[m]);
    if (options.progress) options.progress(m + 1, scene.meshes.size());
  }

  std::vector<HierarchyItem> items;
  for (uint32_t i = 0; i < out.scene.instances.size(); ++i) {
    const Instance& instance = out.scene.instances[i];
    const PreparedMesh& pm = out.meshes[instance.mesh];
    if (pm.verdict.blocker && pm.split.sub_objects.size() > 1) {
      for (uint32_t s = 0; s < pm.split.sub_objects.size(); ++s) {
        items.push_back(
            {i, s, world_box(pm.split.sub_objects[s].bounds, instance.world_from_object)});
      }
    } else {
      items.push_back({i, kWholeObject, world_box(pm.bounds, instance.world_from_object)});
    }
  }
  out.hierarchy = build_hierarchy(std::move(items), options.bvh);
  return out;
}

}  // namespace geom
