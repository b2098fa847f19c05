// SPDX-License-Identifier: GPL-3.0-or-later
// OBJ, PLY (binary little endian), OFF and STL (binary) writers. Text formats print each
// coordinate as the shortest decimal that parses back to the same double (std::to_chars),
// which is exact like %.17g and shorter.
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>

#include <glm/geometric.hpp>

#include "io/io_internal.hpp"

namespace geom::io {
namespace {

void append_double(std::string& out, double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, end);
}

void append_uint(std::string& out, uint64_t v) {
  char buf[24];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, end);
}

// "x y z" then a newline.
void append_position(std::string& out, const glm::dvec3& p) {
  append_double(out, p.x);
  out += ' ';
  append_double(out, p.y);
  out += ' ';
  append_double(out, p.z);
  out += '\n';
}

template <class T>
void append_le(std::string& out, T v) {
  static_assert(std::endian::native == std::endian::little, "writers assume a little-endian host");
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

}  // namespace

std::string write_obj(const Mesh& mesh) {
  std::string out;
  out.reserve(mesh.positions.size() * 64 + mesh.indices.size() * 8 + 64);
  out += "# shadowkit\n";
  if (!mesh.name.empty()) out += "o " + mesh.name + "\n";
  for (const auto& p : mesh.positions) {
    out += "v ";
    append_position(out, p);
  }
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    out += "f ";
    append_uint(out, mesh.indices[t] + uint64_t{1});
    out += ' ';
    append_uint(out, mesh.indices[t + 1] + uint64_t{1});
    out += ' ';
    append_uint(out, mesh.indices[t + 2] + uint64_t{1});
    out += '\n';
  }
  return out;
}

std::string write_off(const Mesh& mesh) {
  std::string out;
  out.reserve(mesh.positions.size() * 64 + mesh.indices.size() * 8 + 64);
  out += "OFF\n";
  append_uint(out, mesh.positions.size());
  out += ' ';
  append_uint(out, mesh.face_count());
  out += " 0\n";
  for (const auto& p : mesh.positions) append_position(out, p);
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    out += "3 ";
    append_uint(out, mesh.indices[t]);
    out += ' ';
    append_uint(out, mesh.indices[t + 1]);
    out += ' ';
    append_uint(out, mesh.indices[t + 2]);
    out += '\n';
  }
  return out;
}

std::string write_ply(const Mesh& mesh) {
  std::string out;
  out += "ply\nformat binary_little_endian 1.0\ncomment shadowkit\nelement vertex ";
  append_uint(out, mesh.positions.size());
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_uint(out, mesh.face_count());
  out += "\nproperty list uchar uint vertex_indices\nend_header\n";
  const size_t header = out.size();
  out.resize(header + mesh.positions.size() * 24 + mesh.face_count() * 13);
  char* p = out.data() + header;
  for (const auto& v : mesh.positions) {
    std::memcpy(p, &v.x, 8);
    std::memcpy(p + 8, &v.y, 8);
    std::memcpy(p + 16, &v.z, 8);
    p += 24;
  }
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    *p = 3;
    std::memcpy(p + 1, &mesh.indices[t], 12);
    p += 13;
  }
  return out;
}

std::string write_stl(const Mesh& mesh) {
  std::string out(80, ' ');
  const std::string title = "binary STL written by shadowkit";
  out.replace(0, title.size(), title);
  append_le(out, static_cast<uint32_t>(mesh.face_count()));
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::dvec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                     c = mesh.positions[mesh.indices[t + 2]];
    glm::dvec3 n = glm::cross(b - a, c - a);
    const double len = glm::length(n);
    n = len > 0 ? n / len : glm::dvec3(0.0);
    for (const glm::dvec3& v : {n, a, b, c}) {
      append_le(out, static_cast<float>(v.x));
      append_le(out, static_cast<float>(v.y));
      append_le(out, static_cast<float>(v.z));
    }
    append_le(out, uint16_t{0});
  }
  return out;
}

}  // namespace geom::io

namespace geom {

bool stores_float_positions(const std::filesystem::path& path) {
  const std::string ext = extension_of(path);
  return ext == ".stl" || ext == ".glb" || ext == ".gltf";
}

}  // namespace geom
