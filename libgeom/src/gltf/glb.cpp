// SPDX-License-Identifier: GPL-3.0-or-later
// The glTF 2.0 writer shared by save_scene and the prepared-scene writer, written with
// nlohmann::json rather than tinygltf so that the binary layout (bufferView alignment, the
// vendor extension's arrays) and the temporary-then-rename write stay under our control.
#include "gltf/glb.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <system_error>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "geom/files.hpp"
#include "geom/io.hpp"
#include "io/io_internal.hpp"

namespace geom::gltf {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;

Error error(ErrorCode code, const std::string& file, const std::string& location,
            const std::string& message) {
  return Error{code, message, file, location};
}

std::string base64(std::span<const uint8_t> data) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    const uint32_t v = (uint32_t{data[i]} << 16) | (uint32_t{data[i + 1]} << 8) | data[i + 2];
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < data.size()) {
    uint32_t v = uint32_t{data[i]} << 16;
    if (i + 1 < data.size()) v |= uint32_t{data[i + 1]} << 8;
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < data.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

nlohmann::json matrix_json(const glm::dmat4& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) a.push_back(m[c][r]);
  }
  return a;
}

bool is_identity(const glm::dmat4& m) {
  return m == glm::dmat4(1.0);
}

// The unit quaternion turning the node's -Z onto `direction` (shortest arc; a half turn
// about X when the direction is +Z).
glm::dquat rotation_to(const glm::dvec3& direction) {
  const glm::dvec3 from(0.0, 0.0, -1.0);
  const glm::dvec3 to = glm::normalize(direction);
  const double d = glm::dot(from, to);
  if (d < -1.0 + 1e-12) return glm::dquat(0.0, 1.0, 0.0, 0.0);  // (w, x, y, z)
  const glm::dvec3 c = glm::cross(from, to);
  return glm::normalize(glm::dquat(1.0 + d, c.x, c.y, c.z));
}

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

bool is_trs(const glm::dmat4& m) {
  if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0) return false;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return false;
    }
  }
  const glm::dvec3 x(m[0]), y(m[1]), z(m[2]);
  const double lx = glm::length(x), ly = glm::length(y), lz = glm::length(z);
  if (lx == 0.0 || ly == 0.0 || lz == 0.0) return false;
  // Orthogonal columns (rotation times a diagonal scale), within float-ish tolerance.
  constexpr double kTol = 1e-5;
  return std::abs(glm::dot(x, y)) <= kTol * lx * ly && std::abs(glm::dot(y, z)) <= kTol * ly * lz &&
         std::abs(glm::dot(x, z)) <= kTol * lx * lz;
}

int add_buffer_view(Document& doc, std::span<const uint8_t> bytes, size_t align, int target) {
  while (doc.bin.size() % align != 0) doc.bin.push_back(0);
  nlohmann::json view = {
      {"buffer", 0}, {"byteOffset", doc.bin.size()}, {"byteLength", bytes.size()}};
  if (target != 0) view["target"] = target;
  doc.bin.insert(doc.bin.end(), bytes.begin(), bytes.end());
  nlohmann::json& views = doc.json["bufferViews"];
  if (views.is_null()) views = nlohmann::json::array();
  views.push_back(std::move(view));
  return static_cast<int>(views.size() - 1);
}

