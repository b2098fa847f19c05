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

// The header: its elements in file order, the encoding, where the data starts.
struct Header {
  std::vector<Element> elements;
  Encoding encoding = Encoding::kAscii;
  size_t data_start = 0;
};

Error header_error(std::string_view data, const std::string& file, size_t offset,
                   std::string message) {
  return make_error(ErrorCode::kFormat, file, line_of(data, offset), std::move(message));
}

// One "property" line after its keyword: a scalar or a list, typed and named.
Result<Property> parse_property(TextScanner& s, std::string_view data, const std::string& file,
                                size_t line_offset) {
  Property p;
  std::string_view t = s.token();
  if (t == "list") {
    p.is_list = true;
    auto ct = parse_type(s.token());
    auto it = parse_type(s.token());
    if (!ct || !it || !is_integral(*ct)) {
      return header_error(data, file, line_offset, "malformed list property");
    }
    p.count_type = *ct;
    p.type = *it;
  } else {
    auto pt = parse_type(t);
    if (!pt) {
      return header_error(data, file, line_offset,
                          "unknown property type '" + std::string(t) + "'");
    }
    p.type = *pt;
  }
  p.name = std::string(s.token());
  if (p.name.empty()) return header_error(data, file, line_offset, "property without a name");
  return p;
}

// Pass 1: one keyword per line up to end_header.
Result<Header> parse_header(std::string_view data, const std::string& file) {
  if (data.substr(0, 3) != "ply" || (data.size() > 3 && data[3] != '\n' && data[3] != '\r')) {
    return header_error(data, file, 0, "not a PLY file (missing 'ply' magic)");
  }
  Header header;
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
      if (f == "ascii") {
        encoding = Encoding::kAscii;
      } else if (f == "binary_little_endian") {
        encoding = Encoding::kBinaryLittle;
      } else if (f == "binary_big_endian") {
        encoding = Encoding::kBinaryBig;
      } else {
        return header_error(data, file, line_offset, "unknown PLY format '" + std::string(f) + "'");
      }
    } else if (keyword == "element") {
      Element e;
      e.name = std::string(s.token());
      e.header_offset = line_offset;
      s.skip_blanks();
      if (e.name.empty() || !s.parse_int(e.count)) {
        return header_error(data, file, line_offset, "malformed element line");
      }
      header.elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (header.elements.empty()) {
        return header_error(data, file, line_offset, "property before any element");
      }
      Result<Property> property = parse_property(s, data, file, line_offset);
      if (!property) return property.error();
      header.elements.back().properties.push_back(std::move(*property));
    } else if (!keyword.empty() && keyword != "comment" && keyword != "obj_info") {
      return header_error(data, file, line_offset,
                          "unknown header keyword '" + std::string(keyword) + "'");
    }
    s.skip_line();
  }
  if (data_start == std::string_view::npos) {
    return header_error(data, file, data.size(), "truncated header (no end_header)");
  }
  if (!encoding) return header_error(data, file, 0, "header has no format line");
  header.encoding = *encoding;
  header.data_start = data_start;
  return header;
}

// What each element is to the reader, and the vertex element's x, y, z properties.
struct Layout {
  std::vector<Role> roles;
  std::vector<int> list_index;  // per element: its index list property, or -1
  const Element* vertex_element = nullptr;
  int ix = -1, iy = -1, iz = -1;
};

