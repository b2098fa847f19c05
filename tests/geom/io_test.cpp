// SPDX-License-Identifier: GPL-3.0-or-later
// Exact tiny cases for every reader and writer: files written to a temporary directory,
// loaded back, and compared with the arrays they must produce.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "geom/io.hpp"

namespace fs = std::filesystem;

namespace {

class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("shadowkit_io_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }

  fs::path dir_;
};

// The tetrahedron every format stores: outward, counter-clockwise faces.
const std::vector<glm::dvec3> kTetPositions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const std::vector<uint32_t> kTetIndices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

void expect_tetrahedron(const geom::Result<geom::Scene>& scene) {
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  ASSERT_EQ(scene->meshes.size(), 1u);
  EXPECT_EQ(scene->meshes[0].positions, kTetPositions);
  EXPECT_EQ(scene->meshes[0].indices, kTetIndices);
  ASSERT_EQ(scene->instances.size(), 1u);
  EXPECT_EQ(scene->instances[0].world_from_object, glm::dmat4(1.0));
  EXPECT_TRUE(scene->lights.empty());
  EXPECT_TRUE(scene->cameras.empty());
}

void expect_error(const geom::Result<geom::Scene>& scene, geom::ErrorCode code,
                  const fs::path& file, const std::string& location_part = "") {
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, code) << scene.error().to_string();
  EXPECT_EQ(scene.error().file, file.string());
  EXPECT_FALSE(scene.error().message.empty());
  EXPECT_EQ(scene.error().to_string().find('\n'), std::string::npos);
  if (!location_part.empty()) {
    EXPECT_NE(scene.error().location.find(location_part), std::string::npos)
        << scene.error().to_string();
  }
}

// --- binary helpers ---------------------------------------------------------------------

template <class T>
void put(std::string& out, T v, bool big_endian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  out.append(b, sizeof(T));
}

std::string stl_binary(const std::vector<glm::dvec3>& p, const std::vector<uint32_t>& idx,
                       const std::string& header) {
  std::string out = header;
  out.resize(80, ' ');
  put(out, static_cast<uint32_t>(idx.size() / 3));
  for (size_t t = 0; t < idx.size(); t += 3) {
    for (int k = 0; k < 3; ++k) put(out, 0.0f);
    for (int v = 0; v < 3; ++v) {
      for (int k = 0; k < 3; ++k) put(out, static_cast<float>(p[idx[t + v]][k]));
    }
    put(out, uint16_t{0});
  }
  return out;
}

std::string base64(const std::string& in) {
  static const char* kTable = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t n = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8) | uint8_t(in[i + 2]);
    for (int k = 3; k >= 0; --k) out += kTable[(n >> (6 * k)) & 63];
  }
  if (i + 1 == in.size()) {
    const uint32_t n = uint8_t(in[i]) << 16;
    out += kTable[(n >> 18) & 63];
    out += kTable[(n >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const uint32_t n = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8);
    out += kTable[(n >> 18) & 63];
    out += kTable[(n >> 12) & 63];
    out += kTable[(n >> 6) & 63];
    out += '=';
  }
  return out;
}

// --- OBJ --------------------------------------------------------------------------------

