// SPDX-License-Identifier: GPL-3.0-or-later
#include "gpu_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <optional>
#include <string>

#include <glm/geometric.hpp>

#include "geom/closed_parts.hpp"
#include "geom/convexity.hpp"
#include "geom/union_find.hpp"
#include "geom/validate.hpp"
#include "geom/weld.hpp"

namespace shadow {
namespace {

// A soft palette so that neighbouring instances are told apart in the image.
glm::vec3 albedo_for(size_t index) {
  static const glm::vec3 kPalette[] = {{0.80f, 0.78f, 0.74f}, {0.85f, 0.45f, 0.35f},
                                       {0.40f, 0.65f, 0.85f}, {0.55f, 0.80f, 0.45f},
                                       {0.90f, 0.75f, 0.35f}, {0.70f, 0.55f, 0.85f}};
  return kPalette[index % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

// Whether every vertex of a closed piece lies behind or within rounding on every face's plane:
// then its light-facing side is crossed once by a ray, as a convex piece's. geom::is_convex
// compares exactly, and the sample scenes' frusta and spheres, placed in the world in float
// positions, fail it by rounding (a robot: 3 of its 8 pieces convex). The tolerance is some
// float ULPs of the coordinates. Small pieces only: the test is quadratic.
constexpr size_t kNearlyConvexFaces = 512;
bool nearly_convex(const geom::Mesh& piece) {
  if (piece.face_count() > kNearlyConvexFaces) return false;
  double extent = 0.0;
  for (const glm::dvec3& p : piece.positions) {
    extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  }
  const double tolerance = 1e-6 * extent;
  for (size_t f = 0; f < piece.face_count(); ++f) {
    const glm::dvec3& a = piece.positions[piece.indices[3 * f]];
    const glm::dvec3 n = glm::cross(piece.positions[piece.indices[3 * f + 1]] - a,
                                    piece.positions[piece.indices[3 * f + 2]] - a);
    const double length = glm::length(n);
    if (!(length > 0.0)) return false;
    for (const glm::dvec3& p : piece.positions) {
      if (glm::dot(n, p - a) / length > tolerance) return false;
    }
  }
  return true;
}

// The edge-connected pieces of a closed blocker (union-find over faces through edges), each
// with its bounding box and whether it is convex on its own.
std::vector<GpuScene::Blocker::Piece> pieces_of(const geom::Mesh& mesh,
                                                const geom::EdgeAdjacency& adjacency) {
  const size_t faces = mesh.face_count();
  geom::UnionFind joined(faces);
  for (const geom::Edge& e : adjacency.edges) {
    if (e.face1 != geom::kNoFace) joined.unite(e.face0, e.face1);
  }
  std::vector<GpuScene::Blocker::Piece> pieces;
  std::vector<uint32_t> piece_of(faces, geom::kNoFace);
  for (uint32_t f = 0; f < faces; ++f) {
    uint32_t& piece = piece_of[joined.find(f)];
    if (piece == geom::kNoFace) {
      piece = static_cast<uint32_t>(pieces.size());
      pieces.emplace_back();
    }
    pieces[piece].faces.push_back(f);
  }
  for (GpuScene::Blocker::Piece& piece : pieces) {
    const geom::Mesh part = geom::submesh(mesh, piece.faces);
    piece.box = geom::compute_bounds(part);
    const geom::Result<geom::EdgeAdjacency> part_adjacency = geom::build_edge_adjacency(part);
    piece.convex =
        part_adjacency.ok() && (geom::is_convex(part, *part_adjacency) || nearly_convex(part));
  }
  return pieces;
}

}  // namespace

gl::VertexArray make_position_vao(const gl::Buffer& buffer, const gl::Buffer* indices) {
  gl::VertexArray vao = gl::VertexArray::create();
  glVertexArrayVertexBuffer(vao.id(), 0, buffer.id(), 0, sizeof(float) * 4);
  glEnableVertexArrayAttrib(vao.id(), kAttribPosition);
  glVertexArrayAttribFormat(vao.id(), kAttribPosition, 4, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao.id(), kAttribPosition, 0);
  if (indices != nullptr) glVertexArrayElementBuffer(vao.id(), indices->id());
  return vao;
}

namespace {

// The texture slot of a material (its index + 1), or 0 when it has no decoded base colour
// texture: then its factor alone is its colour.
uint32_t texture_slot(const geom::Scene& scene, uint32_t material) {
  if (material >= scene.materials.size()) return 0;
  const uint32_t image = scene.materials[material].base_color_texture.image;
  return image < scene.images.size() && !scene.images[image].rgba.empty() ? material + 1 : 0;
}

// Appends a world mesh's triangles as G-buffer vertices: flat geometric normals, and the
// material's colour, texture coordinates and vertex normals where the mesh has them (a face
// without a material takes `palette`).
void append_scene_vertices(const geom::Scene& scene, const geom::Mesh& world,
                           const glm::vec3& palette, std::vector<SceneVertex>& vertices,
                           geom::Bounds& bounds) {
  const bool attributes = geom::surface_attributes_consistent(world);
  for (size_t t = 0; t < world.face_count(); ++t) {
    const glm::dvec3& a = world.positions[world.indices[3 * t]];
    const glm::dvec3& b = world.positions[world.indices[3 * t + 1]];
    const glm::dvec3& c = world.positions[world.indices[3 * t + 2]];
    glm::dvec3 n = glm::cross(b - a, c - a);
    const double length = glm::length(n);
    n = length > 0.0 ? n / length : glm::dvec3(0.0);
    const uint32_t material = attributes ? world.material_of(t) : geom::kNoMaterial;
    const glm::vec3 albedo = material < scene.materials.size()
                                 ? glm::vec3(scene.materials[material].base_color_factor)
                                 : palette;
    const uint32_t texture = texture_slot(scene, material);
    for (size_t k = 0; k < 3; ++k) {
      const glm::dvec3& p = world.positions[world.indices[3 * t + k]];
      const glm::vec3 shading =
          attributes && world.has_normals() ? world.normals[3 * t + k] : glm::vec3(0.0f);
      const glm::vec2 uv = attributes && world.has_uvs() ? world.uvs[3 * t + k] : glm::vec2(0.0f);
      bounds.extend(p);
      vertices.push_back(
          {{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), 1.0f},
           {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)},
           {albedo.r, albedo.g, albedo.b},
           {shading.x, shading.y, shading.z},
           {uv.x, uv.y},
           texture});
    }
  }
}

// glTF sampler values are GL enums; anything else is the glTF default.
GLint wrap_mode(int value) {
  return value == GL_CLAMP_TO_EDGE || value == GL_MIRRORED_REPEAT ? value : GL_REPEAT;
}

gl::Texture make_base_color_texture(const geom::Image& image, const geom::Sampler& sampler) {
  gl::Texture texture = gl::Texture::create(GL_TEXTURE_2D);
  const GLuint id = texture.id();
  const int levels =
      1 + static_cast<int>(std::floor(std::log2(std::max(image.width, image.height))));
  // sRGB storage: sampling returns linear colour, as glTF's base colour texture means.
  glTextureStorage2D(id, levels, GL_SRGB8_ALPHA8, image.width, image.height);
  glTextureSubImage2D(id, 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE,
                      image.rgba.data());
  glGenerateTextureMipmap(id);
  const int min = sampler.min_filter;
  const bool known_min = min == GL_NEAREST || min == GL_LINEAR ||
                         (min >= GL_NEAREST_MIPMAP_NEAREST && min <= GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, known_min ? min : GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(id, GL_TEXTURE_MAG_FILTER,
                      sampler.mag_filter == GL_NEAREST ? GL_NEAREST : GL_LINEAR);
  glTextureParameteri(id, GL_TEXTURE_WRAP_S, wrap_mode(sampler.wrap_s));
  glTextureParameteri(id, GL_TEXTURE_WRAP_T, wrap_mode(sampler.wrap_t));
  return texture;
}

// Appends a caster's triangles (its welded world mesh, the floats the G-buffer drew).
void append_caster_positions(const geom::Mesh& mesh, std::vector<glm::vec4>& out,
                             geom::Bounds& bounds) {
  for (uint32_t index : mesh.indices) {
    const glm::dvec3& p = mesh.positions[index];
    bounds.extend(p);
    out.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z),
                     1.0f);
  }
}

}  // namespace