namespace {

// glTF vertices for a mesh whose attributes sit on corners: vertex v is written first with
// the attributes of its first corner; a corner whose attributes differ gets a vertex of its
// own after the mesh's vertices (one per distinct set), which `source` maps back to v.
struct WrittenVertices {
  std::vector<uint32_t> indices;   // per corner
  std::vector<uint32_t> source;    // per written vertex: the mesh vertex it repeats
  std::vector<glm::vec3> normals;  // per written vertex (empty: none written)
  std::vector<glm::vec2> uvs;
};

// A corner's normal as written: its own, or its face's where it has none (glTF normals are
// unit vectors).
glm::vec3 written_normal(const Mesh& mesh, size_t corner) {
  const glm::vec3 n = mesh.normals[corner];
  if (n != glm::vec3(0.0f)) return n;
  const size_t f = corner / 3;
  const glm::dvec3& a = mesh.positions[mesh.indices[3 * f]];
  const glm::dvec3 c = glm::cross(mesh.positions[mesh.indices[3 * f + 1]] - a,
                                  mesh.positions[mesh.indices[3 * f + 2]] - a);
  const double length = glm::length(c);
  return length > 0.0 ? glm::vec3(c / length) : glm::vec3(0.0f, 0.0f, 1.0f);
}

WrittenVertices written_vertices(const Mesh& mesh) {
  WrittenVertices out;
  out.indices = mesh.indices;
  const size_t n = mesh.vertex_count();
  out.source.resize(n);
  for (uint32_t v = 0; v < n; ++v) out.source[v] = v;
  if (!mesh.has_normals() && !mesh.has_uvs()) return out;
  if (mesh.has_normals()) out.normals.assign(n, glm::vec3(0.0f, 0.0f, 1.0f));
  if (mesh.has_uvs()) out.uvs.assign(n, glm::vec2(0.0f));
  using Key = std::array<uint32_t, 6>;  // mesh vertex, normal and uv bits
  std::map<Key, uint32_t> written;
  std::vector<uint8_t> seen(n, 0);
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    const uint32_t v = mesh.indices[i];
    const glm::vec3 normal = mesh.has_normals() ? written_normal(mesh, i) : glm::vec3(0.0f);
    const glm::vec2 uv = mesh.has_uvs() ? mesh.uvs[i] : glm::vec2(0.0f);
    Key key{v, 0, 0, 0, 0, 0};
    std::memcpy(&key[1], &normal, 12);
    std::memcpy(&key[4], &uv, 8);
    auto [it, fresh] = written.try_emplace(key, v);
    if (fresh && seen[v]) {
      it->second = static_cast<uint32_t>(out.source.size());
      out.source.push_back(v);
      if (mesh.has_normals()) out.normals.push_back(normal);
      if (mesh.has_uvs()) out.uvs.push_back(uv);
    } else if (fresh) {
      seen[v] = 1;
      if (mesh.has_normals()) out.normals[v] = normal;
      if (mesh.has_uvs()) out.uvs[v] = uv;
    }
    out.indices[i] = it->second;
  }
  return out;
}

template <class T>
std::span<const uint8_t> bytes_of(const std::vector<T>& v) {
  return {reinterpret_cast<const uint8_t*>(v.data()), v.size() * sizeof(T)};
}

