// SPDX-License-Identifier: GPL-3.0-or-later
// "Foliage": semi-transparent sheets (glTF alphaMode BLEND) and leaf cut-outs (alphaMode MASK
// with an alpha texture) over a floor, the casters that deep shadow maps are for (Lokovic and
// Veach 2000; the survey's §4). The sheets overlap, so that some floor sees the light through
// two of them; the cut-outs' leaves are ellipses of a generated texture, embedded as PNG.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "geom/io.hpp"
#include "samples/scenes.hpp"
#include "shapes.hpp"

namespace samples {
namespace {

// A unit square sheet in the XZ plane (y = 0, facing +Y), centred at the origin, uvs over
// the whole texture; both faces take `material`.
geom::Mesh make_sheet(const std::string& name, uint32_t material) {
  geom::Mesh m;
  m.name = name;
  m.positions = {{-0.5, 0.0, -0.5}, {0.5, 0.0, -0.5}, {0.5, 0.0, 0.5}, {-0.5, 0.0, 0.5}};
  m.indices = {0, 2, 1, 0, 3, 2};  // counter-clockwise seen from +Y
  const glm::vec2 uv[4] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};
  for (uint32_t i : m.indices) m.uvs.push_back(uv[i]);
  m.face_materials = {material, material};
  return m;
}

// `size` x `size` RGBA leaves: green ellipses, alpha 255 inside and 0 outside, `leaves` per
// side of the texture, each turned a little differently.
geom::Image make_leaf_texture(int size, int leaves) {
  geom::Image image{.name = "leaves", .mime_type = "image/png", .width = size, .height = size};
  image.rgba.assign(static_cast<size_t>(size) * size * 4, 0);
  const double cell = 1.0 / leaves;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = (x + 0.5) / size, v = (y + 0.5) / size;
      const int cx = static_cast<int>(u / cell), cy = static_cast<int>(v / cell);
      const double angle = 0.5 + 0.9 * ((cx * 7 + cy * 3) % 5);
      const double du = (u - (cx + 0.5) * cell) / cell, dv = (v - (cy + 0.5) * cell) / cell;
      const double a = du * std::cos(angle) + dv * std::sin(angle);
      const double b = -du * std::sin(angle) + dv * std::cos(angle);
      const bool inside = (a * a) / (0.46 * 0.46) + (b * b) / (0.22 * 0.22) <= 1.0;
      uint8_t* px = &image.rgba[4 * (static_cast<size_t>(y) * size + x)];
      px[0] = inside ? 70 : 215, px[1] = inside ? 150 : 225, px[2] = inside ? 60 : 200;
      px[3] = inside ? 255 : 0;
    }
  }
  image.encoded = geom::encode_png(size, size, 4, image.rgba.data());
  return image;
}

}  // namespace

geom::Scene make_foliage(const FoliageParams& params) {
  geom::Scene scene;
  add_floor(scene, 6.0, 6.0);
  // The sheets: BLEND with their factor's alpha alone.
  const glm::dvec3 kSheetColour[] = {{0.85, 0.35, 0.30}, {0.30, 0.55, 0.85}, {0.90, 0.80, 0.30}};
  for (size_t i = 0; i < params.sheet_alphas.size(); ++i) {
    geom::Material m{.name = "sheet_" + std::to_string(i),
                     .base_color_factor = glm::dvec4(kSheetColour[i % 3], params.sheet_alphas[i]),
                     .metallic_factor = 0.0,
                     .alpha_mode = geom::AlphaMode::kBlend,
                     .double_sided = true};
    scene.materials.push_back(m);
  }
  scene.images.push_back(make_leaf_texture(params.texture_size, params.leaves_per_side));
  scene.materials.push_back({.name = "leaves",
                             .base_color_texture = {.image = 0},
                             .metallic_factor = 0.0,
                             .alpha_mode = geom::AlphaMode::kMask,
                             .alpha_cutoff = 0.5,
                             .double_sided = true});
  const uint32_t leaves = static_cast<uint32_t>(scene.materials.size() - 1);

  // Sheets at different heights and tilts, overlapping pairwise seen from above.
  const struct {
    glm::dvec3 centre, size;
    double tilt;
  } kSheets[] = {{{-1.2, 1.6, -0.6}, {2.6, 1.0, 2.0}, 0.25},
                 {{0.4, 2.4, 0.2}, {2.2, 1.0, 2.4}, -0.2},
                 {{1.6, 1.2, -1.4}, {1.8, 1.0, 1.6}, 0.35}};
  for (size_t i = 0; i < params.sheet_alphas.size() && i < std::size(kSheets); ++i) {
    const std::string name = "sheet_" + std::to_string(i);
    const uint32_t mesh = add_mesh(scene, make_sheet(name, static_cast<uint32_t>(i)));
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), kSheets[i].centre);
    m = glm::rotate(m, kSheets[i].tilt, glm::dvec3(1.0, 0.0, 0.3));
    add_instance(scene, mesh, name, glm::scale(m, kSheets[i].size));
  }
  // Two cut-out panels of leaves, one above a sheet, one over bare floor.
  const uint32_t panel = add_mesh(scene, make_sheet("leaves", leaves));
  const glm::dvec3 kPanels[] = {{-0.6, 3.2, 1.4}, {2.2, 2.0, 1.8}};
  for (size_t i = 0; i < std::size(kPanels); ++i) {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), kPanels[i]);
    m = glm::rotate(m, 0.3 - 0.5 * static_cast<double>(i), glm::dvec3(0.2, 0.0, 1.0));
    add_instance(scene, panel, "leaves_" + std::to_string(i),
                 glm::scale(m, glm::dvec3(2.0, 1.0, 2.0)));
  }

  scene.lights.push_back(
      make_light(params.light, glm::dvec3(1.5, 8.0, 2.5), glm::dvec3(0.3, 0.0, 0.0), 0.45));
  scene.cameras.push_back(
      make_camera("overview", glm::dvec3(-5.0, 6.0, 6.5), glm::dvec3(0.3, 0.8, 0.0)));
  scene.cameras.push_back(
      make_camera("close", glm::dvec3(-1.5, 3.8, 3.8), glm::dvec3(0.3, 0.0, 0.3)));
  return scene;
}

}  // namespace samples