namespace {

// The casters' triangles for the light's depth maps: closed blockers first, then soups.
struct CasterTriangles {
  std::vector<glm::vec4> closed, soup;
};

// What validation said of one mesh, once per mesh (an affine placement keeps every property
// it checks; world_mesh corrects the winding of mirrored instances).
struct Verdict {
  bool valid = false;
  bool self_intersection_free = false;  // checked, and none found
  std::string why;                      // geom::shadow_meaning, when not valid
};

Verdict verdict_of(const geom::Mesh& mesh) {
  const geom::ValidationReport report = geom::validate(mesh);
  return {.valid = report.valid_blocker,
          .self_intersection_free = report.self_intersecting_pair_count.value_or(1) == 0,
          .why = report.valid_blocker ? std::string() : geom::shadow_meaning(report)};
}

Verdict verdict_from(const geom::MeshVerdict& known) {
  return {.valid = known.blocker,
          .self_intersection_free = known.blocker || known.self_intersection_free,
          .why = known.reason};
}

void add_to_blocker_scene(GpuScene& out, const std::string& name, const geom::Mesh& mesh) {
  out.blocker_scene.meshes.push_back(mesh);
  out.blocker_scene.instances.push_back(
      {name, static_cast<uint32_t>(out.blocker_scene.meshes.size() - 1), glm::dmat4(1.0)});
}

// A closed, outward caster whose edge adjacency built: the silhouette path.
void add_closed_caster(GpuScene& out, const std::string& name, geom::Mesh mesh,
                       geom::EdgeAdjacency adjacency, CasterTriangles& triangles) {
  append_caster_positions(mesh, triangles.closed, out.blocker_bounds);
  add_to_blocker_scene(out, name, mesh);
  std::vector<GpuScene::Blocker::Piece> pieces = pieces_of(mesh, adjacency);
  out.blockers.push_back({name, std::move(mesh), std::move(adjacency), std::move(pieces)});
}

void add_soup_caster(GpuScene& out, const std::string& name, geom::Mesh mesh,
                     CasterTriangles& triangles) {
  if (mesh.face_count() == 0) return;
  append_caster_positions(mesh, triangles.soup, out.blocker_bounds);
  add_to_blocker_scene(out, name, mesh);
  geom::SoupEdges edges = geom::build_soup_edges(mesh);
  out.soups.push_back({name, std::move(mesh), std::move(edges)});
}

// A mesh that is not a valid blocker: its closed parts (when `split`) take the silhouette
// path, the rest casts as a soup.
CasterPath add_general_caster(GpuScene& out, const std::string& name, const geom::Mesh& welded,
                              const Verdict& verdict, bool split, CasterTriangles& triangles) {
  CasterPath path{.name = name, .why = verdict.why};
  // A part may intersect itself only where the whole mesh was not checked clean: such a
  // part's silhouette counts could cancel, a soup's cannot.
  auto keep = [&verdict](const geom::Mesh& part) {
    return verdict.self_intersection_free ||
           geom::validate(part).self_intersecting_pair_count.value_or(1) == 0;
  };
  geom::ClosedParts parts =
      split ? geom::split_closed_parts(welded, keep) : geom::ClosedParts{.rest = welded};
  for (geom::Mesh& part : parts.closed) {
    geom::Result<geom::EdgeAdjacency> adjacency = geom::build_edge_adjacency(part);
    if (!adjacency) {  // not expected of a closed part; its faces still cast
      append_mesh(parts.rest, part);
      continue;
    }
    path.silhouette_faces += part.face_count();
    add_closed_caster(out, name, std::move(part), std::move(adjacency.value()), triangles);
  }
  path.soup_faces = parts.rest.face_count();
  path.path = path.soup_faces == 0 ? "silhouette" : (path.silhouette_faces == 0 ? "soup" : "mixed");
  add_soup_caster(out, name, std::move(parts.rest), triangles);
  return path;
}

}  // namespace