Status add_mesh(Document& doc, const Mesh& mesh, size_t m, size_t material_count,
                const std::string& file, nlohmann::json& meshes, nlohmann::json& accessors) {
  const std::string where = "mesh " + std::to_string(m) + " '" + mesh.name + "'";
  if (mesh.face_count() == 0 || mesh.indices.size() % 3 != 0) {
    return error(ErrorCode::kEmpty, file, where, "no triangles (glTF cannot store an empty mesh)");
  }
  if (!surface_attributes_consistent(mesh)) {
    return error(ErrorCode::kInvalidMesh, file, where,
                 "normals, uvs or materials do not match its faces");
  }
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= mesh.positions.size()) {
      return error(ErrorCode::kRange, file, where + ", face " + std::to_string(i / 3),
                   "vertex index " + std::to_string(mesh.indices[i]) + " out of range (" +
                       std::to_string(mesh.positions.size()) + " vertices)");
    }
  }
  for (uint32_t material : mesh.face_materials) {
    if (material != kNoMaterial && material >= material_count)
      return error(ErrorCode::kRange, file, where, "face material out of range");
  }
  const WrittenVertices vertices = written_vertices(mesh);
  std::vector<float> positions;
  positions.reserve(vertices.source.size() * 3);
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (uint32_t v : vertices.source) {
    if (!finite(mesh.positions[v])) {
      return error(ErrorCode::kRange, file, where + ", vertex " + std::to_string(v),
                   "non-finite coordinate");
    }
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(mesh.positions[v][k]);
      if (!std::isfinite(f)) {
        return error(ErrorCode::kRange, file, where + ", vertex " + std::to_string(v),
                     "coordinate outside the float range");
      }
      positions.push_back(f);
      lo[k] = std::min(lo[k], f);
      hi[k] = std::max(hi[k], f);
    }
  }
  auto add_accessor = [&](nlohmann::json accessor) {
    accessors.push_back(std::move(accessor));
    return accessors.size() - 1;
  };
  nlohmann::json attributes = {
      {"POSITION",
       add_accessor({{"bufferView", add_buffer_view(doc, bytes_of(positions), 4, kArrayBuffer)},
                     {"componentType", kFloat},
                     {"count", vertices.source.size()},
                     {"type", "VEC3"},
                     {"min", {lo[0], lo[1], lo[2]}},
                     {"max", {hi[0], hi[1], hi[2]}}})}};
  if (!vertices.normals.empty()) {
    attributes["NORMAL"] = add_accessor(
        {{"bufferView", add_buffer_view(doc, bytes_of(vertices.normals), 4, kArrayBuffer)},
         {"componentType", kFloat},
         {"count", vertices.normals.size()},
         {"type", "VEC3"}});
  }
  if (!vertices.uvs.empty()) {
    attributes["TEXCOORD_0"] =
        add_accessor({{"bufferView", add_buffer_view(doc, bytes_of(vertices.uvs), 4, kArrayBuffer)},
                      {"componentType", kFloat},
                      {"count", vertices.uvs.size()},
                      {"type", "VEC2"}});
  }
  // One primitive per run of faces with one material, so that face order survives.
  nlohmann::json primitives = nlohmann::json::array();
  for (size_t first = 0; first < mesh.face_count();) {
    const uint32_t material = mesh.material_of(first);
    size_t end = first + 1;
    while (end < mesh.face_count() && mesh.material_of(end) == material) ++end;
    const std::span<const uint32_t> run(vertices.indices.data() + 3 * first, 3 * (end - first));
    const int view =
        add_buffer_view(doc, {reinterpret_cast<const uint8_t*>(run.data()), run.size_bytes()}, 4,
                        kElementArrayBuffer);
    nlohmann::json primitive = {{"attributes", attributes},
                                {"indices", add_accessor({{"bufferView", view},
                                                          {"componentType", kUnsignedInt},
                                                          {"count", run.size()},
                                                          {"type", "SCALAR"}})},
                                {"mode", 4}};
    if (material != kNoMaterial) primitive["material"] = material;
    primitives.push_back(std::move(primitive));
    first = end;
  }
  nlohmann::json jm = {{"primitives", std::move(primitives)}};
  if (!mesh.name.empty()) jm["name"] = mesh.name;
  meshes.push_back(std::move(jm));
  doc.split_vertices.emplace_back(
      vertices.source.begin() + static_cast<std::ptrdiff_t>(mesh.vertex_count()),
      vertices.source.end());
  return {};
}

double unit(double x) {
  return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 1.0;
}

