// SPDX-License-Identifier: GPL-3.0-or-later
// PLY reader: ascii, binary_little_endian and binary_big_endian; any property types and
// order. Faces come from element "face" (list "vertex_indices" or "vertex_index") and from
// element "tristrips" (list "vertex_indices", -1 restarts a strip), which is how igea.ply
// stores its triangles; every other element is skipped, lists included.
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "io/io_internal.hpp"
#include "io/text_scanner.hpp"

namespace geom::io {
namespace {

enum class Type { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

std::optional<Type> parse_type(std::string_view name) {
  if (name == "char" || name == "int8") return Type::kInt8;
  if (name == "uchar" || name == "uint8") return Type::kUInt8;
  if (name == "short" || name == "int16") return Type::kInt16;
  if (name == "ushort" || name == "uint16") return Type::kUInt16;
  if (name == "int" || name == "int32") return Type::kInt32;
  if (name == "uint" || name == "uint32") return Type::kUInt32;
  if (name == "float" || name == "float32") return Type::kFloat32;
  if (name == "double" || name == "float64") return Type::kFloat64;
  return std::nullopt;
}

size_t size_of(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUInt8:
      return 1;
    case Type::kInt16:
    case Type::kUInt16:
      return 2;
    case Type::kInt32:
    case Type::kUInt32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 1;
}

bool is_integral(Type t) {
  return t != Type::kFloat32 && t != Type::kFloat64;
}

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::kUInt8;
  Type type = Type::kFloat32;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
  size_t header_offset = 0;  // where its "element" line starts, for messages

  // Bytes per item when no property is a list; nullopt otherwise.
  std::optional<size_t> fixed_size() const {
    size_t n = 0;
    for (const Property& p : properties) {
      if (p.is_list) return std::nullopt;
      n += size_of(p.type);
    }
    return n;
  }
  // The fewest bytes one binary item can take (empty lists).
  size_t min_size() const {
    size_t n = 0;
    for (const Property& p : properties) n += size_of(p.is_list ? p.count_type : p.type);
    return n;
  }
  int find(std::string_view property_name) const {
    for (size_t i = 0; i < properties.size(); ++i) {
      if (properties[i].name == property_name) return static_cast<int>(i);
    }
    return -1;
  }
};

enum class Encoding { kAscii, kBinaryLittle, kBinaryBig };

template <class T>
T load_raw(const unsigned char* p, bool swap) {
  T v;
  if (!swap) {
    std::memcpy(&v, p, sizeof(T));
    return v;
  }
  unsigned char b[sizeof(T)];
  for (size_t i = 0; i < sizeof(T); ++i) b[i] = p[sizeof(T) - 1 - i];
  std::memcpy(&v, b, sizeof(T));
  return v;
}

double load_double(const unsigned char* p, Type t, bool swap) {
  switch (t) {
    case Type::kInt8:
      return static_cast<int8_t>(p[0]);
    case Type::kUInt8:
      return p[0];
    case Type::kInt16:
      return load_raw<int16_t>(p, swap);
    case Type::kUInt16:
      return load_raw<uint16_t>(p, swap);
    case Type::kInt32:
      return load_raw<int32_t>(p, swap);
    case Type::kUInt32:
      return load_raw<uint32_t>(p, swap);
    case Type::kFloat32:
      return load_raw<float>(p, swap);
    case Type::kFloat64:
      return load_raw<double>(p, swap);
  }
  return 0;
}

// Integers exactly; floats only when integral (an index list typed float is odd but legal).
bool load_int(const unsigned char* p, Type t, bool swap, int64_t& out) {
  switch (t) {
    case Type::kInt8:
      out = static_cast<int8_t>(p[0]);
      return true;
    case Type::kUInt8:
      out = p[0];
      return true;
    case Type::kInt16:
      out = load_raw<int16_t>(p, swap);
      return true;
    case Type::kUInt16:
      out = load_raw<uint16_t>(p, swap);
      return true;
    case Type::kInt32:
      out = load_raw<int32_t>(p, swap);
      return true;
    case Type::kUInt32:
      out = load_raw<uint32_t>(p, swap);
      return true;
    default:
      break;
  }
  const double d = load_double(p, t, swap);
  if (!(d >= -9.0e15 && d <= 9.0e15) || d != static_cast<double>(static_cast<int64_t>(d)))
    return false;
  out = static_cast<int64_t>(d);
  return true;
}

// What the face-like elements contribute while they are read.
struct FaceSink {
  std::vector<uint32_t>* indices = nullptr;
  uint64_t vertex_count = 0;
  size_t polygon_count = 0;
  size_t polygon_triangles = 0;
  size_t strip_degenerate = 0;
  std::vector<uint32_t> polygon;  // scratch