// Pass 2: roles, and the up-front checks that keep a lying header from allocating.
Result<Layout> lay_out(const Header& header, std::string_view data, const std::string& file) {
  Layout layout;
  layout.roles.assign(header.elements.size(), Role::kSkip);
  layout.list_index.assign(header.elements.size(), -1);
  const size_t remaining = data.size() - header.data_start;
  for (size_t i = 0; i < header.elements.size(); ++i) {
    const Element& e = header.elements[i];
    auto element_error = [&](std::string message) {
      return make_error(ErrorCode::kFormat, file, line_of(data, e.header_offset),
                        std::move(message));
    };
    const std::string truncated = "truncated: header declares " + std::to_string(e.count) + " " +
                                  e.name + " items but only " + std::to_string(remaining) +
                                  " data bytes follow";
    if (header.encoding != Encoding::kAscii) {
      const size_t min = e.min_size();
      if (min && e.count > remaining / min) return element_error(truncated);
    } else if (!e.properties.empty() && e.count > (remaining + 1) / (2 * e.properties.size())) {
      return element_error(truncated);
    }
    if (e.name == "vertex" && !layout.vertex_element) {
      layout.vertex_element = &e;
      layout.ix = e.find("x");
      layout.iy = e.find("y");
      layout.iz = e.find("z");
      if (layout.ix < 0 || layout.iy < 0 || layout.iz < 0 || e.properties[layout.ix].is_list ||
          e.properties[layout.iy].is_list || e.properties[layout.iz].is_list) {
        return element_error("vertex element lacks scalar x, y, z properties");
      }
      layout.roles[i] = Role::kVertex;
    } else if (e.name == "face" || e.name == "tristrips") {
      int li = e.find("vertex_indices");
      if (li < 0 && e.name == "face") li = e.find("vertex_index");
      if (li >= 0 && e.properties[li].is_list) {
        // Float-typed index lists are legal PLY; load_int checks each value is integral.
        layout.roles[i] = e.name == "face" ? Role::kFace : Role::kStrips;
        layout.list_index[i] = li;
      } else if (e.count > 0) {
        return element_error("element '" + e.name + "' has no vertex_indices list");
      }
    }
  }
  if (!layout.vertex_element) return make_error(ErrorCode::kEmpty, file, "", "no vertex element");
  return layout;
}

// Pass 3: the data, element by element, into the mesh and the face sink.
struct Reader {
  std::string_view data;
  const std::string& file;
  const std::vector<Element>& header_elements;
  const Layout& layout;
  bool swap = false;
  Mesh mesh;
  FaceSink sink;
  const unsigned char* bytes = nullptr;
  size_t pos = 0;  // binary: the next byte
  TextScanner ascii;

  Reader(std::string_view d, const std::string& f, const Header& header, const Layout& l)
      : data(d), file(f), header_elements(header.elements), layout(l), ascii(d) {
    swap = (header.encoding == Encoding::kBinaryBig) != (std::endian::native == std::endian::big);
    bytes = reinterpret_cast<const unsigned char*>(data.data());
    pos = header.data_start;
    ascii.set_pos(data.data() + header.data_start);
    mesh.positions.resize(layout.vertex_element->count);
    sink.indices = &mesh.indices;
    sink.vertex_count = layout.vertex_element->count;
  }

  bool is_coordinate(size_t property) const {
    const int pi = static_cast<int>(property);
    return pi == layout.ix || pi == layout.iy || pi == layout.iz;
  }
  double& coordinate(glm::dvec3& p, size_t property) const {
    const int pi = static_cast<int>(property);
    return pi == layout.ix ? p.x : pi == layout.iy ? p.y : p.z;
  }

  Error binary_error(const Element& e, uint64_t item, std::string message) const {
    return make_error(
        ErrorCode::kFormat, file,
        "byte " + std::to_string(pos) + " (" + e.name + " " + std::to_string(item) + ")",
        std::move(message));
  }