// Materials, with textures, samplers and images for the base colour textures whose image
// bytes the scene holds (the others are left out: the material keeps its factor).
void add_materials(Document& doc, const Scene& scene) {
  if (scene.materials.empty()) return;
  nlohmann::json materials = nlohmann::json::array(), textures = nlohmann::json::array(),
                 samplers = nlohmann::json::array(), images = nlohmann::json::array();
  std::map<uint32_t, size_t> image_out;
  std::vector<Sampler> sampler_values;
  for (const Material& m : scene.materials) {
    nlohmann::json pbr = {{"baseColorFactor",
                           {unit(m.base_color_factor.r), unit(m.base_color_factor.g),
                            unit(m.base_color_factor.b), unit(m.base_color_factor.a)}},
                          {"metallicFactor", unit(m.metallic_factor)},
                          {"roughnessFactor", unit(m.roughness_factor)}};
    const TextureRef& t = m.base_color_texture;
    if (t.image < scene.images.size() && !scene.images[t.image].encoded.empty()) {
      const Image& image = scene.images[t.image];
      auto [it, fresh] = image_out.try_emplace(t.image, images.size());
      if (fresh) {
        const int view = add_buffer_view(
            doc, {reinterpret_cast<const uint8_t*>(image.encoded.data()), image.encoded.size()}, 4,
            0);
        nlohmann::json ji = {{"bufferView", view}, {"mimeType", image.mime_type}};
        if (!image.name.empty()) ji["name"] = image.name;
        images.push_back(std::move(ji));
      }
      size_t sampler = std::find(sampler_values.begin(), sampler_values.end(), t.sampler) -
                       sampler_values.begin();
      if (sampler == sampler_values.size()) {
        sampler_values.push_back(t.sampler);
        nlohmann::json js = {{"wrapS", t.sampler.wrap_s}, {"wrapT", t.sampler.wrap_t}};
        if (t.sampler.mag_filter != 0) js["magFilter"] = t.sampler.mag_filter;
        if (t.sampler.min_filter != 0) js["minFilter"] = t.sampler.min_filter;
        samplers.push_back(std::move(js));
      }
      pbr["baseColorTexture"] = {{"index", textures.size()}};
      textures.push_back({{"source", it->second}, {"sampler", sampler}});
    }
    nlohmann::json jm = {{"pbrMetallicRoughness", std::move(pbr)}};
    if (!m.name.empty()) jm["name"] = m.name;
    if (m.emissive_factor != glm::dvec3(0.0)) {
      jm["emissiveFactor"] = {unit(m.emissive_factor.r), unit(m.emissive_factor.g),
                              unit(m.emissive_factor.b)};
    }
    if (m.alpha_mode == AlphaMode::kMask) {
      jm["alphaMode"] = "MASK";
      jm["alphaCutoff"] = std::isfinite(m.alpha_cutoff) ? std::max(m.alpha_cutoff, 0.0) : 0.5;
    } else if (m.alpha_mode == AlphaMode::kBlend) {
      jm["alphaMode"] = "BLEND";
    }
    if (m.double_sided) jm["doubleSided"] = true;
    materials.push_back(std::move(jm));
  }
  doc.json["materials"] = std::move(materials);
  if (!textures.empty()) {
    doc.json["textures"] = std::move(textures);
    doc.json["samplers"] = std::move(samplers);
    doc.json["images"] = std::move(images);
  }
}

}  // namespace