  // Returns an error message, empty on success.
  std::string add_polygon() {
    if (polygon.size() < 3) {
      return "face with " + std::to_string(polygon.size()) + " vertices (a face needs at least 3)";
    }
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
      indices->insert(indices->end(), {polygon[0], polygon[k], polygon[k + 1]});
    }
    if (polygon.size() > 3) {
      ++polygon_count;
      polygon_triangles += polygon.size() - 2;
    }
    return {};
  }
  std::string check_index(int64_t v) const {
    if (v < 0 || static_cast<uint64_t>(v) >= vertex_count) {
      return "vertex index " + std::to_string(v) + " out of range (" +
             std::to_string(vertex_count) + " vertices)";
    }
    return {};
  }
  // Strip state: the last two vertices and the parity of the next triangle.
  int64_t s0 = -1, s1 = -1;
  size_t strip_len = 0;
  void strip_restart() { strip_len = 0; }
  std::string strip_add(int64_t v) {
    if (v == -1) {
      strip_restart();
      return {};
    }
    if (std::string e = check_index(v); !e.empty()) return e;
    if (strip_len >= 2) {
      const auto a = static_cast<uint32_t>(s0), b = static_cast<uint32_t>(s1),
                 c = static_cast<uint32_t>(v);
      // Triangles that repeat a vertex only join strips; they are not faces of the surface.
      if (a == b || b == c || a == c) {
        ++strip_degenerate;
      } else if (strip_len % 2 == 0) {
        indices->insert(indices->end(), {a, b, c});
      } else {
        indices->insert(indices->end(), {b, a, c});  // alternate winding keeps orientation
      }
    }
    s0 = s1;
    s1 = v;
    ++strip_len;
    return {};
  }
};

enum class Role { kSkip, kVertex, kFace, kStrips };

}  // namespace