geom::Result<GpuScene> GpuScene::create(const geom::Scene& scene, Casters casters,
                                        std::span<const geom::MeshVerdict> known) {
  GpuScene out;
  std::vector<SceneVertex> vertices;
  CasterTriangles triangles;
  std::vector<std::optional<Verdict>> verdicts(scene.meshes.size());
  std::vector<uint8_t> warned(scene.meshes.size(), 0);
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const geom::Instance& instance = scene.instances[i];
    if (instance.mesh >= scene.meshes.size()) continue;
    geom::Mesh world = geom::world_mesh(scene, instance);
    if (world.face_count() == 0) continue;
    append_scene_vertices(scene, world, albedo_for(i), vertices, out.bounds);
    if (!verdicts[instance.mesh]) {
      verdicts[instance.mesh] =
          casters == Casters::kSoup      ? Verdict{.why = "every caster as a soup (--casters soup)"}
          : instance.mesh < known.size() ? verdict_from(known[instance.mesh])
                                         : verdict_of(scene.meshes[instance.mesh]);
    }
    Verdict verdict = *verdicts[instance.mesh];
    geom::WeldResult welded = geom::weld(world);
    if (verdict.valid) {
      geom::Result<geom::EdgeAdjacency> adjacency = geom::build_edge_adjacency(welded.mesh);
      if (adjacency) {
        out.caster_paths.push_back({.name = world.name,
                                    .path = "silhouette",
                                    .silhouette_faces = welded.mesh.face_count()});
        add_closed_caster(out, world.name, std::move(welded.mesh), std::move(adjacency.value()),
                          triangles);
        continue;
      }
      verdict = {.why = adjacency.error().to_string()};
    }
    if (casters == Casters::kValid) {
      if (!warned[instance.mesh]) {
        const std::string& mesh_name = scene.meshes[instance.mesh].name;
        out.warnings.push_back("mesh '" + (mesh_name.empty() ? world.name : mesh_name) +
                               "' is drawn as a receiver only (--casters valid): " + verdict.why);
        warned[instance.mesh] = 1;
      }
      out.caster_paths.push_back({.name = world.name, .path = "none", .why = verdict.why});
    } else {
      out.caster_paths.push_back(add_general_caster(out, world.name, welded.mesh, verdict,
                                                    casters != Casters::kSoup, triangles));
    }
    out.receiver_meshes.push_back(std::move(world));
  }
  if (vertices.empty()) {
    return geom::Error{.code = geom::ErrorCode::kEmpty, .message = "the scene has no triangles"};
  }
  out.triangle_count = vertices.size() / 3;
  out.upload_textures(scene, vertices);
  out.vertices_ = gl::make_buffer(vertices.data(), vertices.size() * sizeof(SceneVertex));
  out.vertex_count_ = static_cast<GLsizei>(vertices.size());
  out.vao_ = gl::VertexArray::create();
  const GLuint vao = out.vao_.id();
  glVertexArrayVertexBuffer(vao, 0, out.vertices_.id(), 0, sizeof(SceneVertex));
  const GLuint attribs[] = {kAttribPosition, kAttribNormal, kAttribAlbedo, kAttribShadingNormal,
                            kAttribUv};
  const GLint sizes[] = {4, 3, 3, 3, 2};
  const GLuint offsets[] = {offsetof(SceneVertex, position), offsetof(SceneVertex, normal),
                            offsetof(SceneVertex, albedo), offsetof(SceneVertex, shading_normal),
                            offsetof(SceneVertex, uv)};
  for (int k = 0; k < 5; ++k) {
    glEnableVertexArrayAttrib(vao, attribs[k]);
    glVertexArrayAttribFormat(vao, attribs[k], sizes[k], GL_FLOAT, GL_FALSE, offsets[k]);
    glVertexArrayAttribBinding(vao, attribs[k], 0);
  }
  out.closed_vertex_count_ = static_cast<GLsizei>(triangles.closed.size());
  out.soup_vertex_count_ = static_cast<GLsizei>(triangles.soup.size());
  std::vector<glm::vec4>& all = triangles.closed;
  all.insert(all.end(), triangles.soup.begin(), triangles.soup.end());
  out.blocker_vertices_ = gl::make_buffer(all.data(), all.size() * sizeof(glm::vec4));
  out.blocker_vao_ = make_position_vao(out.blocker_vertices_, nullptr);
  return out;
}

