// SPDX-License-Identifier: GPL-3.0-or-later
#include "gpu_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <numeric>
#include <optional>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include "geom/closed_parts.hpp"
#include "geom/hierarchy.hpp"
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

// A closed mesh's pieces as the renderer holds them: world-space boxes, the prepared
// convexity.
std::vector<GpuScene::Blocker::Piece> world_pieces(const geom::Mesh& mesh,
                                                   const geom::Pieces& pieces) {
  std::vector<GpuScene::Blocker::Piece> out(pieces.faces.size());
  for (size_t p = 0; p < out.size(); ++p) {
    const std::span<const uint32_t> faces = pieces.faces[p];
    out[p].faces.assign(faces.begin(), faces.end());
    out[p].convex = pieces.convex[p] != 0;
    for (uint32_t f : faces) {
      for (int k = 0; k < 3; ++k) out[p].box.extend(mesh.positions[mesh.indices[3 * f + k]]);
    }
  }
  return out;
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

// An open surface's triangles per draw group: enough that each draw costs little, few enough
// that GpuScene::draw_all can order a large surface's parts nearest first. (A valid blocker is
// one group: its back faces at the eye's silhouette are found within one draw.)
constexpr size_t kOpenGroupTriangles = 4096;

// Appends a world mesh's triangles as G-buffer vertices: flat geometric normals, and the
// material's colour, texture coordinates and vertex normals where the mesh has them (a face
// without a material takes `palette`). Its draw groups start at `group`; returns the next.
uint32_t append_scene_vertices(const geom::Scene& scene, const geom::Mesh& world,
                               const glm::vec3& palette, uint32_t closed_box, uint32_t group,
                               std::vector<SceneVertex>& vertices, geom::Bounds& bounds) {
  const bool attributes = geom::surface_attributes_consistent(world);
  const size_t per_group = closed_box != 0 ? world.face_count() + 1 : kOpenGroupTriangles;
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
    glm::vec2 cutout(1.0f, -1.0f);
    if (material < scene.materials.size() &&
        scene.materials[material].alpha_mode == geom::AlphaMode::kMask) {
      cutout = glm::vec2(scene.materials[material].base_color_factor.a,
                         scene.materials[material].alpha_cutoff);
    }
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
           {cutout.x, cutout.y},
           texture,
           closed_box,
           group + static_cast<uint32_t>(t / per_group)});
    }
  }
  return group + static_cast<uint32_t>((world.face_count() + per_group - 1) / per_group);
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

void add_to_blocker_scene(GpuScene& out, const std::string& name, const geom::Mesh& mesh) {
  out.blocker_scene.meshes.push_back(mesh);
  out.blocker_scene.instances.push_back(
      {name, static_cast<uint32_t>(out.blocker_scene.meshes.size() - 1), glm::dmat4(1.0)});
}

// A closed, outward caster with its edge adjacency: the silhouette path.
void add_closed_caster(GpuScene& out, GpuScene::Blocker blocker, CasterTriangles& triangles) {
  append_caster_positions(blocker.mesh, triangles.closed, out.blocker_bounds);
  add_to_blocker_scene(out, blocker.name, blocker.mesh);
  out.blockers.push_back(std::move(blocker));
}

void add_soup_caster(GpuScene& out, const std::string& name, geom::Mesh mesh,
                     CasterTriangles& triangles) {
  if (mesh.face_count() == 0) return;
  append_caster_positions(mesh, triangles.soup, out.blocker_bounds);
  add_to_blocker_scene(out, name, mesh);
  geom::SoupEdges edges = geom::build_soup_edges(mesh);
  out.soups.push_back({name, std::move(mesh), std::move(edges)});
}

// A valid blocker placed in the world: the prepared adjacency (turned with a mirroring
// instance, as world_mesh turns the faces), pieces and k-d split. `world` is the prepared
// welded mesh placed, so its vertices are shared by index as the adjacency's.
GpuScene::Blocker placed_blocker(const geom::PreparedMesh& pm, bool mirrored, geom::Mesh world) {
  GpuScene::Blocker blocker{.name = world.name};
  blocker.adjacency = mirrored ? geom::with_reversed_winding(pm.adjacency) : pm.adjacency;
  blocker.pieces = world_pieces(world, pm.pieces);
  blocker.split = pm.split;
  geom::refit_bounds(*blocker.split, world);
  blocker.mesh = std::move(world);
  return blocker;
}