Result<Document> build_scene_document(const Scene& scene, const std::string& file) {
  Document doc;
  doc.json["asset"] = {{"version", "2.0"}, {"generator", "shadowkit"}};
  doc.json["buffers"] = nlohmann::json::array({nlohmann::json::object()});
  nlohmann::json meshes = nlohmann::json::array();
  nlohmann::json accessors = nlohmann::json::array();
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    Status added =
        add_mesh(doc, scene.meshes[m], m, scene.materials.size(), file, meshes, accessors);
    if (!added) return added.error();
  }
  add_materials(doc, scene);

  nlohmann::json nodes = nlohmann::json::array();
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    const std::string where = "instance " + std::to_string(i) + " '" + instance.name + "'";
    if (instance.mesh >= scene.meshes.size()) {
      return error(ErrorCode::kRange, file, where,
                   "mesh index " + std::to_string(instance.mesh) + " out of range");
    }
    if (!is_trs(instance.world_from_object)) {
      return error(ErrorCode::kUnsupported, file, where,
                   "transform is not translation*rotation*scale (glTF node matrices must be)");
    }
    nlohmann::json node = {{"mesh", instance.mesh}};
    if (!instance.name.empty()) node["name"] = instance.name;
    if (!is_identity(instance.world_from_object)) {
      node["matrix"] = matrix_json(instance.world_from_object);
    }
    nodes.push_back(std::move(node));
  }

  nlohmann::json lights = nlohmann::json::array();
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& light = scene.lights[i];
    const std::string where = "light " + std::to_string(i) + " '" + light.name + "'";
    if (!finite(light.position) || !finite(light.direction) || !finite(light.color) ||
        !std::isfinite(light.intensity) || light.intensity < 0.0 || light.range < 0.0) {
      return error(ErrorCode::kRange, file, where, "non-finite or negative light parameter");
    }
    nlohmann::json jl = {{"color", {light.color.x, light.color.y, light.color.z}},
                         {"intensity", light.intensity}};
    if (!light.name.empty()) jl["name"] = light.name;
    if (light.range > 0.0 && light.kind != LightKind::kDirectional) jl["range"] = light.range;
    nlohmann::json node = {{"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}};
    if (!light.name.empty()) node["name"] = light.name;
    switch (light.kind) {
      case LightKind::kPoint:
        jl["type"] = "point";
        break;
      case LightKind::kDirectional:
        jl["type"] = "directional";
        break;
      case LightKind::kSpot:
        if (!(light.inner_cone >= 0.0 && light.inner_cone < light.outer_cone &&
              light.outer_cone <= 1.5707963267948966)) {
          return error(ErrorCode::kRange, file, where,
                       "spot cone angles need 0 <= inner < outer <= pi/2");
        }
        jl["type"] = "spot";
        jl["spot"] = {{"innerConeAngle", light.inner_cone}, {"outerConeAngle", light.outer_cone}};
        break;
    }
    if (light.kind != LightKind::kDirectional && light.position != glm::dvec3(0.0)) {
      node["translation"] = {light.position.x, light.position.y, light.position.z};
    }
    if (light.kind != LightKind::kPoint) {
      if (glm::length(light.direction) == 0.0) {
        return error(ErrorCode::kRange, file, where, "zero direction");
      }
      const glm::dquat q = rotation_to(light.direction);
      if (q != glm::dquat(1.0, 0.0, 0.0, 0.0)) node["rotation"] = {q.x, q.y, q.z, q.w};
    }
    lights.push_back(std::move(jl));
    nodes.push_back(std::move(node));
  }

  nlohmann::json cameras = nlohmann::json::array();
  for (size_t i = 0; i < scene.cameras.size(); ++i) {
    const Camera& camera = scene.cameras[i];
    const std::string where = "camera " + std::to_string(i) + " '" + camera.name + "'";
    if (!(camera.znear > 0.0) || (camera.zfar != 0.0 && !(camera.zfar > camera.znear)) ||
        !(camera.yfov > 0.0 && camera.yfov < 3.141592653589793) ||
        (camera.aspect && !(*camera.aspect > 0.0))) {
      return error(ErrorCode::kRange, file, where,
                   "needs 0 < znear < zfar (or zfar 0), 0 < yfov < pi, aspect > 0");
    }
    if (!is_trs(camera.world_from_camera)) {
      return error(ErrorCode::kUnsupported, file, where,
                   "transform is not translation*rotation*scale");
    }
    nlohmann::json perspective = {{"yfov", camera.yfov}, {"znear", camera.znear}};
    if (camera.zfar > 0.0) perspective["zfar"] = camera.zfar;
    if (camera.aspect) perspective["aspectRatio"] = *camera.aspect;
    nlohmann::json jc = {{"type", "perspective"}, {"perspective", perspective}};
    if (!camera.name.empty()) jc["name"] = camera.name;
    cameras.push_back(std::move(jc));
    nlohmann::json node = {{"camera", i}};
    if (!camera.name.empty()) node["name"] = camera.name;
    if (!is_identity(camera.world_from_camera)) {
      node["matrix"] = matrix_json(camera.world_from_camera);
    }
    nodes.push_back(std::move(node));
  }

  if (!meshes.empty()) {
    doc.json["meshes"] = std::move(meshes);
    doc.json["accessors"] = std::move(accessors);
  }
  nlohmann::json root_scene = nlohmann::json::object();
  if (!nodes.empty()) {
    nlohmann::json roots = nlohmann::json::array();
    for (size_t n = 0; n < nodes.size(); ++n) roots.push_back(n);
    root_scene["nodes"] = std::move(roots);
    doc.json["nodes"] = std::move(nodes);
  }
  doc.json["scenes"] = nlohmann::json::array({root_scene});
  doc.json["scene"] = 0;
  if (!cameras.empty()) doc.json["cameras"] = std::move(cameras);
  if (!lights.empty()) {
    doc.json["extensions"]["KHR_lights_punctual"] = {{"lights", std::move(lights)}};
    doc.json["extensionsUsed"].push_back("KHR_lights_punctual");
  }
  return doc;
}

