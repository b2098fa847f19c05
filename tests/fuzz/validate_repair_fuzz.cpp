// SPDX-License-Identifier: GPL-3.0-or-later
// geom::validate and geom::repair on a small soup decoded from the fuzzer's bytes. Corners
// sit on an integer grid, so coincident vertices, collinear corners, coplanar crossings
// and duplicate faces (the cases exact predicates and the repair steps must survive) are
// common rather than measure-zero. At most 32 vertices and 64 faces keep CGAL's steps, and
// the one-second self-intersection budget, far below libFuzzer's timeout.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "geom/repair.hpp"
#include "geom/validate.hpp"

namespace {

constexpr size_t kMaxVertices = 32;
constexpr size_t kMaxFaces = 64;

struct Input {
  geom::Mesh mesh;
  geom::RepairOptions options;
};

// Byte 0: vertex count; byte 1: repair option bits; then three signed bytes per vertex;
// then one byte per corner (modulo the vertex count) for the faces.
bool decode(const uint8_t* data, size_t size, Input& in) {
  if (size < 2) return false;
  const size_t vertex_count = 3 + data[0] % (kMaxVertices - 2);
  const uint8_t bits = data[1];
  size_t at = 2;
  if (size < at + 3 * vertex_count) return false;
  for (size_t v = 0; v < vertex_count; ++v, at += 3) {
    in.mesh.positions.push_back({static_cast<int8_t>(data[at]), static_cast<int8_t>(data[at + 1]),
                                 static_cast<int8_t>(data[at + 2])});
  }
  for (; at + 3 <= size && in.mesh.face_count() < kMaxFaces; at += 3) {
    for (size_t k = 0; k < 3; ++k) in.mesh.indices.push_back(data[at + k] % vertex_count);
  }
  in.options.weld_tolerance = (bits & 1) ? 1.5 : 0.0;
  in.options.fill_holes = !(bits & 2);
  in.options.fair_patches = bits & 4;
  in.options.remove_self_intersections = !(bits & 8);
  in.options.keep_largest = bits & 16;
  in.options.self_intersection_envelope = (bits & 32) ? 0.01 : 0.0;
  in.options.self_intersection_budget_s = 1.0;
  return true;
}

void check_indices(const geom::Mesh& mesh, const std::string& what) {
  if (mesh.indices.size() % 3 != 0) fuzz::fail(what + ": index count not a multiple of 3");
  for (uint32_t i : mesh.indices) {
    if (i >= mesh.positions.size()) fuzz::fail(what + ": index out of range");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Input in;
  if (!decode(data, size, in)) return 0;
  const geom::ValidationReport report = geom::validate(in.mesh);
  if (report.valid_blocker && !geom::is_closed_manifold(in.mesh)) {
    fuzz::fail("validate calls a mesh a blocker that is_closed_manifold refuses");
  }
  const geom::RepairResult repaired = geom::repair(in.mesh, in.options);
  check_indices(repaired.mesh, "repaired mesh");
  if (repaired.valid_blocker && !geom::validate(repaired.mesh).valid_blocker) {
    fuzz::fail("repair calls its result valid, validate does not");
  }
  if (!repaired.valid_blocker && repaired.reason.empty()) {
    fuzz::fail("repair result invalid without a reason");
  }
  return 0;
}
