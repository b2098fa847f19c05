// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit info PREPARED.glb: what a prepared scene holds.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "geom/prepared.hpp"

namespace tools {
namespace {

struct InfoOptions {
  std::string input;
  bool json = false;
};

// Depth of a binary tree stored as an array with node 0 the root; `children` gives a
// node's two child indices. Bounded by the node count, so a corrupt file cannot loop.
template <class Node, class Children>
size_t tree_depth(const std::vector<Node>& nodes, Children children) {
  if (nodes.empty()) return 0;
  size_t depth = 0;
  std::vector<std::pair<uint32_t, size_t>> stack = {{0, 1}};
  while (!stack.empty()) {
    const auto [n, d] = stack.back();
    stack.pop_back();
    depth = std::max(depth, d);
    const Node& node = nodes[n];
    if (!node.leaf() && d < nodes.size()) {
      const auto [left, right] = children(node);
      stack.push_back({left, d + 1});
      stack.push_back({right, d + 1});
    }
  }
  return depth;
}

size_t kd_depth(const geom::KdSplit& split) {
  return tree_depth(split.nodes, [](const geom::KdNode& node) {
    return std::pair<uint32_t, uint32_t>(node.left, node.right);
  });
}

size_t bvh_depth(const geom::Hierarchy& h) {
  return tree_depth(h.nodes, [](const geom::BvhNode& node) {
    return std::pair<uint32_t, uint32_t>(node.first, node.first + 1);
  });
}

std::string hex(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

size_t count_set(const std::vector<uint8_t>& flags) {
  return static_cast<size_t>(std::count(flags.begin(), flags.end(), uint8_t{1}));
}

int run_info(const InfoOptions& opts) {
  geom::Result<geom::PreparedScene> read = geom::read_prepared(opts.input);
  if (!read) {
    std::fprintf(stderr, "shadowkit info: %s\n", read.error().to_string().c_str());
    return kExitBadInput;
  }
  const geom::PreparedScene& p = *read;
  size_t blockers = 0;
  for (const geom::PreparedMesh& pm : p.meshes) blockers += pm.verdict.blocker ? 1 : 0;
  const size_t depth = bvh_depth(p.hierarchy);
  if (opts.json) {
    nlohmann::json meshes = nlohmann::json::array();
    for (size_t m = 0; m < p.meshes.size(); ++m) {
      const geom::PreparedMesh& pm = p.meshes[m];
      const geom::Mesh& mesh = p.scene.meshes[m];
      meshes.push_back(
          {{"name", mesh.name},
           {"blocker", pm.verdict.blocker},
           {"repaired", pm.verdict.repaired},
           {"reason", pm.verdict.reason},
           {"triangles", mesh.face_count()},
           {"vertices", mesh.vertex_count()},
           {"edges", pm.adjacency.edge_count()},
           {"sub_objects", pm.split.sub_objects.size()},
           {"shared_edges", pm.split.shared_edges.size()},
           {"kd_depth", kd_depth(pm.split)},
           {"pieces", pm.pieces.faces.size()},
           {"convex_pieces", count_set(pm.pieces.convex)},
           {"closed_parts", pm.closed_parts.parts.size()},
           {"closed_part_triangles", pm.closed_parts.parts.faces.size()},
           {"proxy_triangles",
            pm.proxy ? nlohmann::json(pm.proxy->mesh.face_count()) : nlohmann::json()},
           {"proxy_deviation", pm.proxy ? nlohmann::json(pm.proxy->deviation) : nlohmann::json()}});
    }
    const nlohmann::json doc = {{"file", opts.input},
                                {"version", p.version},
                                {"checksum", "fnv1a64:" + hex(p.checksum)},
                                {"checksum_ok", true},
                                {"meshes", meshes},
                                {"blockers", blockers},
                                {"receivers_only", p.meshes.size() - blockers},
                                {"instances", p.scene.instances.size()},
                                {"lights", p.scene.lights.size()},
                                {"cameras", p.scene.cameras.size()},
                                {"kd_leaf_triangles", p.kd.max_leaf_triangles},
                                {"hierarchy",
                                 {{"items", p.hierarchy.items.size()},
                                  {"nodes", p.hierarchy.nodes.size()},
                                  {"depth", depth}}}};
    std::printf("%s\n", doc.dump(2).c_str());
    return kExitOk;
  }
  std::printf("%s: shadowkit prepared scene, format version %u, checksum fnv1a64:%s ok\n",
              opts.input.c_str(), p.version, hex(p.checksum).c_str());
  std::printf(
      "meshes: %zu (%zu blocker%s, %zu others: closed parts by silhouette, the rest as triangle "
      "soups)\n",
      p.meshes.size(), blockers, blockers == 1 ? "" : "s", p.meshes.size() - blockers);
  for (size_t m = 0; m < p.meshes.size(); ++m) {
    const geom::PreparedMesh& pm = p.meshes[m];
    const geom::Mesh& mesh = p.scene.meshes[m];
    std::printf("  %zu '%s': %zu triangles, %zu vertices, ", m, mesh.name.c_str(),
                mesh.face_count(), mesh.vertex_count());
    if (pm.verdict.blocker) {
      std::printf(
          "blocker%s, %zu edges, %zu sub-object%s (%zu shared edges, k-d depth %zu), %zu "
          "piece%s (%zu convex)\n",
          pm.verdict.repaired ? " (repaired)" : "", pm.adjacency.edge_count(),
          pm.split.sub_objects.size(), pm.split.sub_objects.size() == 1 ? "" : "s",
          pm.split.shared_edges.size(), kd_depth(pm.split), pm.pieces.faces.size(),
          pm.pieces.faces.size() == 1 ? "" : "s", count_set(pm.pieces.convex));
      if (pm.proxy) {
        std::printf(
            "      cast by its shadow proxy: %zu triangles, within %.3g%% of the diagonal\n",
            pm.proxy->mesh.face_count(), 100.0 * pm.proxy->deviation);
      }
    } else if (!pm.closed_parts.parts.empty()) {
      std::printf("%s; its %zu closed part%s (%zu triangles) cast by their silhouettes\n",
                  pm.verdict.reason.c_str(), pm.closed_parts.parts.size(),
                  pm.closed_parts.parts.size() == 1 ? "" : "s", pm.closed_parts.parts.faces.size());
    } else {
      std::printf("%s\n", pm.verdict.reason.c_str());
    }
  }
  std::printf("instances: %zu, lights: %zu, cameras: %zu\n", p.scene.instances.size(),
              p.scene.lights.size(), p.scene.cameras.size());
  std::printf("hierarchy: %zu items, %zu nodes, depth %zu; k-d leaves of at most %u triangles\n",
              p.hierarchy.items.size(), p.hierarchy.nodes.size(), depth, p.kd.max_leaf_triangles);
  return kExitOk;
}

}  // namespace

std::function<int()> setup_info(CLI::App& app) {
  auto opts = std::make_shared<InfoOptions>();
  app.description(
      "Summarise a prepared scene (written by `shadowkit prep`): meshes and their verdicts,\n"
      "edges, sub-objects, the hierarchy, the format version; the checksum is verified.\n\n"
      "Exit codes: 0 read and verified, 2 unreadable, not prepared, another version, or\n"
      "changed since prep (checksum mismatch).\n\n"
      "Examples:\n"
      "  shadowkit info scene.prepared.glb\n"
      "  shadowkit info --json scene.prepared.glb");
  app.add_option("file", opts->input, "A prepared scene (.glb)")->required();
  app.add_flag("--json", opts->json, "Print the summary as JSON");
  return [opts] { return run_info(*opts); };
}

}  // namespace tools