Result<Scene> read_ply(std::string_view data, const std::string& file) {
  auto header_error = [&](size_t offset, std::string message) -> Error {
    return make_error(ErrorCode::kFormat, file, line_of(data, offset), std::move(message));
  };
  if (data.substr(0, 3) != "ply" || (data.size() > 3 && data[3] != '\n' && data[3] != '\r')) {
    return header_error(0, "not a PLY file (missing 'ply' magic)");
  }

  // Header: one keyword per line up to end_header.
  std::vector<Element> elements;
  std::optional<Encoding> encoding;
  size_t data_start = std::string_view::npos;
  TextScanner s(data);
  s.skip_line();
  while (!s.at_end()) {
    const size_t line_offset = s.offset();
    const std::string_view keyword = s.token();
    if (keyword == "end_header") {
      s.skip_blanks();  // tolerates "\r\n" and trailing blanks
      if (!s.at_end() && *s.pos() == '\n') s.set_pos(s.pos() + 1);
      data_start = s.offset();
      break;
    }
    if (keyword == "format") {
      const std::string_view f = s.token();
      if (f == "ascii")
        encoding = Encoding::kAscii;
      else if (f == "binary_little_endian")
        encoding = Encoding::kBinaryLittle;
      else if (f == "binary_big_endian")
        encoding = Encoding::kBinaryBig;
      else
        return header_error(line_offset, "unknown PLY format '" + std::string(f) + "'");
    } else if (keyword == "element") {
      Element e;
      e.name = std::string(s.token());
      e.header_offset = line_offset;
      s.skip_blanks();
      if (e.name.empty() || !s.parse_int(e.count))
        return header_error(line_offset, "malformed element line");
      elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (elements.empty()) return header_error(line_offset, "property before any element");
      Property p;
      std::string_view t = s.token();
      if (t == "list") {
        p.is_list = true;
        auto ct = parse_type(s.token());
        auto it = parse_type(s.token());
        if (!ct || !it || !is_integral(*ct))
          return header_error(line_offset, "malformed list property");
        p.count_type = *ct;
        p.type = *it;
      } else {
        auto pt = parse_type(t);
        if (!pt) return header_error(line_offset, "unknown property type '" + std::string(t) + "'");
        p.type = *pt;
      }
      p.name = std::string(s.token());
      if (p.name.empty()) return header_error(line_offset, "property without a name");
      elements.back().properties.push_back(std::move(p));
    } else if (!keyword.empty() && keyword != "comment" && keyword != "obj_info") {
      return header_error(line_offset, "unknown header keyword '" + std::string(keyword) + "'");
    }
    s.skip_line();
  }
  if (data_start == std::string_view::npos)
    return header_error(data.size(), "truncated header (no end_header)");
  if (!encoding) return header_error(0, "header has no format line");

  // Roles and the up-front checks that keep a lying header from allocating.
  const Element* vertex_element = nullptr;
  int ix = -1, iy = -1, iz = -1;
  std::vector<Role> roles(elements.size(), Role::kSkip);
  std::vector<int> list_index(elements.size(), -1);
  const size_t remaining = data.size() - data_start;
  for (size_t i = 0; i < elements.size(); ++i) {
    const Element& e = elements[i];
    if (*encoding != Encoding::kAscii) {
      const size_t min = e.min_size();
      if (min && e.count > remaining / min) {
        return make_error(ErrorCode::kFormat, file, line_of(data, e.header_offset),
                          "truncated: header declares " + std::to_string(e.count) + " " + e.name +
                              " items but only " + std::to_string(remaining) +
                              " data bytes follow");
      }
    } else if (!e.properties.empty() && e.count > (remaining + 1) / (2 * e.properties.size())) {
      return make_error(ErrorCode::kFormat, file, line_of(data, e.header_offset),
                        "truncated: header declares " + std::to_string(e.count) + " " + e.name +
                            " items but only " + std::to_string(remaining) + " data bytes follow");
    }
    if (e.name == "vertex" && !vertex_element) {
      vertex_element = &e;
      ix = e.find("x");
      iy = e.find("y");
      iz = e.find("z");
      if (ix < 0 || iy < 0 || iz < 0 || e.properties[ix].is_list || e.properties[iy].is_list ||
          e.properties[iz].is_list) {
        return make_error(ErrorCode::kFormat, file, line_of(data, e.header_offset),
                          "vertex element lacks scalar x, y, z properties");
      }
      roles[i] = Role::kVertex;
    } else if (e.name == "face" || e.name == "tristrips") {
      int li = e.find("vertex_indices");
      if (li < 0 && e.name == "face") li = e.find("vertex_index");
      if (li >= 0 && e.properties[li].is_list) {
        // Float-typed index lists are legal PLY; load_int checks each value is integral.
        roles[i] = e.name == "face" ? Role::kFace : Role::kStrips;
        list_index[i] = li;
      } else if (e.count > 0) {
        return make_error(ErrorCode::kFormat, file, line_of(data, e.header_offset),
                          "element '" + e.name + "' has no vertex_indices list");
      }
    }
  }
  if (!vertex_element) return make_error(ErrorCode::kEmpty, file, "", "no vertex element");

  Mesh mesh;
  mesh.positions.resize(vertex_element->count);
  FaceSink sink;
  sink.indices = &mesh.indices;
  sink.vertex_count = vertex_element->count;
  std::vector<double> values;  // ascii scratch: one item's scalar values by property

  const bool swap =
      (*encoding == Encoding::kBinaryBig) != (std::endian::native == std::endian::big);
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  size_t pos = data_start;
  TextScanner ascii(data);
  ascii.set_pos(data.data() + data_start);

  for (size_t ei = 0; ei < elements.size(); ++ei) {
    const Element& e = elements[ei];
    const Role role = roles[ei];
    if (role == Role::kFace) mesh.indices.reserve(mesh.indices.size() + e.count * 3);
    if (*encoding != Encoding::kAscii) {
      auto binary_error = [&](uint64_t item, std::string message) -> Error {
        return make_error(
            ErrorCode::kFormat, file,
            "byte " + std::to_string(pos) + " (" + e.name + " " + std::to_string(item) + ")",
            std::move(message));
      };
      const auto fixed = e.fixed_size();
      if (fixed && role != Role::kVertex) {
        if (*fixed * e.count > data.size() - pos)
          return binary_error(0, "truncated " + e.name + " data");
        if (role == Role::kSkip || e.count == 0) {
          pos += *fixed * e.count;
          continue;
        }
      }
      if (role == Role::kVertex && fixed) {
        // The common case, read at memory speed: fixed stride, x/y/z at known offsets.
        const size_t stride = *fixed;
        if (stride * e.count > data.size() - pos) return binary_error(0, "truncated vertex data");
        size_t off[3] = {0, 0, 0};
        const int want[3] = {ix, iy, iz};
        for (int k = 0; k < 3; ++k) {
          for (int j = 0; j < want[k]; ++j) off[k] += size_of(e.properties[j].type);
        }
        const Type tx = e.properties[ix].type, ty = e.properties[iy].type,
                   tz = e.properties[iz].type;
        const bool all_float = tx == Type::kFloat32 && ty == tx && tz == tx && !swap;
        for (uint64_t v = 0; v < e.count; ++v) {
          const unsigned char* item = bytes + pos + v * stride;
          glm::dvec3 p;
          if (all_float) {
            float f[3];
            std::memcpy(&f[0], item + off[0], 4);
            std::memcpy(&f[1], item + off[1], 4);
            std::memcpy(&f[2], item + off[2], 4);
            p = {f[0], f[1], f[2]};
          } else {
            p = {load_double(item + off[0], tx, swap), load_double(item + off[1], ty, swap),
                 load_double(item + off[2], tz, swap)};
          }
          if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            pos += v * stride;
            return binary_error(v, "non-finite vertex coordinate");
          }
          mesh.positions[v] = p;
        }
        pos += stride * e.count;
        continue;
      }
      // General path: item by item, property by property, every read bounds-checked.
      for (uint64_t item = 0; item < e.count; ++item) {
        glm::dvec3 p{0.0};
        for (size_t pi = 0; pi < e.properties.size(); ++pi) {
          const Property& prop = e.properties[pi];
          if (!prop.is_list) {
            const size_t n = size_of(prop.type);
            if (n > data.size() - pos) return binary_error(item, "truncated " + e.name + " data");
            if (role == Role::kVertex) {
              if (static_cast<int>(pi) == ix) p.x = load_double(bytes + pos, prop.type, swap);
              if (static_cast<int>(pi) == iy) p.y = load_double(bytes + pos, prop.type, swap);
              if (static_cast<int>(pi) == iz) p.z = load_double(bytes + pos, prop.type, swap);
            }
            pos += n;
            continue;
          }
          const size_t cn = size_of(prop.count_type);
          if (cn > data.size() - pos) return binary_error(item, "truncated " + e.name + " data");
          int64_t count = 0;
          load_int(bytes + pos, prop.count_type, swap, count);
          if (count < 0) return binary_error(item, "negative list length");
          const size_t in = size_of(prop.type);
          if (static_cast<uint64_t>(count) > (data.size() - pos - cn) / in) {
            return binary_error(
                item, "truncated: list of " + std::to_string(count) + " entries runs past the end");
          }
          pos += cn;
          if (static_cast<int>(pi) != list_index[ei]) {
            pos += static_cast<size_t>(count) * in;
            continue;
          }
          sink.polygon.clear();
          if (role == Role::kStrips) sink.strip_restart();
          for (int64_t k = 0; k < count; ++k, pos += in) {
            int64_t v;
            if (!load_int(bytes + pos, prop.type, swap, v))
              return binary_error(item, "non-integral vertex index");
            if (role == Role::kStrips) {
              if (std::string err = sink.strip_add(v); !err.empty()) {
                return make_error(ErrorCode::kRange, file,
                                  "byte " + std::to_string(pos) + " (" + e.name + " " +
                                      std::to_string(item) + ")",
                                  err);
              }
            } else {
              if (std::string err = sink.check_index(v); !err.empty()) {
                return make_error(ErrorCode::kRange, file,
                                  "byte " + std::to_string(pos) + " (" + e.name + " " +
                                      std::to_string(item) + ")",
                                  err);
              }
              sink.polygon.push_back(static_cast<uint32_t>(v));
            }
          }
          if (role == Role::kFace) {
            if (std::string err = sink.add_polygon(); !err.empty()) return binary_error(item, err);
          }
        }
        if (role == Role::kVertex) {
          if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            return binary_error(item, "non-finite vertex coordinate");
          }
          mesh.positions[item] = p;
        }
      }
      continue;
    }

    // ASCII: whitespace-separated values, items need not keep to one line each. Items of
    // no properties hold no text at all, so their count is bounded by nothing in the file
    // (2^64-1 of them would take centuries to loop over): there is nothing to read.
    if (e.properties.empty()) continue;
    auto ascii_error = [&](ErrorCode code, uint64_t item, std::string message) -> Error {
      return make_error(
          code, file,
          line_of(data, ascii.offset()) + " (" + e.name + " " + std::to_string(item) + ")",
          std::move(message));
    };
    for (uint64_t item = 0; item < e.count; ++item) {
      glm::dvec3 p{0.0};
      for (size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Property& prop = e.properties[pi];
        ascii.skip_space();
        if (ascii.at_end())
          return ascii_error(ErrorCode::kFormat, item, "truncated " + e.name + " data");
        if (!prop.is_list) {
          if (role == Role::kVertex && (static_cast<int>(pi) == ix || static_cast<int>(pi) == iy ||
                                        static_cast<int>(pi) == iz)) {
            double d;
            if (!ascii.parse_double(d))
              return ascii_error(ErrorCode::kFormat, item, "malformed number");
            if (!std::isfinite(d))
              return ascii_error(ErrorCode::kFormat, item, "non-finite vertex coordinate");
            (static_cast<int>(pi) == ix ? p.x : static_cast<int>(pi) == iy ? p.y : p.z) = d;
          } else {
            ascii.token();
          }
          continue;
        }
        int64_t count = 0;
        if (!ascii.parse_int(count) || !TextScanner::is_delim(*ascii.pos())) {
          return ascii_error(ErrorCode::kFormat, item, "malformed list length");
        }
        if (count < 0 || static_cast<uint64_t>(count) > (data.size() - ascii.offset()) / 2 + 1) {
          return ascii_error(ErrorCode::kFormat, item,
                             "list length " + std::to_string(count) + " runs past the end");
        }
        const bool wanted = static_cast<int>(pi) == list_index[ei];
        if (wanted) {
          sink.polygon.clear();
          if (role == Role::kStrips) sink.strip_restart();
        }
        for (int64_t k = 0; k < count; ++k) {
          ascii.skip_space();
          if (ascii.at_end()) return ascii_error(ErrorCode::kFormat, item, "truncated list");
          if (!wanted) {
            ascii.token();
            continue;
          }
          int64_t v;
          if (!ascii.parse_int(v) || !TextScanner::is_delim(*ascii.pos())) {
            return ascii_error(ErrorCode::kFormat, item, "malformed vertex index");
          }
          std::string err = role == Role::kStrips ? sink.strip_add(v) : sink.check_index(v);
          if (!err.empty()) return ascii_error(ErrorCode::kRange, item, err);
          if (role == Role::kFace) sink.polygon.push_back(static_cast<uint32_t>(v));
        }
        if (wanted && role == Role::kFace) {
          if (std::string err = sink.add_polygon(); !err.empty())
            return ascii_error(ErrorCode::kFormat, item, err);
        }
      }
      if (role == Role::kVertex) mesh.positions[item] = p;
      // Writers put one item per line; values left over mean the data does not follow the
      // header, and reading on would misattribute every later value.
      ascii.skip_blanks();
      if (!ascii.at_end() && *ascii.pos() != '\n') {
        return ascii_error(ErrorCode::kFormat, item,
                           "extra values after " + e.name + " " + std::to_string(item) +
                               " (the data does not match the header's properties)");
      }
    }
  }

  if (mesh.indices.empty()) {
    return make_error(
        ErrorCode::kEmpty, file, "",
        mesh.positions.empty()
            ? "no vertices and no faces"
            : "no faces (" + std::to_string(mesh.positions.size()) + " vertices only)");
  }
  Scene scene = single_mesh_scene(std::move(mesh), file);
  if (sink.polygon_count)
    scene.warnings.push_back(polygon_warning(sink.polygon_count, sink.polygon_triangles));
  if (sink.strip_degenerate) {
    scene.warnings.push_back(std::to_string(sink.strip_degenerate) +
                             " degenerate triangle-strip joins (repeated vertex) skipped");
  }
  return scene;
}

}  // namespace geom::io