TEST_F(IoTest, ObjTetrahedron) {
  expect_tetrahedron(geom::load(write("tet.obj",
                                      "# tetrahedron\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                      "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")));
}

TEST_F(IoTest, ObjFormsNegativeIndicesPolygonsAndExtras) {
  // v/vt, v//vn, v/vt/vn and relative indices; w and colour columns; a continuation line;
  // groups, objects and materials that change nothing; CRLF line ends.
  const std::string text =
      "mtllib x.mtl\r\no a\r\ng g1\r\nv 0 0 0 1.0\r\nv 1 0 0 0.5 0.5 0.5\r\nv 0 1 0\r\nv 0 0 "
      "\\\r\n1\r\n"
      "vt 0 0\nvn 0 0 1\nusemtl m\ns off\n"
      "f -4/1 -2/1 -3/1\n"            // relative: 1 3 2
      "f 1//1 2//1 4//1 # comment\n"  // v//vn
      "f 1/1/1 4/1/1 3/1/1\n"
      "f 2/1/ 3/1/ 4/1/\n";  // trailing slashes
  auto scene = geom::load(write("forms.obj", text));
  expect_tetrahedron(scene);

  auto quad = geom::load(write(
      "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\nf 1 2 3 4\nf -5 -4 -1\n"));
  ASSERT_TRUE(quad.ok()) << quad.error().to_string();
  EXPECT_EQ(quad->meshes[0].indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 1, 4}));
  ASSERT_EQ(quad->warnings.size(), 1u);
  EXPECT_NE(quad->warnings[0].find("1 polygons"), std::string::npos);
  EXPECT_EQ(quad->meshes[0].name, "quad");
}

TEST_F(IoTest, ObjKeepsFullDoublePrecision) {
  auto scene =
      geom::load(write("p.obj", "v 0.1 0.30000000000000004 1e-300\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  ASSERT_TRUE(scene.ok());
  EXPECT_EQ(scene->meshes[0].positions[0], glm::dvec3(0.1, 0.30000000000000004, 1e-300));
  // Underflow is a tiny number, not an error; overflow is non-finite and refused.
  auto tiny = geom::load(write("tiny.obj", "v 1e-400 -4.9e-324 +2\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  ASSERT_TRUE(tiny.ok()) << tiny.error().to_string();
  EXPECT_EQ(tiny->meshes[0].positions[0].x, 0.0);
  EXPECT_EQ(tiny->meshes[0].positions[0].y, -4.9e-324);
  EXPECT_EQ(tiny->meshes[0].positions[0].z, 2.0);
}

TEST_F(IoTest, ObjBadInput) {
  expect_error(geom::load(write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n")),
               geom::ErrorCode::kRange, dir_ / "range.obj", "line 5");
  expect_error(geom::load(write("neg.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n")),
               geom::ErrorCode::kRange, dir_ / "neg.obj", "line 3");
  expect_error(geom::load(write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")),
               geom::ErrorCode::kRange, dir_ / "zero.obj", "line 4");
  expect_error(geom::load(write("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n")),
               geom::ErrorCode::kFormat, dir_ / "two.obj", "line 4");
  expect_error(geom::load(write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")),
               geom::ErrorCode::kFormat, dir_ / "nan.obj", "line 2");
  expect_error(geom::load(write("inf.obj", "v 0 0 1e999\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")),
               geom::ErrorCode::kFormat, dir_ / "inf.obj", "line 1");
  expect_error(geom::load(write("short.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")),
               geom::ErrorCode::kFormat, dir_ / "short.obj", "line 1");
  expect_error(geom::load(write("junk.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")),
               geom::ErrorCode::kFormat, dir_ / "junk.obj", "line 4");
  expect_error(geom::load(write("huge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n")),
               geom::ErrorCode::kRange, dir_ / "huge.obj");
  expect_error(geom::load(write("points.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n")),
               geom::ErrorCode::kEmpty, dir_ / "points.obj");
}

// --- PLY --------------------------------------------------------------------------------

// A tetrahedron with odd property types and order, an unknown element with lists before the
// faces, and a face element with an extra list and scalar after vertex_indices.
std::string tet_ply(const std::string& format) {
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  std::string out =
      "ply\nformat " + format +
      " 1.0\ncomment test\nelement vertex 4\nproperty uchar red\nproperty double z\n"
      "property float x\nproperty short s\nproperty double y\n"
      "element junk 2\nproperty list ushort int stuff\nproperty float f\n"
      "element face 4\nproperty list uchar uint vertex_indices\nproperty list int float uv\n"
      "property uchar flag\nend_header\n";
  for (const auto& p : kTetPositions) {
    if (ascii) {
      out += "255 " + std::to_string(p.z) + " " + std::to_string(p.x) + " -7 " +
             std::to_string(p.y) + "\n";
    } else {
      put(out, uint8_t{255}, big);
      put(out, p.z, big);
      put(out, static_cast<float>(p.x), big);
      put(out, int16_t{-7}, big);
      put(out, p.y, big);
    }
  }
  for (int j = 0; j < 2; ++j) {
    if (ascii) {
      out += "3 10 20 30 1.5\n";
    } else {
      put(out, uint16_t{3}, big);
      for (int k = 0; k < 3; ++k) put(out, int32_t{10 * (k + 1)}, big);
      put(out, 1.5f, big);
    }
  }
  for (size_t t = 0; t < kTetIndices.size(); t += 3) {
    if (ascii) {
      out += "3 " + std::to_string(kTetIndices[t]) + " " + std::to_string(kTetIndices[t + 1]) +
             " " + std::to_string(kTetIndices[t + 2]) + " 2 0.5 0.25 1\n";
    } else {
      put(out, uint8_t{3}, big);
      for (int k = 0; k < 3; ++k) put(out, kTetIndices[t + k], big);
      put(out, int32_t{2}, big);
      put(out, 0.5f, big);
      put(out, 0.25f, big);
      put(out, uint8_t{1}, big);
    }
  }
  return out;
}

TEST_F(IoTest, PlyTetrahedronInAllEncodings) {
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    expect_tetrahedron(geom::load(write(std::string(format) + ".ply", tet_ply(format))));
  }
}

TEST_F(IoTest, PlyVertexIndexNameAndPolygons) {
  auto scene = geom::load(write(
      "quad.ply",
      "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nelement face 1\r\nproperty list uchar int vertex_index\r\n"
      "end_header\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n4 0 1 2 3\r\n"));
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  EXPECT_EQ(scene->meshes[0].indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(scene->warnings.size(), 1u);
}

TEST_F(IoTest, PlyTriangleStrips) {
  // Strip 0 1 2 3 4, restart, strip 5 6 7: triangles alternate winding within a strip.
  std::string out =
      "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\nproperty float "
      "y\nproperty float z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n";
  for (int i = 0; i < 8; ++i) {
    put(out, static_cast<float>(i));
    put(out, static_cast<float>(i % 2));
    put(out, 0.0f);
  }
  const std::vector<int32_t> strip = {0, 1, 2, 3, 4, -1, 5, 6, 7};
  put(out, static_cast<int32_t>(strip.size()));
  for (int32_t v : strip) put(out, v);
  auto scene = geom::load(write("strips.ply", out));
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  EXPECT_EQ(scene->meshes[0].indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(scene->meshes[0].vertex_count(), 8u);

  // A join that repeats a vertex (2 2) is not a face: skipped, and said so in the warnings.
  std::string joined = out.substr(0, out.size() - 4 * (strip.size() + 1));
  const std::vector<int32_t> with_join = {0, 1, 2, 2, 3, 4};
  put(joined, static_cast<int32_t>(with_join.size()));
  for (int32_t v : with_join) put(joined, v);
  auto j = geom::load(write("joined.ply", joined));
  ASSERT_TRUE(j.ok()) << j.error().to_string();
  EXPECT_EQ(j->meshes[0].indices,
            (std::vector<uint32_t>{0, 1, 2, 3, 2, 4}));  // 4th is odd: flipped
  ASSERT_EQ(j->warnings.size(), 1u);
  EXPECT_NE(j->warnings[0].find("2 degenerate"), std::string::npos);
}

TEST_F(IoTest, PlyBadInput) {
  const std::string tet = tet_ply("binary_little_endian");
  expect_error(geom::load(write("trunc.ply", tet.substr(0, tet.size() - 5))),
               geom::ErrorCode::kFormat, dir_ / "trunc.ply", "byte");
  expect_error(geom::load(write("noheader.ply", tet.substr(0, 40))), geom::ErrorCode::kFormat,
               dir_ / "noheader.ply");
  // 4 billion vertices claimed by a 200-byte file: refused before any allocation.
  expect_error(
      geom::load(write(
          "liar.ply",
          "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
          "property float y\nproperty float z\nelement face 1\n"
          "property list uchar int vertex_indices\nend_header\n0123456789")),
      geom::ErrorCode::kFormat, dir_ / "liar.ply", "line 3");
  expect_error(
      geom::load(write("liar_ascii.ply",
                       "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\n"
                       "property float y\nproperty float z\nend_header\n0 0 0\n")),
      geom::ErrorCode::kFormat, dir_ / "liar_ascii.ply");
  expect_error(
      geom::load(write(
          "range.ply",
          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
          "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
          "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")),
      geom::ErrorCode::kRange, dir_ / "range.ply", "line 13");
  expect_error(geom::load(write(
                   "points.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n")),
               geom::ErrorCode::kEmpty, dir_ / "points.ply");
  // A list length that runs past the end of a binary file.
  std::string big_list =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) put(big_list, 0.0f);
  put(big_list, uint32_t{0xffffffffu});
  expect_error(geom::load(write("biglist.ply", big_list)), geom::ErrorCode::kFormat,
               dir_ / "biglist.ply", "byte");
}

// --- OFF --------------------------------------------------------------------------------

TEST_F(IoTest, OffTetrahedronWithCommentsAndColours) {
  expect_tetrahedron(
      geom::load(write("tet.off",
                       "OFF\n# comment\n4 4 6\n0 0 0\n1 0 0 # trailing\n0 1 0\n0 0 1\n"
                       "3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 2\n3 1 2 3 0.5 0.5 0.5 1\n")));
  expect_tetrahedron(
      geom::load(write("tetc.off",
                       "COFF 4 4 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n0 0 1 1 1 1 1\n"
                       "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")));
  expect_tetrahedron(geom::load(write(
      "glued.off", "OFF4 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")));
}

TEST_F(IoTest, OffBadInput) {
  expect_error(geom::load(write("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")),
               geom::ErrorCode::kRange, dir_ / "range.off", "line 6");
  expect_error(geom::load(write("trunc.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n")),
               geom::ErrorCode::kFormat, dir_ / "trunc.off");
  expect_error(geom::load(write("liar.off", "OFF\n4000000000 1 0\n0 0 0\n")),
               geom::ErrorCode::kFormat, dir_ / "liar.off");
  expect_error(geom::load(write("two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n")),
               geom::ErrorCode::kFormat, dir_ / "two.off");
  expect_error(geom::load(write("nokey.off", "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")),
               geom::ErrorCode::kFormat, dir_ / "nokey.off");
}

// --- STL --------------------------------------------------------------------------------

std::string stl_ascii(const std::vector<glm::dvec3>& p, const std::vector<uint32_t>& idx) {
  std::string out = "solid tet\n";
  for (size_t t = 0; t < idx.size(); t += 3) {
    out += "  facet normal 0 0 0\n    outer loop\n";
    for (int v = 0; v < 3; ++v) {
      const auto& q = p[idx[t + v]];
      out += "      vertex " + std::to_string(q.x) + " " + std::to_string(q.y) + " " +
             std::to_string(q.z) + "\n";
    }
    out += "    endloop\n  endfacet\n";
  }
  return out + "endsolid tet\n";
}

void expect_stl_tetrahedron(const geom::Result<geom::Scene>& scene) {
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  const auto& m = scene->meshes[0];
  ASSERT_EQ(m.face_count(), 4u);
  ASSERT_EQ(m.vertex_count(), 12u);  // STL stores every triangle's corners apart
  for (size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(m.indices[i], i);
    EXPECT_EQ(m.positions[i], kTetPositions[kTetIndices[i]]);
  }
}

TEST_F(IoTest, StlAsciiAndBinaryDetectedBySize) {
  expect_stl_tetrahedron(geom::load(write("ascii.stl", stl_ascii(kTetPositions, kTetIndices))));
  // A binary file whose header starts with "solid": detection is by size, not prefix.
  expect_stl_tetrahedron(
      geom::load(write("binary.stl", stl_binary(kTetPositions, kTetIndices, "solid tet binary"))));
  // Two solids in one ascii file are one mesh; keywords in upper case are accepted.
  std::string two = stl_ascii(kTetPositions, {0, 2, 1, 0, 1, 3});
  std::string upper = stl_ascii(kTetPositions, {0, 3, 2, 1, 2, 3});
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  expect_stl_tetrahedron(geom::load(write("multi.STL", two + upper)));
}

TEST_F(IoTest, StlBadInput) {
  const std::string bin = stl_binary(kTetPositions, kTetIndices, "binary");
  expect_error(geom::load(write("trunc.stl", bin.substr(0, bin.size() - 10))),
               geom::ErrorCode::kFormat, dir_ / "trunc.stl", "byte 80");
  expect_error(geom::load(write("tiny.stl", bin.substr(0, 50))), geom::ErrorCode::kFormat,
               dir_ / "tiny.stl");
  expect_error(geom::load(write("zero.stl", bin.substr(0, 80) + std::string(4, '\0'))),
               geom::ErrorCode::kEmpty, dir_ / "zero.stl");
  std::string nan_stl = bin;
  const float nan = std::nanf("");
  std::memcpy(nan_stl.data() + 84 + 50 + 16, &nan, 4);
  expect_error(geom::load(write("nan.stl", nan_stl)), geom::ErrorCode::kFormat, dir_ / "nan.stl",
               "triangle 1");
  const std::string ascii = stl_ascii(kTetPositions, kTetIndices);
  expect_error(geom::load(write("trunc_ascii.stl", ascii.substr(0, ascii.size() / 2))),
               geom::ErrorCode::kFormat, dir_ / "trunc_ascii.stl", "line");
  expect_error(geom::load(write("empty_solid.stl", "solid x\nendsolid x\n")),
               geom::ErrorCode::kEmpty, dir_ / "empty_solid.stl");
}

// --- every format -----------------------------------------------------------------------

TEST_F(IoTest, EmptyFilesAndUnknownInputAreErrors) {
  for (const char* name : {"e.obj", "e.ply", "e.off", "e.stl", "e.gltf", "e.glb"}) {
    SCOPED_TRACE(name);
    const auto path = write(name, "");
    auto scene = geom::load(path);
    ASSERT_FALSE(scene.ok());
    EXPECT_EQ(scene.error().file, path.string());
    EXPECT_FALSE(scene.error().message.empty());
  }
  expect_error(geom::load(write("x.xyz", "1 2 3\n")), geom::ErrorCode::kUnsupported,
               dir_ / "x.xyz");
  expect_error(geom::load(dir_ / "missing.obj"), geom::ErrorCode::kIo, dir_ / "missing.obj");
  expect_error(geom::load(dir_), geom::ErrorCode::kUnsupported, dir_);
}

TEST(IoExtension, LowerCaseWithDot) {
  EXPECT_EQ(geom::extension_of("a/b/Model.OBJ"), ".obj");
  EXPECT_EQ(geom::extension_of("x.StL"), ".stl");
  EXPECT_EQ(geom::extension_of("noext"), "");
}

// --- glTF -------------------------------------------------------------------------------

// One triangle, two mesh nodes (TRS, and a mirroring matrix under a translated parent), a
// spot light on a rotated node, a perspective camera, and a LINES primitive that is skipped.
std::string test_gltf() {
  std::string bin;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(bin, v);
  for (uint16_t i : {0, 1, 2}) put(bin, i);
  put(bin, uint16_t{0});  // pad to 4
  return R"({
  "asset": {"version": "2.0"},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {"KHR_lights_punctual": {"lights": [
    {"type": "spot", "color": [1, 0.5, 0.25], "intensity": 3, "range": 20,
     "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.5}, "name": "lamp"}]}},
  "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,)" +
         base64(bin) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                  {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
    {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
  "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1},
                                            {"attributes": {"POSITION": 0}, "mode": 1}]},
             {"primitives": [{"attributes": {"POSITION": 0}}]}],
  "cameras": [{"type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.1, "zfar": 100, "aspectRatio": 1.5}}],
  "nodes": [
    {"name": "a", "mesh": 0, "translation": [1, 2, 3], "rotation": [0, 0, 0.7071067811865476, 0.7071067811865476],
     "scale": [2, 2, 2]},
    {"name": "parent", "translation": [10, 0, 0], "children": [2]},
    {"name": "mirror", "mesh": 1, "matrix": [-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,5,0,1]},
    {"name": "light", "translation": [0, 4, 0], "rotation": [-0.7071067811865476, 0, 0, 0.7071067811865476],
     "extensions": {"KHR_lights_punctual": {"light": 0}}},
    {"name": "cam", "camera": 0, "translation": [0, 0, 10]},
    {"name": "unused", "mesh": 0}],
  "scenes": [{"nodes": [0, 1, 3, 4]}],
  "scene": 0
})";
}

void expect_near(const glm::dvec3& a, const glm::dvec3& b) {
  EXPECT_NEAR(a.x, b.x, 1e-12);
  EXPECT_NEAR(a.y, b.y, 1e-12);
  EXPECT_NEAR(a.z, b.z, 1e-12);
}

TEST_F(IoTest, GltfNodesLightsAndCameras) {
  auto scene = geom::load(write("scene.gltf", test_gltf()));
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  ASSERT_EQ(scene->meshes.size(), 2u);
  EXPECT_EQ(scene->meshes[0].name, "tri");
  EXPECT_EQ(scene->meshes[1].name, "mesh1");
  EXPECT_EQ(scene->meshes[0].indices,
            (std::vector<uint32_t>{0, 1, 2}));  // the LINES primitive is skipped
  EXPECT_EQ(scene->meshes[1].indices, (std::vector<uint32_t>{0, 1, 2}));  // non-indexed
  EXPECT_EQ(scene->meshes[0].positions[1], glm::dvec3(1, 0, 0));          // object space
  bool warned = false;
  for (const auto& w : scene->warnings)
    warned |= w.find("'tri'") != std::string::npos && w.find("LINES") != std::string::npos;
  EXPECT_TRUE(warned);

  // Node "unused" is outside the scene: two instances only.
  ASSERT_EQ(scene->instances.size(), 2u);
  const auto& a = scene->instances[0];
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(a.mesh, 0u);
  // T * R(90 deg about z) * S(2): (1,0,0) -> (0,2,0) + (1,2,3).
  expect_near(glm::dvec3(a.world_from_object * glm::dvec4(1, 0, 0, 1)), {1, 4, 3});
  const auto& m = scene->instances[1];
  EXPECT_EQ(m.name, "mirror");
  EXPECT_EQ(m.mesh, 1u);
  expect_near(glm::dvec3(m.world_from_object * glm::dvec4(1, 0, 0, 1)), {9, 5, 0});
  EXPECT_LT(glm::determinant(m.world_from_object), 0.0);

  ASSERT_EQ(scene->lights.size(), 1u);
  const auto& l = scene->lights[0];
  EXPECT_EQ(l.name, "lamp");
  EXPECT_EQ(l.kind, geom::LightKind::kSpot);
  expect_near(l.position, {0, 4, 0});
  expect_near(l.direction, {0, -1, 0});  // -Z rotated -90 deg about x points down
  expect_near(l.color, {1, 0.5, 0.25});
  EXPECT_EQ(l.intensity, 3);
  EXPECT_EQ(l.range, 20);
  EXPECT_EQ(l.inner_cone, 0.2);
  EXPECT_EQ(l.outer_cone, 0.5);

  ASSERT_EQ(scene->cameras.size(), 1u);
  const auto& c = scene->cameras[0];
  EXPECT_EQ(c.yfov, 0.6);
  EXPECT_EQ(c.znear, 0.1);
  EXPECT_EQ(c.zfar, 100);
  ASSERT_TRUE(c.aspect.has_value());
  EXPECT_EQ(*c.aspect, 1.5);
  expect_near(glm::dvec3(c.world_from_camera * glm::dvec4(0, 0, 0, 1)), {0, 0, 10});
}

TEST_F(IoTest, GltfBadInput) {
  std::string text = test_gltf();
  // An index beyond the three vertices: patch the index buffer through a new data URI.
  std::string bin;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(bin, v);
  for (uint16_t i : {0, 1, 7}) put(bin, i);
  put(bin, uint16_t{0});
  const size_t b = text.find("base64,") + 7;
  const size_t e = text.find('"', b);
  std::string bad = text;
  bad.replace(b, e - b, base64(bin));
  expect_error(geom::load(write("range.gltf", bad)), geom::ErrorCode::kRange, dir_ / "range.gltf",
               "index 2");

  // An accessor that claims more vertices than its buffer view holds.
  std::string over = text;
  over.replace(over.find("\"count\": 3, \"type\": \"VEC3\""), 26,
               "\"count\": 9, \"type\": \"VEC3\"");
  auto r = geom::load(write("over.gltf", over));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, (dir_ / "over.gltf").string());

  expect_error(geom::load(write("junk.gltf", "{ not json")), geom::ErrorCode::kFormat,
               dir_ / "junk.gltf");
  expect_error(geom::load(write("junk.glb", "glTF\x02\x00\x00\x00garbage")),
               geom::ErrorCode::kFormat, dir_ / "junk.glb");
}

// Deterministic mutations (truncations, byte flips, digit changes) of a valid file of every
// format: each load must return a mesh with in-range indices or an Error with a message.
// The sanitizer build turns any out-of-bounds read here into a failure.
TEST_F(IoTest, MutatedFilesNeverCrash) {
  std::vector<std::pair<std::string, std::string>> seeds = {
      {"m.obj",
       "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf -4 -1 -2\nf 2/1 3/1 4/1\n"},
      {"m.ply", tet_ply("ascii")},
      {"mb.ply", tet_ply("binary_little_endian")},
      {"m.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"},
      {"m.stl", stl_ascii(kTetPositions, kTetIndices)},
      {"mb.stl", stl_binary(kTetPositions, kTetIndices, "solid binary")},
      {"m.gltf", test_gltf()},
  };
  uint32_t state = 12345;
  auto next = [&state]() { return state = state * 1664525u + 1013904223u; };
  for (const auto& [name, original] : seeds) {
    SCOPED_TRACE(name);
    for (int it = 0; it < 60; ++it) {
      std::string s = original;
      if (it % 3 == 0) {
        s.resize(next() % s.size());
      } else if (it % 3 == 1) {
        for (int k = 0; k < 3; ++k) s[next() % s.size()] = static_cast<char>(next() >> 24);
      } else {
        for (int k = 0; k < 3; ++k) {
          char& c = s[next() % s.size()];
          c = "0123456789-/ \n#"[next() % 15];
        }
      }
      auto scene = geom::load(write(name, s));
      if (!scene.ok()) {
        EXPECT_FALSE(scene.error().message.empty());
        continue;
      }
      for (const auto& m : scene->meshes) {
        ASSERT_EQ(m.indices.size() % 3, 0u);
        for (uint32_t i : m.indices) ASSERT_LT(i, m.vertex_count());
      }
    }
  }
}

// --- writers ----------------------------------------------------------------------------

geom::Mesh awkward_mesh() {
  geom::Mesh m;
  m.name = "awkward";
  m.positions = {{0.1, 1.0 / 3.0, -2.5e-7}, {1e10, 0, 0.30000000000000004}, {0, 1, 0}, {0, 0, 1}};
  m.indices = kTetIndices;
  return m;
}

TEST_F(IoTest, RoundTripEveryFormat) {
  const geom::Mesh mesh = awkward_mesh();
  for (const char* ext : {".obj", ".ply", ".off"}) {
    SCOPED_TRACE(ext);
    const fs::path p = dir_ / (std::string("out") + ext);
    ASSERT_TRUE(geom::save_mesh(mesh, p).ok());
    auto back = geom::load(p);
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    EXPECT_EQ(back->meshes[0].positions, mesh.positions);  // bit-exact doubles
    EXPECT_EQ(back->meshes[0].indices, mesh.indices);
  }
  for (const char* ext : {".stl", ".glb"}) {
    SCOPED_TRACE(ext);
    const fs::path p = dir_ / (std::string("out") + ext);
    ASSERT_TRUE(geom::save_mesh(mesh, p).ok());
    auto back = geom::load(p);
    ASSERT_TRUE(back.ok()) << back.error().to_string();
    const auto& b = back->meshes[0];
    ASSERT_EQ(b.face_count(), mesh.face_count());
    for (size_t i = 0; i < mesh.indices.size(); ++i) {
      // Both formats store float: compare corner by corner at float precision.
      EXPECT_EQ(glm::vec3(b.positions[b.indices[i]]), glm::vec3(mesh.positions[mesh.indices[i]]));
    }
  }
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "temporary left behind";
  }
}

TEST_F(IoTest, SaveErrorsLeaveNothingBehind) {
  geom::Mesh bad = awkward_mesh();
  bad.indices[4] = 9;
  {
    const auto status = geom::save_mesh(bad, dir_ / "bad.obj");
    ASSERT_FALSE(status.ok());
    EXPECT_EQ(status.error().code, geom::ErrorCode::kInvalidMesh);
    EXPECT_FALSE(fs::exists(dir_ / "bad.obj"));
  }
  const auto missing_dir = geom::save_mesh(awkward_mesh(), dir_ / "no" / "such" / "dir.ply");
  ASSERT_FALSE(missing_dir.ok());
  EXPECT_EQ(missing_dir.error().code, geom::ErrorCode::kIo);
  EXPECT_FALSE(geom::save_mesh(awkward_mesh(), dir_ / "x.xyz").ok());
  EXPECT_FALSE(geom::save_mesh(geom::Mesh{}, dir_ / "empty.obj").ok());
  EXPECT_TRUE(fs::is_empty(dir_));
  // Overwriting replaces the file whole.
  ASSERT_TRUE(geom::save_mesh(awkward_mesh(), dir_ / "keep.off").ok());
  geom::Mesh small = awkward_mesh();
  small.indices.resize(3);
  ASSERT_TRUE(geom::save_mesh(small, dir_ / "keep.off").ok());
  auto back = geom::load(dir_ / "keep.off");
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->meshes[0].face_count(), 1u);
}

}  // namespace