// The blocker's shadow proxy placed where `instance` places the blocker: it casts in the
// blocker's place (k-d split on demand), and the blocker's own surface only receives.
GpuScene::Blocker placed_proxy(const geom::ShadowProxy& proxy, const geom::Instance& instance,
                               bool mirrored, const std::string& name) {
  GpuScene::Blocker blocker{.name = name,
                            .mesh = geom::placed(proxy.mesh, instance.world_from_object)};
  blocker.mesh.name = name;
  blocker.adjacency = mirrored ? geom::with_reversed_winding(proxy.adjacency) : proxy.adjacency;
  blocker.pieces = world_pieces(blocker.mesh, proxy.pieces);
  return blocker;
}

void add_blocker(GpuScene& out, const geom::PreparedMesh& pm, const geom::Instance& instance,
                 geom::Mesh world, CasterTriangles& triangles) {
  const bool mirrored = glm::determinant(glm::dmat3(instance.world_from_object)) < 0.0;
  CasterPath path{.name = world.name, .path = "silhouette"};
  if (pm.proxy) {
    path.silhouette_faces = pm.proxy->mesh.face_count();
    path.why = "cast by its shadow proxy (" + std::to_string(pm.proxy->mesh.face_count()) + " of " +
               std::to_string(world.face_count()) + " faces)";
    add_closed_caster(out, placed_proxy(*pm.proxy, instance, mirrored, world.name), triangles);
    out.receiver_meshes.push_back(std::move(world));
  } else {
    path.silhouette_faces = world.face_count();
    add_closed_caster(out, placed_blocker(pm, mirrored, std::move(world)), triangles);
  }
  out.caster_paths.push_back(std::move(path));
}

// A mesh that is not a valid blocker: its prepared closed parts (unless `soup_only`) take
// the silhouette path, the rest casts as a soup.
CasterPath add_general_caster(GpuScene& out, const geom::PreparedMesh& pm, const geom::Mesh& world,
                              bool soup_only, const std::string& why, CasterTriangles& triangles) {
  CasterPath path{.name = world.name, .why = why};
  const geom::Mesh welded = geom::weld(world).mesh;
  geom::ClosedParts parts = soup_only ? geom::ClosedParts{.rest = welded}
                                      : geom::cut_closed_parts(welded, pm.closed_parts);
  for (size_t p = 0; p < parts.closed.size(); ++p) {
    geom::Mesh& part = parts.closed[p];
    geom::Result<geom::EdgeAdjacency> adjacency = geom::build_edge_adjacency(part);
    if (!adjacency) {  // not expected of a closed part; its faces still cast
      append_mesh(parts.rest, part);
      continue;
    }
    path.silhouette_faces += part.face_count();
    GpuScene::Blocker blocker{.name = world.name, .adjacency = std::move(adjacency.value())};
    blocker.pieces.push_back({.box = geom::compute_bounds(part),
                              .convex = pm.convex_parts[p] != 0,
                              .faces = std::vector<uint32_t>(part.face_count())});
    std::iota(blocker.pieces[0].faces.begin(), blocker.pieces[0].faces.end(), 0u);
    blocker.mesh = std::move(part);
    add_closed_caster(out, std::move(blocker), triangles);
  }
  path.soup_faces = parts.rest.face_count();
  path.path = path.soup_faces == 0 ? "silhouette" : (path.silhouette_faces == 0 ? "soup" : "mixed");
  add_soup_caster(out, world.name, std::move(parts.rest), triangles);
  return path;
}