std::string glb_bytes(const Document& doc) {
  std::string text = doc.json.dump();
  while (text.size() % 4 != 0) text += ' ';
  const uint32_t total = 12 + 8 + static_cast<uint32_t>(text.size()) +
                         (doc.bin.empty() ? 0 : 8 + static_cast<uint32_t>(doc.bin.size()));
  const uint32_t header[5] = {kGlbMagic, 2, total, static_cast<uint32_t>(text.size()), kChunkJson};
  const uint32_t bin_header[2] = {static_cast<uint32_t>(doc.bin.size()), kChunkBin};
  std::string bytes;
  bytes.append(reinterpret_cast<const char*>(header), sizeof header);
  bytes += text;
  if (!doc.bin.empty()) {
    bytes.append(reinterpret_cast<const char*>(bin_header), sizeof bin_header);
    bytes.append(reinterpret_cast<const char*>(doc.bin.data()), doc.bin.size());
  }
  return bytes;
}

Status write_document(Document doc, const std::filesystem::path& path) {
  const std::string ext = extension_of(path);
  const std::string file = path.string();
  if (ext != ".glb" && ext != ".gltf") {
    return error(ErrorCode::kUnsupported, file, "",
                 "unknown scene extension '" + ext + "' (expected .glb or .gltf)");
  }
  while (doc.bin.size() % 4 != 0) doc.bin.push_back(0);
  if (doc.bin.empty()) {
    doc.json.erase("buffers");  // a buffer must have byteLength >= 1
  } else {
    doc.json["buffers"][0]["byteLength"] = doc.bin.size();
    if (ext == ".gltf") {
      doc.json["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(doc.bin);
    }
  }
  const std::string bytes = ext == ".gltf" ? doc.json.dump(1) : glb_bytes(doc);
  return write_whole_file(path, bytes);
}

Result<GlbChunks> split_glb(std::string_view bytes, const std::string& file) {
  auto u32 = [&](size_t offset) {
    uint32_t v;
    std::memcpy(&v, bytes.data() + offset, 4);
    return v;
  };
  if (bytes.size() < 20 || u32(0) != kGlbMagic) {
    return error(ErrorCode::kFormat, file, "", "not a binary glTF (.glb) file");
  }
  if (u32(4) != 2) return error(ErrorCode::kUnsupported, file, "", "GLB version is not 2");
  if (u32(8) > bytes.size()) {
    return error(ErrorCode::kFormat, file, "byte " + std::to_string(bytes.size()),
                 "truncated (header says " + std::to_string(u32(8)) + " bytes)");
  }
  GlbChunks chunks;
  bool have_json = false, have_bin = false;
  size_t offset = 12;
  const size_t end = u32(8);
  while (offset + 8 <= end) {
    const size_t length = u32(offset);
    const uint32_t type = u32(offset + 4);
    if (length > end - offset - 8) {
      return error(ErrorCode::kFormat, file, "byte " + std::to_string(offset),
                   "chunk runs past the end of the file");
    }
    const std::string_view chunk = bytes.substr(offset + 8, length);
    if (type == kChunkJson && !have_json) {
      chunks.json = chunk;
      have_json = true;
    } else if (type == kChunkBin && !have_bin) {
      chunks.bin = chunk;
      have_bin = true;
    }
    // Chunk lengths include their padding (glTF 2.0, 4.4.3); a writer that left the JSON
    // unpadded still puts the next chunk right after it, where tinygltf looks too.
    offset += 8 + length;
  }
  if (!have_json) return error(ErrorCode::kFormat, file, "", "no JSON chunk");
  return chunks;
}

Result<Document> parse_glb(std::string_view bytes, const std::string& file) {
  Result<GlbChunks> chunks = split_glb(bytes, file);
  if (!chunks) return chunks.error();
  if (Status depth = io::check_json_depth(chunks->json, file); !depth) return depth.error();
  Document doc;
  doc.json = nlohmann::json::parse(chunks->json.begin(), chunks->json.end(), nullptr, false);
  if (doc.json.is_discarded() || !doc.json.is_object()) {
    return error(ErrorCode::kFormat, file, "JSON chunk", "invalid JSON");
  }
  doc.bin.assign(chunks->bin.begin(), chunks->bin.end());
  return doc;
}

Result<Document> read_glb(const std::filesystem::path& path) {
  Result<std::string> data = io::read_file(path);
  if (!data) return data.error();
  return parse_glb(*data, path.string());
}

}  // namespace geom::gltf
