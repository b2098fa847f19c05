// SPDX-License-Identifier: GPL-3.0-or-later
// OFF reader (OFF, COFF, NOFF, CNOFF, STOFF...): '#' comments anywhere, per-vertex and
// per-face colour columns ignored, polygons fan-triangulated.
#include <cstdint>
#include <vector>

#include "io/io_internal.hpp"
#include "io/text_scanner.hpp"

namespace geom::io {

Result<Scene> read_off(std::string_view data, const std::string& file) {
  TextScanner s(data);
  auto fail = [&](ErrorCode code, std::string message) -> Error {
    return make_error(code, file, line_of(data, s.offset()), std::move(message));
  };
  s.skip_space_and_comments();
  // The keyword is letters ending in "OFF" ([ST][C][N][4][n]OFF); some writers glue the
  // counts straight onto it ("OFF8 6 12"), so the scan resumes right after "OFF".
  const char* k = s.pos();
  const char* k_end = k;
  while (k_end < data.data() + data.size() &&
         ((*k_end >= 'A' && *k_end <= 'Z') || (*k_end >= 'a' && *k_end <= 'z')))
    ++k_end;
  const std::string_view keyword(k, static_cast<size_t>(k_end - k));
  const size_t off_at = keyword.rfind("OFF");
  if (off_at == std::string_view::npos || off_at + 3 != keyword.size()) {
    return fail(ErrorCode::kFormat, "not an OFF file (missing OFF keyword)");
  }
  const std::string_view prefix = keyword.substr(0, off_at);
  if (prefix.find('4') != std::string_view::npos || prefix.find('n') != std::string_view::npos) {
    return fail(ErrorCode::kUnsupported, "only 3-dimensional OFF is supported");
  }
  s.set_pos(k_end);

  uint64_t counts[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    if (i == 2)
      s.skip_blanks();  // an edge count, when present, shares the line
    else
      s.skip_space_and_comments();
    const char* before = s.pos();
    if (!s.parse_int(counts[i]) || !TextScanner::is_delim(*s.pos())) {
      s.set_pos(before);
      if (i == 2) break;  // the edge count is optional in practice
      return fail(ErrorCode::kFormat, "malformed vertex/face counts");
    }
  }
  const uint64_t vertex_count = counts[0], face_count = counts[1];
  // Each vertex needs at least 3 numbers and 3 separators, each face at least 4 and 4.
  const size_t remaining = data.size() - s.offset();
  if (vertex_count > remaining / 6 + 1 || face_count > remaining / 8 + 1) {
    return fail(ErrorCode::kFormat, "truncated: header declares " + std::to_string(vertex_count) +
                                        " vertices and " + std::to_string(face_count) +
                                        " faces but only " + std::to_string(remaining) +
                                        " bytes follow");
  }
  s.skip_line();

  Mesh mesh;
  mesh.positions.resize(vertex_count);
  mesh.indices.reserve(face_count * 3);
  for (uint64_t v = 0; v < vertex_count; ++v) {
    glm::dvec3 p;
    for (int c = 0; c < 3; ++c) {
      s.skip_space_and_comments();
      if (s.at_end())
        return fail(ErrorCode::kFormat, "truncated: vertex " + std::to_string(v) + " missing");
      if (!s.parse_double(p[c]))
        return fail(ErrorCode::kFormat, "malformed coordinate of vertex " + std::to_string(v));
      if (!std::isfinite(p[c]))
        return fail(ErrorCode::kFormat, "non-finite coordinate of vertex " + std::to_string(v));
    }
    mesh.positions[v] = p;
    s.skip_line();  // colours, normals, texture coordinates
  }
  std::vector<uint32_t> polygon;
  size_t polygon_count = 0, polygon_triangles = 0;
  for (uint64_t f = 0; f < face_count; ++f) {
    s.skip_space_and_comments();
    if (s.at_end())
      return fail(ErrorCode::kFormat, "truncated: face " + std::to_string(f) + " missing");
    uint64_t n = 0;
    if (!s.parse_int(n) || !TextScanner::is_delim(*s.pos())) {
      return fail(ErrorCode::kFormat, "malformed vertex count of face " + std::to_string(f));
    }
    if (n < 3)
      return fail(ErrorCode::kFormat, "face " + std::to_string(f) + " has " + std::to_string(n) +
                                          " vertices (a face needs at least 3)");
    if (n > (data.size() - s.offset()) / 2 + 1)
      return fail(ErrorCode::kFormat, "truncated: face " + std::to_string(f));
    polygon.clear();
    for (uint64_t i = 0; i < n; ++i) {
      s.skip_space_and_comments();
      int64_t index = 0;
      if (s.at_end()) return fail(ErrorCode::kFormat, "truncated: face " + std::to_string(f));
      if (!s.parse_int(index) || !TextScanner::is_delim(*s.pos())) {
        return fail(ErrorCode::kFormat, "malformed vertex index in face " + std::to_string(f));
      }
      if (index < 0 || static_cast<uint64_t>(index) >= vertex_count) {
        return fail(ErrorCode::kRange, "vertex index " + std::to_string(index) + " of face " +
                                           std::to_string(f) + " out of range (" +
                                           std::to_string(vertex_count) + " vertices)");
      }
      polygon.push_back(static_cast<uint32_t>(index));
    }
    for (size_t i = 1; i + 1 < polygon.size(); ++i) {
      mesh.indices.insert(mesh.indices.end(), {polygon[0], polygon[i], polygon[i + 1]});
    }
    if (n > 3) {
      ++polygon_count;
      polygon_triangles += n - 2;
    }
    s.skip_line();  // face colours
  }
  if (mesh.indices.empty()) {
    return make_error(ErrorCode::kEmpty, file, "",
                      vertex_count == 0
                          ? "no vertices and no faces"
                          : "no faces (" + std::to_string(vertex_count) + " vertices only)");
  }
  Scene scene = single_mesh_scene(std::move(mesh), file);
  if (polygon_count) scene.warnings.push_back(polygon_warning(polygon_count, polygon_triangles));
  return scene;
}

}  // namespace geom::io