// One instance's casting, as the prepared scene decided and `casters` asks.
void add_caster(GpuScene& out, const geom::PreparedScene& prepared, const geom::Instance& instance,
                Casters casters, const geom::Mesh& world, std::vector<uint8_t>& warned,
                CasterTriangles& triangles) {
  const geom::PreparedMesh& pm = prepared.meshes[instance.mesh];
  if (casters == Casters::kSoup) {
    out.caster_paths.push_back(add_general_caster(
        out, pm, world, true, "every caster as a soup (--casters soup)", triangles));
  } else if (pm.verdict.blocker) {
    add_blocker(out, pm, instance, world, triangles);
    return;
  } else if (casters == Casters::kValid) {
    if (!warned[instance.mesh]) {
      const std::string& mesh_name = prepared.scene.meshes[instance.mesh].name;
      out.warnings.push_back(
          "mesh '" + (mesh_name.empty() ? world.name : mesh_name) +
          "' is drawn as a receiver only (--casters valid): " + pm.verdict.reason);
      warned[instance.mesh] = 1;
    }
    out.caster_paths.push_back({.name = world.name, .path = "none", .why = pm.verdict.reason});
  } else {
    out.caster_paths.push_back(
        add_general_caster(out, pm, world, false, pm.verdict.reason, triangles));
  }
  out.receiver_meshes.push_back(world);
}

}  // namespace

geom::Result<GpuScene> GpuScene::create(const geom::PreparedScene& prepared, Casters casters) {
  const geom::Scene& scene = prepared.scene;
  SHADOWKIT_ASSERT(prepared.meshes.size() == scene.meshes.size());
  GpuScene out;
  out.kd = prepared.kd;
  // The casters' alpha (rt's transmittance, dsm) reads their faces' materials and the
  // textures of the semi-transparent ones (the others' pixels are not copied).
  out.blocker_scene.materials = scene.materials;
  out.blocker_scene.images.resize(scene.images.size());
  for (const geom::Material& m : scene.materials) {
    const uint32_t image = m.base_color_texture.image;
    if (m.alpha_mode != geom::AlphaMode::kOpaque && image < scene.images.size()) {
      out.blocker_scene.images[image] = scene.images[image];
    }
  }
  std::vector<SceneVertex> vertices;
  CasterTriangles triangles;
  std::vector<uint8_t> warned(scene.meshes.size(), 0);
  uint32_t group = 0;
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const geom::Instance& instance = scene.instances[i];
    if (instance.mesh >= scene.meshes.size()) continue;
    geom::Mesh world = geom::world_mesh(scene, instance);
    if (world.face_count() == 0) continue;
    uint32_t closed_box = 0;
    if (prepared.meshes[instance.mesh].verdict.blocker) {
      out.closed_boxes_.push_back(geom::compute_bounds(world));
      closed_box = static_cast<uint32_t>(out.closed_boxes_.size());
    }
    group =
        append_scene_vertices(scene, world, albedo_for(i), closed_box, group, vertices, out.bounds);
    add_caster(out, prepared, instance, casters, world, warned, triangles);
  }
  if (vertices.empty()) {
    return geom::Error{.code = geom::ErrorCode::kEmpty, .message = "the scene has no triangles"};
  }
  out.triangle_count = vertices.size() / 3;
  out.cutouts_ = std::any_of(vertices.begin(), vertices.end(),
                             [](const SceneVertex& v) { return v.cutout[1] >= 0.0f; });
  out.upload_textures(scene, vertices);
  out.vertices_ = gl::make_buffer(vertices.data(), vertices.size() * sizeof(SceneVertex));
  out.vertex_count_ = static_cast<GLsizei>(vertices.size());
  out.vao_ = gl::VertexArray::create();
  const GLuint vao = out.vao_.id();
  glVertexArrayVertexBuffer(vao, 0, out.vertices_.id(), 0, sizeof(SceneVertex));
  const GLuint attribs[] = {kAttribPosition,      kAttribNormal, kAttribAlbedo,
                            kAttribShadingNormal, kAttribUv,     kAttribCutout};
  const GLint sizes[] = {4, 3, 3, 3, 2, 2};
  const GLuint offsets[] = {offsetof(SceneVertex, position), offsetof(SceneVertex, normal),
                            offsetof(SceneVertex, albedo),   offsetof(SceneVertex, shading_normal),
                            offsetof(SceneVertex, uv),       offsetof(SceneVertex, cutout)};
  for (int k = 0; k < 6; ++k) {
    glEnableVertexArrayAttrib(vao, attribs[k]);
    glVertexArrayAttribFormat(vao, attribs[k], sizes[k], GL_FLOAT, GL_FALSE, offsets[k]);
    glVertexArrayAttribBinding(vao, attribs[k], 0);
  }
  out.closed_vertex_count_ = static_cast<GLsizei>(triangles.closed.size());
  out.soup_vertex_count_ = static_cast<GLsizei>(triangles.soup.size());
  std::vector<glm::vec4>& all = triangles.closed;
  all.insert(all.end(), triangles.soup.begin(), triangles.soup.end());
  const auto closed_end = static_cast<size_t>(out.closed_vertex_count_);
  for (const auto& [begin, end] :
       {std::pair<size_t, size_t>{0, closed_end}, {closed_end, all.size()}}) {
    for (size_t first = begin; first < end; first += 3 * kCasterChunkTriangles) {
      CasterChunk chunk{
          .first = static_cast<GLint>(first),
          .count = static_cast<GLsizei>(std::min(3 * kCasterChunkTriangles, end - first)),
          .closed = begin == 0};
      for (GLsizei k = 0; k < chunk.count; ++k) chunk.bounds.extend(glm::dvec3(all[first + k]));
      out.caster_chunks.push_back(chunk);
    }
  }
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
  draw_bounds_.clear();
  if (textures_.size() > 1) {
    // Whole triangles move together: a triangle's corners share their texture.
    std::vector<std::array<SceneVertex, 3>> triangles(vertices.size() / 3);
    std::memcpy(triangles.data(), vertices.data(), vertices.size() * sizeof(SceneVertex));
    std::stable_sort(triangles.begin(), triangles.end(),
                     [](const auto& a, const auto& b) { return a[0].texture < b[0].texture; });
    std::memcpy(vertices.data(), triangles.data(), vertices.size() * sizeof(SceneVertex));
  }
  for (size_t i = 0; i < vertices.size(); i += 3) {
    if (draws_.empty() || draws_.back().texture != vertices[i].texture ||
        draws_.back().closed_box != vertices[i].closed_box ||
        vertices[i - 1].group != vertices[i].group) {
      draws_.push_back({static_cast<GLint>(i), 0, vertices[i].texture, vertices[i].closed_box});
      draw_bounds_.emplace_back();
    }
    draws_.back().count += 3;
    for (size_t k = i; k < i + 3; ++k) {
      const float* p = vertices[k].position;
      draw_bounds_.back().extend(glm::dvec3(p[0], p[1], p[2]));
    }
  }
  weld_facing(vertices);
}

