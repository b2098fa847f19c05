// SPDX-License-Identifier: GPL-3.0-or-later
// geom::prepare: validation verdicts, adjacency, k-d sub-objects and the scene hierarchy.
#include "geom/prepared.hpp"

#include <string>

#include "geom/closed_parts.hpp"
#include "geom/pieces.hpp"
#include "geom/weld.hpp"

namespace geom {
namespace {

// glTF stores float positions: judge exactly what will be written and read back.
Mesh rounded_to_float(const Mesh& mesh) {
  Mesh out = mesh;
  round_to_float(out);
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

// Of a mesh that is not a blocker: the closed parts that can still cast through their
// silhouettes. A part may intersect itself only where the whole mesh was not checked clean:
// such a part's silhouette counts could cancel, a soup's cannot.
void find_casting_parts(const Mesh& mesh, const ValidateOptions& options, PreparedMesh& pm) {
  const Mesh welded = weld(mesh).mesh;
  const bool clean = pm.verdict.self_intersection_free;
  auto keep = [&](const Mesh& part) {
    return clean || validate(part, options).self_intersecting_pair_count.value_or(1) == 0;
  };
  pm.closed_parts = find_closed_parts(welded, keep);
  const ClosedParts parts = cut_closed_parts(welded, pm.closed_parts);
  for (const Mesh& part : parts.closed) {
    const Result<EdgeAdjacency> adjacency = build_edge_adjacency(part);
    pm.convex_parts.push_back(adjacency && find_pieces(part, *adjacency).convex.front() ? 1 : 0);
  }
}

// Judges one mesh (after rounding it to float), repairs it when asked, and gives it what its
// verdict needs; `stored` is what the prepared scene holds of it (welded, when a blocker).
PreparedMesh prepare_mesh(const Mesh& input, const PrepareOptions& options, Mesh& stored) {
  PreparedMesh pm;
  const Mesh mesh = rounded_to_float(input);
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
  stored = mesh;
  if (pm.verdict.blocker) {
    // Adjacency shares vertices by index: weld the bit-identical positions the validator
    // judged connected.
    candidate = weld(candidate).mesh;
    Result<EdgeAdjacency> adjacency = build_edge_adjacency(candidate);
    if (adjacency) {
      pm.adjacency = std::move(adjacency).value();
      pm.split = kd_split(candidate, pm.adjacency, options.kd);
      pm.pieces = find_pieces(candidate, pm.adjacency);
      if (options.proxy) {
        Result<ShadowProxy> proxy = make_shadow_proxy(candidate, *options.proxy);
        if (proxy) {
          pm.proxy = std::move(proxy).value();
        } else {
          pm.proxy_reason = proxy.error().message;
        }
      }
      stored = std::move(candidate);
    } else {
      pm.verdict = {false, false, "no edge adjacency: " + adjacency.error().to_string()};
    }
  }
  if (!pm.verdict.blocker) find_casting_parts(stored, options.validate_options, pm);
  pm.bounds = compute_bounds(stored);
  return pm;
}

Hierarchy scene_hierarchy(const PreparedScene& prepared, const BvhOptions& options) {
  std::vector<HierarchyItem> items;
  for (uint32_t i = 0; i < prepared.scene.instances.size(); ++i) {
    const Instance& instance = prepared.scene.instances[i];
    const PreparedMesh& pm = prepared.meshes[instance.mesh];
    if (pm.verdict.blocker && pm.split.sub_objects.size() > 1) {
      for (uint32_t s = 0; s < pm.split.sub_objects.size(); ++s) {
        items.push_back(
            {i, s, world_box(pm.split.sub_objects[s].bounds, instance.world_from_object)});
      }
    } else {
      items.push_back({i, kWholeObject, world_box(pm.bounds, instance.world_from_object)});
    }
  }
  return build_hierarchy(std::move(items), options);
}

Status check_instances(const Scene& scene) {
  if (scene.meshes.empty()) return Error{ErrorCode::kEmpty, "the scene has no meshes", "", ""};
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    if (scene.instances[i].mesh >= scene.meshes.size()) {
      return Error{ErrorCode::kRange,
                   "names mesh " + std::to_string(scene.instances[i].mesh) + " of " +
                       std::to_string(scene.meshes.size()),
                   "", "instance " + std::to_string(i)};
    }
  }
  return {};
}

}  // namespace

Status prepare_added_meshes(PreparedScene& prepared, const PrepareOptions& options) {
  if (Status s = check_instances(prepared.scene); !s) return s;
  if (prepared.meshes.size() > prepared.scene.meshes.size()) {
    return Error{ErrorCode::kRange, "more prepared meshes than the scene has", "", ""};
  }
  const size_t total = prepared.scene.meshes.size();
  for (size_t m = prepared.meshes.size(); m < total; ++m) {
    Mesh stored;
    prepared.meshes.push_back(prepare_mesh(prepared.scene.meshes[m], options, stored));
    prepared.scene.meshes[m] = std::move(stored);
    if (options.progress) options.progress(m + 1, total);
  }
  prepared.hierarchy = scene_hierarchy(prepared, options.bvh);
  return {};
}

Result<PreparedScene> prepare(const Scene& scene, const PrepareOptions& options) {
  if (Status s = check_instances(scene); !s) return s.error();
  PreparedScene out;
  out.scene = scene;
  out.kd = options.kd;
  if (Status s = prepare_added_meshes(out, options); !s) return s.error();
  return out;
}

}  // namespace geom
