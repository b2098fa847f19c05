// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzz_support.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include <unistd.h>

namespace fuzz {
namespace {

void expect(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

void check_mesh(const geom::Mesh& mesh, size_t m, const geom::Scene& scene) {
  const std::string where = "mesh " + std::to_string(m) + ": ";
  expect(mesh.indices.size() % 3 == 0, where + "index count not a multiple of 3");
  for (uint32_t i : mesh.indices) {
    expect(i < mesh.positions.size(), where + "index out of range");
  }
  for (const glm::dvec3& p : mesh.positions) {
    expect(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z),
           where + "non-finite position");
  }
  expect(geom::surface_attributes_consistent(mesh), where + "attribute arrays of wrong size");
  for (uint32_t material : mesh.face_materials) {
    expect(material == geom::kNoMaterial || material < scene.materials.size(),
           where + "face material out of range");
  }
}

struct TempFolder {
  std::filesystem::path path;
  TempFolder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "shadowkit-fuzz-XXXXXX");
    if (mkdtemp(pattern.data()) == nullptr) fail("cannot make a temporary folder");
    path = pattern;
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what.c_str());
  std::abort();
}

void check_error(const geom::Error& error) {
  expect(!error.message.empty(), "error without a message");
  expect(error.to_string().find('\n') == std::string::npos,
         "error not on one line: " + error.to_string());
}

void check_scene(const geom::Scene& scene) {
  for (size_t m = 0; m < scene.meshes.size(); ++m) check_mesh(scene.meshes[m], m, scene);
  for (const geom::Instance& instance : scene.instances) {
    expect(instance.mesh < scene.meshes.size(), "instance of a missing mesh");
  }
  for (const geom::Material& material : scene.materials) {
    const geom::TextureRef& t = material.base_color_texture;
    expect(!t.present() || t.image < scene.images.size(), "texture of a missing image");
  }
  for (const geom::Image& image : scene.images) {
    expect(image.rgba.empty() || image.rgba.size() == size_t(image.width) * image.height * 4,
           "decoded image of the wrong size");
  }
}

void check_result(const geom::Result<geom::Scene>& result) {
  if (result) {
    check_scene(*result);
  } else {
    check_error(result.error());
  }
}

std::filesystem::path write_input(const std::string& name, std::string_view bytes) {
  static const TempFolder folder;
  const std::filesystem::path path = folder.path / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) fail("cannot write " + path.string());
  return path;
}

bool is_glb(std::string_view bytes) {
  return bytes.substr(0, 4) == "glTF";
}

}  // namespace fuzz
