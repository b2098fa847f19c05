// SPDX-License-Identifier: GPL-3.0-or-later
// STL reader, ascii and binary. Binary is recognised by its size (84 + 50 * count bytes),
// never by the "solid" prefix: many binary exporters start their 80-byte header with
// "solid". Each triangle keeps its own three vertices, as the file stores them.
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "io/io_internal.hpp"
#include "io/text_scanner.hpp"

namespace geom::io {
namespace {

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

bool starts_with_solid(std::string_view data) {
  size_t i = 0;
  while (i < data.size() && TextScanner::is_space(data[i])) ++i;
  return data.size() - i >= 5 && iequals(data.substr(i, 5), "solid") &&
         (data.size() - i == 5 || TextScanner::is_space(data[i + 5]));
}

Result<Scene> read_binary(std::string_view data, const std::string& file, uint64_t count) {
  if (count == 0)
    return make_error(ErrorCode::kEmpty, file, "byte 80", "binary STL with 0 triangles");
  if (count * 3 > std::numeric_limits<uint32_t>::max()) {
    return make_error(ErrorCode::kRange, file, "byte 80", "too many triangles for 32-bit indices");
  }
  Mesh mesh;
  mesh.positions.resize(count * 3);
  mesh.indices.resize(count * 3);
  const char* base = data.data() + 84;
  for (uint64_t t = 0; t < count; ++t) {
    float f[9];
    std::memcpy(f, base + t * 50 + 12, sizeof f);  // after the facet normal
    for (int k = 0; k < 9; ++k) {
      if (!std::isfinite(f[k])) {
        return make_error(ErrorCode::kFormat, file,
                          "byte " + std::to_string(84 + t * 50 + 12 + 4 * k) + " (triangle " +
                              std::to_string(t) + ")",
                          "non-finite vertex coordinate");
      }
    }
    for (int v = 0; v < 3; ++v) {
      mesh.positions[t * 3 + v] = {f[3 * v], f[3 * v + 1], f[3 * v + 2]};
      mesh.indices[t * 3 + v] = static_cast<uint32_t>(t * 3 + v);
    }
  }
  return single_mesh_scene(std::move(mesh), file);
}

Result<Scene> read_ascii(std::string_view data, const std::string& file) {
  TextScanner s(data);
  auto fail = [&](ErrorCode code, const char* at, std::string message) -> Error {
    return make_error(code, file, line_of(data, static_cast<size_t>(at - data.data())),
                      std::move(message));
  };
  Mesh mesh;
  mesh.positions.reserve(data.size() / 64);
  mesh.indices.reserve(data.size() / 64);
  bool in_loop = false;
  bool in_solid = false;
  const char* loop_at = nullptr;
  size_t loop_start = 0;
  size_t polygon_count = 0, polygon_triangles = 0;
  for (;;) {
    s.skip_space();
    if (s.at_end()) break;
    const char* at = s.pos();
    const std::string_view word = s.token();
    if (iequals(word, "vertex")) {
      if (!in_loop) return fail(ErrorCode::kFormat, at, "vertex outside 'outer loop'");
      glm::dvec3 p;
      for (int k = 0; k < 3; ++k) {
        s.skip_blanks();
        if (!s.parse_double(p[k]))
          return fail(ErrorCode::kFormat, at, "malformed vertex coordinate");
        if (!std::isfinite(p[k]))
          return fail(ErrorCode::kFormat, at, "non-finite vertex coordinate");
      }
      mesh.positions.push_back(p);
    } else if (iequals(word, "outer")) {
      if (in_loop) return fail(ErrorCode::kFormat, at, "'outer loop' inside a loop");
      in_loop = true;
      loop_at = at;
      loop_start = mesh.positions.size();
    } else if (iequals(word, "endloop")) {
      if (!in_loop) return fail(ErrorCode::kFormat, at, "'endloop' without 'outer loop'");
      in_loop = false;
      const size_t n = mesh.positions.size() - loop_start;
      if (n < 3)
        return fail(ErrorCode::kFormat, loop_at,
                    "facet with " + std::to_string(n) + " vertices (a face needs at least 3)");
      if (mesh.positions.size() > std::numeric_limits<uint32_t>::max()) {
        return fail(ErrorCode::kRange, at, "too many vertices for 32-bit indices");
      }
      const auto first = static_cast<uint32_t>(loop_start);
      for (size_t k = 1; k + 1 < n; ++k) {
        mesh.indices.insert(mesh.indices.end(), {first, static_cast<uint32_t>(first + k),
                                                 static_cast<uint32_t>(first + k + 1)});
      }
      if (n > 3) {
        ++polygon_count;
        polygon_triangles += n - 2;
      }
    } else if (iequals(word, "solid") || iequals(word, "facet") || iequals(word, "endfacet") ||
               iequals(word, "endsolid")) {
      if (iequals(word, "solid")) in_solid = true;
      if (iequals(word, "endsolid")) in_solid = false;
      if (in_loop)
        return fail(ErrorCode::kFormat, at,
                    std::string(word).append(" inside a loop (missing endloop)"));
    } else {
      std::string message = "unexpected '";
      message.append(word.substr(0, 32)).append("' in ascii STL");
      return fail(ErrorCode::kFormat, at, std::move(message));
    }
    s.skip_line();  // names after solid/endsolid, the facet normal, "loop"
  }
  if (in_loop) return fail(ErrorCode::kFormat, loop_at, "truncated: loop not closed");
  // Without the closing keyword a file cut at a facet boundary would pass as complete.
  if (in_solid)
    return fail(ErrorCode::kFormat, data.data() + data.size(), "truncated: no endsolid");
  if (mesh.indices.empty()) return make_error(ErrorCode::kEmpty, file, "", "no facets");
  Scene scene = single_mesh_scene(std::move(mesh), file);
  if (polygon_count) scene.warnings.push_back(polygon_warning(polygon_count, polygon_triangles));
  return scene;
}

}  // namespace

Result<Scene> read_stl(std::string_view data, const std::string& file) {
  if (data.size() >= 84) {
    uint32_t count;
    std::memcpy(&count, data.data() + 80, 4);  // little endian on every host we build for
    const uint64_t expected = 84 + 50 * static_cast<uint64_t>(count);
    if (expected == data.size()) return read_binary(data, file, count);
    if (!starts_with_solid(data)) {
      if (expected < data.size()) {
        // Some exporters pad the file; the declared triangles are all there.
        auto scene = read_binary(data, file, count);
        if (scene)
          scene->warnings.push_back(std::to_string(data.size() - expected) +
                                    " trailing bytes after the triangles ignored");
        return scene;
      }
      return make_error(ErrorCode::kFormat, file, "byte 80",
                        "truncated binary STL: header declares " + std::to_string(count) +
                            " triangles (" + std::to_string(expected) +
                            " bytes) but the file has " + std::to_string(data.size()) + " bytes");
    }
  } else if (!starts_with_solid(data)) {
    return make_error(ErrorCode::kFormat, file, "byte 0",
                      "truncated binary STL: " + std::to_string(data.size()) +
                          " bytes, less than the 84-byte header");
  }
  return read_ascii(data, file);
}

}  // namespace geom::io
