// SPDX-License-Identifier: GPL-3.0-or-later
// Wavefront OBJ reader: v and f records only (vt/vn/groups/materials carry nothing the
// validator needs), as one raw polygon soup.
#include <cstdint>
#include <limits>
#include <vector>

#include "io/io_internal.hpp"
#include "io/text_scanner.hpp"

namespace geom::io {
namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

// Line continuations ("\" before the newline) become blanks of the same length, so byte
// offsets, and with them the line numbers of errors counted on the original, stay exact.
bool has_continuation(std::string_view data) {
  for (size_t i = data.find('\\'); i != std::string_view::npos; i = data.find('\\', i + 1)) {
    size_t j = i + 1;
    if (j < data.size() && data[j] == '\r') ++j;
    if (j < data.size() && data[j] == '\n') return true;
  }
  return false;
}

std::string join_continuations(std::string_view data) {
  std::string out(data);
  for (size_t i = out.find('\\'); i != std::string::npos; i = out.find('\\', i + 1)) {
    size_t j = i + 1;
    if (j < out.size() && out[j] == '\r') ++j;
    if (j < out.size() && out[j] == '\n') {
      for (size_t k = i; k <= j; ++k) out[k] = ' ';
    }
  }
  return out;
}

}  // namespace

Result<Scene> read_obj(std::string_view original, const std::string& file) {
  std::string joined;
  std::string_view data = original;
  if (has_continuation(original)) {
    joined = join_continuations(original);
    data = joined;
  }
  auto fail = [&](ErrorCode code, const char* at, std::string message) -> Error {
    return make_error(code, file, line_of(original, static_cast<size_t>(at - data.data())),
                      std::move(message));
  };

  Mesh mesh;
  // A vertex line takes at least 6 bytes ("v 0 0 0" less the final newline): a cheap cap for
  // the up-front reservation that never over-allocates on small files.
  mesh.positions.reserve(data.size() / 32);
  mesh.indices.reserve(data.size() / 16);
  std::vector<uint32_t> polygon;
  size_t polygon_count = 0;
  size_t polygon_triangles = 0;
  // Positive indices may point forward; they are checked once all vertices are known.
  int64_t max_index = 0;
  const char* max_index_at = nullptr;

  TextScanner s(data);
  while (true) {
    s.skip_space();
    if (s.at_end()) break;
    const char* line = s.pos();
    if (line[0] == 'v' && is_blank(line[1])) {
      s.set_pos(line + 1);
      glm::dvec3 p;
      for (int k = 0; k < 3; ++k) {
        s.skip_blanks();
        if (s.at_line_end())
          return fail(ErrorCode::kFormat, line, "vertex with fewer than 3 coordinates");
        if (!s.parse_double(p[k]))
          return fail(ErrorCode::kFormat, line, "malformed vertex coordinate");
        if (!std::isfinite(p[k]))
          return fail(ErrorCode::kFormat, line, "non-finite vertex coordinate");
      }
      mesh.positions.push_back(p);
    } else if (line[0] == 'f' && is_blank(line[1])) {
      s.set_pos(line + 1);
      polygon.clear();
      const int64_t vertex_count = static_cast<int64_t>(mesh.positions.size());
      for (;;) {
        s.skip_blanks();
        if (s.at_line_end()) break;
        int64_t index = 0;
        if (!s.parse_int(index))
          return fail(ErrorCode::kFormat, line, "malformed face vertex index");
        // Skip "/vt", "//vn", "/vt/vn" and trailing slashes: only the position index matters.
        const char* q = s.pos();
        while (*q == '/' || *q == '-' || *q == '+' || (*q >= '0' && *q <= '9')) ++q;
        if (!TextScanner::is_delim(*q))
          return fail(ErrorCode::kFormat, line, "malformed face vertex");
        s.set_pos(q);
        int64_t resolved;
        if (index > 0) {
          resolved = index - 1;
          if (index > max_index) {
            max_index = index;
            max_index_at = line;
          }
        } else if (index < 0) {
          resolved = vertex_count + index;  // relative to the vertices read so far
          if (resolved < 0) {
            return fail(ErrorCode::kRange, line,
                        "relative vertex index " + std::to_string(index) + " out of range (only " +
                            std::to_string(vertex_count) + " vertices so far)");
          }
        } else {
          return fail(ErrorCode::kRange, line, "vertex index 0 (OBJ indices start at 1)");
        }
        if (resolved > std::numeric_limits<uint32_t>::max() - 1) {
          return fail(ErrorCode::kRange, line,
                      "vertex index " + std::to_string(index) + " out of range");
        }
        polygon.push_back(static_cast<uint32_t>(resolved));
      }
      if (polygon.size() < 3) {
        return fail(
            ErrorCode::kFormat, line,
            "face with " + std::to_string(polygon.size()) + " vertices (a face needs at least 3)");
      }
      for (size_t k = 1; k + 1 < polygon.size(); ++k) {
        mesh.indices.insert(mesh.indices.end(), {polygon[0], polygon[k], polygon[k + 1]});
      }
      if (polygon.size() > 3) {
        ++polygon_count;
        polygon_triangles += polygon.size() - 2;
      }
    }
    s.skip_line();
  }

  if (max_index > static_cast<int64_t>(mesh.positions.size())) {
    return fail(ErrorCode::kRange, max_index_at,
                "vertex index " + std::to_string(max_index) + " out of range (" +
                    std::to_string(mesh.positions.size()) + " vertices)");
  }
  if (mesh.indices.empty()) return no_faces_error(mesh, file);
  Scene scene = single_mesh_scene(std::move(mesh), file);
  if (polygon_count) scene.warnings.push_back(polygon_warning(polygon_count, polygon_triangles));
  return scene;
}

}  // namespace geom::io