  // The common case, read at memory speed: fixed stride, x/y/z at known offsets.
  std::optional<Error> read_fixed_vertices(const Element& e, size_t stride) {
    if (stride * e.count > data.size() - pos) return binary_error(e, 0, "truncated vertex data");
    size_t off[3] = {0, 0, 0};
    const int want[3] = {layout.ix, layout.iy, layout.iz};
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < want[k]; ++j) off[k] += size_of(e.properties[j].type);
    }
    const Type tx = e.properties[layout.ix].type, ty = e.properties[layout.iy].type,
               tz = e.properties[layout.iz].type;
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
        return binary_error(e, v, "non-finite vertex coordinate");
      }
      mesh.positions[v] = p;
    }
    pos += stride * e.count;
    return std::nullopt;
  }

  // One binary list property of one item: its indices to the sink when it is the element's
  // index list, else skipped.
  std::optional<Error> read_binary_list(const Element& e, Role role, bool wanted,
                                        const Property& prop, uint64_t item) {
    const size_t cn = size_of(prop.count_type);
    if (cn > data.size() - pos) return binary_error(e, item, "truncated " + e.name + " data");
    int64_t count = 0;
    load_int(bytes + pos, prop.count_type, swap, count);
    if (count < 0) return binary_error(e, item, "negative list length");
    const size_t in = size_of(prop.type);
    if (static_cast<uint64_t>(count) > (data.size() - pos - cn) / in) {
      return binary_error(
          e, item, "truncated: list of " + std::to_string(count) + " entries runs past the end");
    }
    pos += cn;
    if (!wanted) {
      pos += static_cast<size_t>(count) * in;
      return std::nullopt;
    }
    sink.polygon.clear();
    if (role == Role::kStrips) sink.strip_restart();
    for (int64_t k = 0; k < count; ++k, pos += in) {
      int64_t v;
      if (!load_int(bytes + pos, prop.type, swap, v)) {
        return binary_error(e, item, "non-integral vertex index");
      }
      std::string err = role == Role::kStrips ? sink.strip_add(v) : sink.check_index(v);
      if (!err.empty()) {
        return make_error(
            ErrorCode::kRange, file,
            "byte " + std::to_string(pos) + " (" + e.name + " " + std::to_string(item) + ")", err);
      }
      if (role == Role::kFace) sink.polygon.push_back(static_cast<uint32_t>(v));
    }
    if (role == Role::kFace) {
      if (std::string err = sink.add_polygon(); !err.empty()) return binary_error(e, item, err);
    }
    return std::nullopt;
  }

  // General path: item by item, property by property, every read bounds-checked.
  std::optional<Error> read_binary_element(size_t element) {
    const Element& e = header_elements[element];
    const Role role = layout.roles[element];
    const auto fixed = e.fixed_size();
    if (fixed && role != Role::kVertex) {
      if (*fixed * e.count > data.size() - pos) {
        return binary_error(e, 0, "truncated " + e.name + " data");
      }
      if (role == Role::kSkip || e.count == 0) {
        pos += *fixed * e.count;
        return std::nullopt;
      }
    }
    if (role == Role::kVertex && fixed) return read_fixed_vertices(e, *fixed);
    for (uint64_t item = 0; item < e.count; ++item) {
      glm::dvec3 p{0.0};
      for (size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Property& prop = e.properties[pi];
        if (prop.is_list) {
          const bool wanted = static_cast<int>(pi) == layout.list_index[element];
          if (auto error = read_binary_list(e, role, wanted, prop, item)) return error;
          continue;
        }
        const size_t n = size_of(prop.type);
        if (n > data.size() - pos) return binary_error(e, item, "truncated " + e.name + " data");
        if (role == Role::kVertex && is_coordinate(pi)) {
          coordinate(p, pi) = load_double(bytes + pos, prop.type, swap);
        }
        pos += n;
      }
      if (role == Role::kVertex) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          return binary_error(e, item, "non-finite vertex coordinate");
        }
        mesh.positions[item] = p;
      }
    }
    return std::nullopt;
  }

  Error ascii_error(const Element& e, ErrorCode code, uint64_t item, std::string message) const {
    return make_error(
        code, file,
        line_of(data, ascii.offset()) + " (" + e.name + " " + std::to_string(item) + ")",
        std::move(message));
  }

  // One ASCII list property of one item, as read_binary_list.
  std::optional<Error> read_ascii_list(const Element& e, Role role, bool wanted, uint64_t item) {
    int64_t count = 0;
    if (!ascii.parse_int(count) || !TextScanner::is_delim(*ascii.pos())) {
      return ascii_error(e, ErrorCode::kFormat, item, "malformed list length");
    }
    if (count < 0 || static_cast<uint64_t>(count) > (data.size() - ascii.offset()) / 2 + 1) {
      return ascii_error(e, ErrorCode::kFormat, item,
                         "list length " + std::to_string(count) + " runs past the end");
    }
    if (wanted) {
      sink.polygon.clear();
      if (role == Role::kStrips) sink.strip_restart();
    }
    for (int64_t k = 0; k < count; ++k) {
      ascii.skip_space();
      if (ascii.at_end()) return ascii_error(e, ErrorCode::kFormat, item, "truncated list");
      if (!wanted) {
        ascii.token();
        continue;
      }
      int64_t v;
      if (!ascii.parse_int(v) || !TextScanner::is_delim(*ascii.pos())) {
        return ascii_error(e, ErrorCode::kFormat, item, "malformed vertex index");
      }
      std::string err = role == Role::kStrips ? sink.strip_add(v) : sink.check_index(v);
      if (!err.empty()) return ascii_error(e, ErrorCode::kRange, item, err);
      if (role == Role::kFace) sink.polygon.push_back(static_cast<uint32_t>(v));
    }
    if (wanted && role == Role::kFace) {
      if (std::string err = sink.add_polygon(); !err.empty()) {
        return ascii_error(e, ErrorCode::kFormat, item, err);
      }
    }
    return std::nullopt;
  }

  // ASCII: whitespace-separated values, items need not keep to one line each. Items of no
  // properties hold no text at all, so their count is bounded by nothing in the file (2^64-1
  // of them would take centuries to loop over): there is nothing to read.
  std::optional<Error> read_ascii_element(size_t element) {
    const Element& e = header_elements[element];
    const Role role = layout.roles[element];
    if (e.properties.empty()) return std::nullopt;
    for (uint64_t item = 0; item < e.count; ++item) {
      glm::dvec3 p{0.0};
      for (size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Property& prop = e.properties[pi];
        ascii.skip_space();
        if (ascii.at_end()) {
          return ascii_error(e, ErrorCode::kFormat, item, "truncated " + e.name + " data");
        }
        if (prop.is_list) {
          const bool wanted = static_cast<int>(pi) == layout.list_index[element];
          if (auto error = read_ascii_list(e, role, wanted, item)) return error;
        } else if (role == Role::kVertex && is_coordinate(pi)) {
          double d;
          if (!ascii.parse_double(d)) {
            return ascii_error(e, ErrorCode::kFormat, item, "malformed number");
          }
          if (!std::isfinite(d)) {
            return ascii_error(e, ErrorCode::kFormat, item, "non-finite vertex coordinate");
          }
          coordinate(p, pi) = d;
        } else {
          ascii.token();
        }
      }
      if (role == Role::kVertex) mesh.positions[item] = p;
      // Writers put one item per line; values left over mean the data does not follow the
      // header, and reading on would misattribute every later value.
      ascii.skip_blanks();
      if (!ascii.at_end() && *ascii.pos() != '\n') {
        return ascii_error(e, ErrorCode::kFormat, item,
                           "extra values after " + e.name + " " + std::to_string(item) +
                               " (the data does not match the header's properties)");
      }
    }
    return std::nullopt;
  }
};

}  // namespace