void GpuScene::upload_textures(const geom::Scene& scene, std::vector<SceneVertex>& vertices) {
  const uint8_t white[4] = {255, 255, 255, 255};
  textures_.clear();
  textures_.push_back(
      make_base_color_texture({.width = 1, .height = 1, .rgba = {white, white + 4}}, {}));
  // Materials that share an image and a sampler share one texture.
  std::vector<size_t> texture_of_slot(scene.materials.size() + 1, 0);
  std::vector<std::pair<uint32_t, geom::Sampler>> uploaded;
  std::vector<uint8_t> used(texture_of_slot.size(), 0);
  for (const SceneVertex& v : vertices) used[v.texture] = 1;
  for (size_t slot = 1; slot < texture_of_slot.size(); ++slot) {
    if (!used[slot]) continue;
    const geom::TextureRef& ref = scene.materials[slot - 1].base_color_texture;
    const std::pair<uint32_t, geom::Sampler> key{ref.image, ref.sampler};
    const size_t found = std::find(uploaded.begin(), uploaded.end(), key) - uploaded.begin();
    if (found == uploaded.size()) {
      uploaded.push_back(key);
      textures_.push_back(make_base_color_texture(scene.images[ref.image], ref.sampler));
    }
    texture_of_slot[slot] = found + 1;
  }
  for (SceneVertex& v : vertices) v.texture = static_cast<uint32_t>(texture_of_slot[v.texture]);
  draws_.clear();
  if (textures_.size() > 1) {
    // Whole triangles move together: a triangle's corners share their texture.
    std::vector<std::array<SceneVertex, 3>> triangles(vertices.size() / 3);
    std::memcpy(triangles.data(), vertices.data(), vertices.size() * sizeof(SceneVertex));
    std::stable_sort(triangles.begin(), triangles.end(),
                     [](const auto& a, const auto& b) { return a[0].texture < b[0].texture; });
    std::memcpy(vertices.data(), triangles.data(), vertices.size() * sizeof(SceneVertex));
  }
  for (size_t i = 0; i < vertices.size(); i += 3) {
    if (draws_.empty() || draws_.back().texture != vertices[i].texture) {
      draws_.push_back({static_cast<GLint>(i), 0, vertices[i].texture});
    }
    draws_.back().count += 3;
  }
}

void GpuScene::draw_all() const {
  glBindVertexArray(vao_.id());
  for (const Draw& draw : draws_) {
    glBindTextureUnit(0, textures_[draw.texture].id());
    glDrawArrays(GL_TRIANGLES, draw.first, draw.count);
  }
}

void GpuScene::draw_casters() const {
  if (closed_vertex_count_ + soup_vertex_count_ == 0) return;
  glBindVertexArray(blocker_vao_.id());
  glDrawArrays(GL_TRIANGLES, 0, closed_vertex_count_ + soup_vertex_count_);
}

void GpuScene::draw_closed_casters() const {
  if (closed_vertex_count_ == 0) return;
  glBindVertexArray(blocker_vao_.id());
  glDrawArrays(GL_TRIANGLES, 0, closed_vertex_count_);
}

void GpuScene::draw_soup_casters() const {
  if (soup_vertex_count_ == 0) return;
  glBindVertexArray(blocker_vao_.id());
  glDrawArrays(GL_TRIANGLES, closed_vertex_count_, soup_vertex_count_);
}

}  // namespace shadow