void GpuScene::weld_facing(const std::vector<SceneVertex>& vertices) {
  facing_.clear();
  std::vector<uint32_t> order;
  auto position = [&](uint32_t vertex) {
    const float* p = vertices[vertex].position;
    return std::array<float, 3>{p[0], p[1], p[2]};
  };
  for (Draw& d : draws_) {
    if (d.closed_box == 0) continue;
    d.facing_first = static_cast<uint32_t>(facing_.size());
    const auto first = static_cast<uint32_t>(d.first);
    for (GLsizei k = 0; k < d.count; k += 3) {
      const SceneVertex& v = vertices[first + static_cast<uint32_t>(k)];
      facing_.push_back({.normal = glm::vec3(v.normal[0], v.normal[1], v.normal[2]),
                         .corner = glm::vec3(v.position[0], v.position[1], v.position[2]),
                         .corners = {}});
    }
    // Corners welded by position (-0.0 == +0.0): sorted, equal runs one corner.
    order.resize(static_cast<size_t>(d.count));
    std::iota(order.begin(), order.end(), first);
    std::sort(order.begin(), order.end(),
              [&](uint32_t a, uint32_t b) { return position(a) < position(b); });
    uint32_t corner = 0;
    for (size_t k = 0; k < order.size(); ++k) {
      if (k > 0 && position(order[k]) != position(order[k - 1])) ++corner;
      const uint32_t local = order[k] - first;
      facing_[d.facing_first + local / 3].corners[local % 3] = corner;
    }
    d.corner_count = order.empty() ? 0 : corner + 1;
  }
}

std::vector<std::string> GpuScene::surface_defines() const {
  std::vector<std::string> defines;
  if (!textured()) defines.push_back(kUntexturedDefine);
  if (has_cutouts()) defines.push_back(kCutoutsDefine);
  return defines;
}

