// SPDX-License-Identifier: GPL-3.0-or-later
// A prepared scene: every mesh judged as a shadow-volume blocker, blockers with their edge
// adjacency and k-d sub-objects, and a BVH over the scene, stored in a glTF 2.0 .glb whose
// vendor extension "SHADOWKIT_prepared" holds the precomputed arrays.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geom/adjacency.hpp"
#include "geom/closed_parts.hpp"
#include "geom/error.hpp"
#include "geom/hierarchy.hpp"
#include "geom/io.hpp"
#include "geom/kd_split.hpp"
#include "geom/mesh.hpp"
#include "geom/pieces.hpp"
#include "geom/repair.hpp"
#include "geom/scene.hpp"
#include "geom/shadow_proxy.hpp"
#include "geom/validate.hpp"

namespace geom {

// Version of the SHADOWKIT_prepared layout; a file with another version is refused.
// 2: meshes record the vertices written again for their normal and uv seams.
// 3: the k-d options; blockers' pieces; other meshes' closed parts.
inline constexpr uint32_t kPreparedVersion = 3;
inline constexpr const char* kPreparedExtension = "SHADOWKIT_prepared";

// What prepare() decided for one mesh.
struct MeshVerdict {
  bool blocker = false;   // a closed, oriented 2-manifold: casts shadow volumes
  bool repaired = false;  // made valid by geom::repair (PrepareOptions::repair)
  std::string reason;     // receiver-only: why (the validator's or repair's words)
  // Self-intersections were looked for and none found (true of every blocker): the
  // renderer's closed parts of a receiver-only mesh need no check of their own.
  bool self_intersection_free = false;
};

// Per mesh of PreparedScene::scene: everything the renderer needs to cast its shadow, so
// that it decides nothing again. Blockers have adjacency, split (one sub-object when the
// mesh has at most KdSplitOptions::max_leaf_triangles triangles) and pieces; other meshes
// their closed parts, which cast through their silhouettes while the rest casts as a soup.
struct PreparedMesh {
  MeshVerdict verdict;
  Bounds bounds;  // object space
  EdgeAdjacency adjacency;
  KdSplit split;
  Pieces pieces;
  // Of the mesh welded (geom::weld keeps the faces, so face ids hold for the mesh as stored);
  // each part is one piece, convex_parts says which are convex.
  ClosedPartFaces closed_parts;
  std::vector<uint8_t> convex_parts;
  // Blockers prepared with PrepareOptions::proxy: the lighter stand-in that casts the
  // shadow in the mesh's place (shadow_proxy.hpp), or why there is none.
  std::optional<ShadowProxy> proxy;
  std::string proxy_reason;
};

struct PreparedScene {
  // The scene as written: positions rounded to float (what glTF stores, so that what was
  // validated is what a reader gets), blockers welded (and repaired when asked), so that
  // adjacency indices refer to these meshes.
  Scene scene;
  std::vector<PreparedMesh> meshes;  // parallel to scene.meshes
  // Over every instance: blockers by sub-object, receivers whole; world-space bounds.
  Hierarchy hierarchy;
  KdSplitOptions kd;  // what the blockers were split with
  uint32_t version = kPreparedVersion;
  uint64_t checksum = 0;  // FNV-1a 64 of the written file's JSON (sans checksum) and buffer
};

struct PrepareOptions {
  bool repair = false;  // repair meshes that fail validation; still-invalid ones stay receivers
  RepairOptions repair_options;
  ValidateOptions validate_options;
  KdSplitOptions kd;
  BvhOptions bvh;
  std::optional<ProxyOptions> proxy;  // make a shadow proxy of every blocker
  // Called after each mesh (done of total), from the calling thread; may be empty.
  std::function<void(size_t done, size_t total)> progress;
};

// Validates every mesh (after rounding positions to float), optionally repairs the failing
// ones, and for every blocker welds it, builds the edge adjacency and the k-d split; then
// builds the hierarchy over all instances. A mesh that cannot be a blocker is not an error:
// it becomes receiver-only with the reason. Errors: a scene without meshes (kEmpty), an
// instance naming a missing mesh (kRange).
Result<PreparedScene> prepare(const Scene& scene, const PrepareOptions& options = {});

// Prepares the meshes of prepared.scene past prepared.meshes (added after prep, such as a
// ground) as prepare() does, and builds the hierarchy again. Errors: as prepare().
Status prepare_added_meshes(PreparedScene& prepared, const PrepareOptions& options = {});

// Writes a .glb: the scene as standard glTF 2.0 (as save_scene) plus the SHADOWKIT_prepared
// extension (in extensionsUsed, not extensionsRequired: other tools still read the scene)
// whose arrays are bufferViews of the binary buffer, with kPreparedVersion and a checksum.
// Materials, textures (embedded), normals and uvs are written as save_scene writes them.
// Temporary file then rename. Errors: those of save_scene, a path not ending in .glb.
Status write_prepared(const PreparedScene& prepared, const std::filesystem::path& path);

// Reads a file written by write_prepared, restoring every array exactly, without
// recomputing anything (vertices written again for attribute seams map back onto the
// mesh's own, so adjacency indices hold); `options` says what to read of the images. Errors:
// unreadable file, not a prepared scene (no extension: run `shadowkit prep`), another version,
// checksum mismatch (the file was edited after prep), arrays that do not fit the buffer or the
// meshes.
Result<PreparedScene> read_prepared(const std::filesystem::path& path,
                                    const LoadOptions& options = {});

// Whether a file is a .glb carrying the SHADOWKIT_prepared extension (any version), for
// tools that accept both raw and prepared scenes. Never fails: unreadable means false.
bool is_prepared_file(const std::filesystem::path& path);

}  // namespace geom