Result<Scene> read_ply(std::string_view data, const std::string& file) {
  Result<Header> header = parse_header(data, file);
  if (!header) return header.error();
  Result<Layout> layout = lay_out(*header, data, file);
  if (!layout) return layout.error();

  Reader reader(data, file, *header, *layout);
  for (size_t e = 0; e < header->elements.size(); ++e) {
    if (layout->roles[e] == Role::kFace) {
      reader.mesh.indices.reserve(reader.mesh.indices.size() + header->elements[e].count * 3);
    }
    const std::optional<Error> error = header->encoding == Encoding::kAscii
                                           ? reader.read_ascii_element(e)
                                           : reader.read_binary_element(e);
    if (error) return *error;
  }

  Mesh& mesh = reader.mesh;
  if (mesh.indices.empty()) return no_faces_error(mesh, file);
  const FaceSink& sink = reader.sink;
  Scene scene = single_mesh_scene(std::move(mesh), file);
  if (sink.polygon_count) {
    scene.warnings.push_back(polygon_warning(sink.polygon_count, sink.polygon_triangles));
  }
  if (sink.strip_degenerate) {
    scene.warnings.push_back(std::to_string(sink.strip_degenerate) +
                             " degenerate triangle-strip joins (repeated vertex) skipped");
  }
  return scene;
}

}  // namespace geom::io