bool GpuScene::box_hides_back_faces(const Draw& draw, const EyeView& eye) const {
  if (draw.closed_box == 0) return false;
  const geom::Bounds& box = closed_boxes_[draw.closed_box - 1];
  // A hair wider than the reach, for the near plane's own rounding.
  const double pad = eye.near_reach * (1.0 + 1e-6) + 1e-9 * glm::length(box.max - box.min);
  const glm::dvec3 nearest = glm::clamp(eye.position, box.min, box.max);
  return glm::length(eye.position - nearest) > pad;
}

std::vector<size_t> nearest_first(std::span<const geom::Bounds> boxes, const glm::dvec3& eye) {
  std::vector<std::pair<double, size_t>> keyed(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) {
    const glm::dvec3 far = glm::max(glm::abs(eye - boxes[i].min), glm::abs(eye - boxes[i].max));
    keyed[i] = {glm::dot(far, far), i};
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<size_t> order(keyed.size());
  for (size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  return order;
}

std::array<glm::dvec4, 4> view_sides(const glm::dmat4& clip_from_world) {
  // The x and y planes of geom::frustum_planes: -w <= x, y <= w (depth is this renderer's own).
  const std::vector<glm::dvec4> planes = geom::frustum_planes(clip_from_world);
  return {planes[0], planes[1], planes[2], planes[3]};
}

bool outside_view(const geom::Bounds& box, const std::array<glm::dvec4, 4>& sides) {
  if (box.empty()) return true;
  const double size = glm::length(box.max - box.min);
  for (const glm::dvec4& plane : sides) {
    const glm::dvec3 n(plane);
    const double scale = glm::length(n);
    if (!(scale > 0.0)) continue;
    // The box's corner farthest along the plane's normal.
    const glm::dvec3 far =
        glm::mix(box.min, box.max, glm::dvec3(glm::greaterThan(n, glm::dvec3(0.0))));
    const double reach = glm::dot(n, far) + plane.w;
    const double margin = 1e-6 * scale * (size + glm::length(far));
    if (reach < -margin) return true;
  }
  return false;
}

std::vector<uint32_t> silhouette_back_faces(std::span<const FacingTriangle> triangles,
                                            uint32_t corner_count, const glm::dvec3& eye) {
  // The cosine between the normal and the direction to the eye: at most this from 0 counts as
  // edge-on (its corners mark the silhouette, and it is drawn as a back face too).
  constexpr double kEdgeOn = 1e-4;
  std::vector<uint8_t> beside_front(corner_count, 0);
  std::vector<double> side(triangles.size());
  for (size_t t = 0; t < triangles.size(); ++t) {
    const glm::dvec3 to_eye = eye - glm::dvec3(triangles[t].corner);
    side[t] = glm::dot(glm::dvec3(triangles[t].normal), to_eye) / (glm::length(to_eye) + 1e-300);
    if (side[t] >= -kEdgeOn) {
      for (uint32_t c : triangles[t].corners) beside_front[c] = 1;
    }
  }
  std::vector<uint32_t> out;
  for (size_t t = 0; t < triangles.size(); ++t) {
    const std::array<uint32_t, 3>& c = triangles[t].corners;
    if (side[t] <= kEdgeOn && (beside_front[c[0]] | beside_front[c[1]] | beside_front[c[2]])) {
      out.push_back(static_cast<uint32_t>(t));
    }
  }
  return out;
}

void GpuScene::update_rim(const glm::dvec3& eye) const {
  if (rim_eye_ && *rim_eye_ == eye) return;
  rim_eye_ = eye;
  std::vector<uint32_t> indices;
  rim_ranges_.assign(draws_.size(), {});
  for (size_t i = 0; i < draws_.size(); ++i) {
    const Draw& d = draws_[i];
    if (d.closed_box == 0) continue;
    const std::span<const FacingTriangle> triangles(&facing_[d.facing_first],
                                                    static_cast<size_t>(d.count / 3));
    rim_ranges_[i].first = static_cast<GLsizei>(indices.size());
    for (uint32_t t : silhouette_back_faces(triangles, d.corner_count, eye)) {
      const uint32_t vertex = static_cast<uint32_t>(d.first) + 3 * t;
      indices.insert(indices.end(), {vertex, vertex + 1, vertex + 2});
    }
    rim_ranges_[i].count = static_cast<GLsizei>(indices.size()) - rim_ranges_[i].first;
  }
  if (indices.empty()) return;
  rim_indices_ = gl::make_buffer(indices.data(), indices.size() * sizeof(uint32_t));
  glVertexArrayElementBuffer(vao_.id(), rim_indices_.id());
}

std::vector<GpuScene::Part> GpuScene::parts_seen_from(const EyeView& eye) const {
  if (!eye.culls_back_faces) update_rim(eye.position);
  if (order_eye_ != eye.position) {
    order_ = nearest_first(draw_bounds_, eye.position);
    order_eye_ = eye.position;
  }
  // A valid blocker draws its back faces last, after every front face, where the depth test
  // hides most of them before they are shaded.
  std::vector<Part> parts;
  std::vector<Part> back_parts;
  for (size_t index : order_) {
    const Draw& d = draws_[index];
    if (outside_view(draw_bounds_[index], eye.sides)) continue;
    if (d.closed_box == 0) {
      parts.push_back({&d, GL_NONE, nullptr});
      continue;
    }
    parts.push_back({&d, GL_BACK, nullptr});
    if (!box_hides_back_faces(d, eye)) {
      back_parts.push_back({&d, GL_FRONT, nullptr});
    } else if (!eye.culls_back_faces && rim_ranges_[index].count > 0) {
      back_parts.push_back({&d, GL_FRONT, &rim_ranges_[index]});
    }
  }
  parts.insert(parts.end(), back_parts.begin(), back_parts.end());
  return parts;
}

void GpuScene::submit(std::span<const Part> parts) const {
  size_t bound_texture = textures_.size();
  std::vector<GLint> first;
  std::vector<GLsizei> count;
  std::vector<const void*> offsets;
  for (size_t i = 0; i < parts.size();) {
    // Ranges that meet in their buffer go as one range.
    const Part& head = parts[i];
    const bool indexed = head.rim != nullptr;
    auto range = [&](const Part& part) {
      return indexed ? std::pair<GLint, GLsizei>{part.rim->first, part.rim->count}
                     : std::pair<GLint, GLsizei>{part.draw->first, part.draw->count};
    };
    first.assign(1, range(head).first);
    count.assign(1, range(head).second);
    size_t next = i + 1;
    for (; next < parts.size(); ++next) {
      const Part& part = parts[next];
      if (part.draw->texture != head.draw->texture || part.culled != head.culled ||
          (part.rim != nullptr) != indexed) {
        break;
      }
      const auto [part_first, part_count] = range(part);
      if (part_first == first.back() + count.back()) {
        count.back() += part_count;
      } else {
        first.push_back(part_first);
        count.push_back(part_count);
      }
    }
    if (head.culled == GL_NONE) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(head.culled);
    }
    if (head.draw->texture != bound_texture) {
      bound_texture = head.draw->texture;
      glBindTextureUnit(0, textures_[bound_texture].id());
    }
    const auto ranges = static_cast<GLsizei>(first.size());
    if (indexed) {
      offsets.clear();
      for (GLint f : first) {
        offsets.push_back(
            reinterpret_cast<const void*>(static_cast<uintptr_t>(f) * sizeof(uint32_t)));
      }
      glMultiDrawElements(GL_TRIANGLES, count.data(), GL_UNSIGNED_INT, offsets.data(), ranges);
    } else {
      glMultiDrawArrays(GL_TRIANGLES, first.data(), count.data(), ranges);
    }
    i = next;
  }
}

void GpuScene::draw_all(const EyeView& eye) const {
  glBindVertexArray(vao_.id());
  glFrontFace(GL_CCW);  // outward faces are counter-clockwise from outside
  submit(parts_seen_from(eye));
  glDisable(GL_CULL_FACE);
  glCullFace(GL_BACK);
}

void GpuScene::draw_casters() const {
  if (closed_vertex_count_ + soup_vertex_count_ == 0) return;
  glBindVertexArray(blocker_vao_.id());
  glDrawArrays(GL_TRIANGLES, 0, closed_vertex_count_ + soup_vertex_count_);
}

void GpuScene::draw_caster_runs(const std::vector<GLint>& first,
                                const std::vector<GLsizei>& count) const {
  if (first.empty()) return;
  glBindVertexArray(blocker_vao_.id());
  glMultiDrawArrays(GL_TRIANGLES, first.data(), count.data(), static_cast<GLsizei>(first.size()));
}

}  // namespace shadow
