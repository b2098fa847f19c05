// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 2.0 through tinygltf: meshes in object space, node instances with world matrices,
// KHR_lights_punctual lights and perspective cameras; and the one-mesh .glb writer.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>

#include "geom/files.hpp"
#include "geom/io.hpp"
#include "geom/uri.hpp"
#include "gltf/glb.hpp"
#include "io/io_internal.hpp"

namespace geom::io {
namespace {

// tinygltf hands over the bytes of data-URI images (and bufferView ones, read later from the
// buffers instead); nothing is decoded here, so a broken texture never fails a scene. Kept
// only when the load asked for images.
struct DataUriImages {
  bool keep = false;
  std::map<int, std::string> bytes;
};
bool capture_image(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                   const unsigned char* data, int size, void* user) {
  auto* images = static_cast<DataUriImages*>(user);
  if (images->keep && image->bufferView < 0 && data != nullptr && size > 0) {
    images->bytes[index].assign(reinterpret_cast<const char*>(data), static_cast<size_t>(size));
  }
  return true;
}

std::string one_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  for (size_t i = 0; (i = text.find('\n', i)) != std::string::npos;) text.replace(i, 1, "; ");
  return text;
}

// A checked window onto an accessor's elements.
struct View {
  const unsigned char* data = nullptr;
  size_t stride = 0;
  size_t count = 0;
  int component_type = 0;
};

struct Context {
  const tinygltf::Model& model;
  const std::string& file;
  Error error(ErrorCode code, std::string location, std::string message) const {
    return make_error(code, file, std::move(location), std::move(message));
  }
};

Result<View> view_accessor(const Context& ctx, int index, int want_type, const std::string& where) {
  const auto& model = ctx.model;
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) {
    return ctx.error(ErrorCode::kRange, where,
                     "accessor " + std::to_string(index) + " does not exist");
  }
  const tinygltf::Accessor& a = model.accessors[index];
  const std::string loc = where + ", accessor " + std::to_string(index);
  if (a.sparse.isSparse)
    return ctx.error(ErrorCode::kUnsupported, loc, "sparse accessors are not supported");
  if (a.type != want_type) return ctx.error(ErrorCode::kFormat, loc, "unexpected accessor type");
  View v;
  v.count = a.count;
  v.component_type = a.componentType;
  if (a.count == 0) return v;
  if (a.bufferView < 0 || static_cast<size_t>(a.bufferView) >= model.bufferViews.size()) {
    return ctx.error(ErrorCode::kRange, loc, "accessor without a valid bufferView");
  }
  const tinygltf::BufferView& bv = model.bufferViews[a.bufferView];
  if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= model.buffers.size()) {
    return ctx.error(ErrorCode::kRange, loc, "bufferView without a valid buffer");
  }
  const auto& buffer = model.buffers[bv.buffer].data;
  const int comp = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
  const int n = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  if (comp <= 0 || n <= 0) return ctx.error(ErrorCode::kFormat, loc, "invalid component type");
  const size_t element = static_cast<size_t>(comp) * static_cast<size_t>(n);
  v.stride = bv.byteStride ? bv.byteStride : element;
  if (v.stride < element)
    return ctx.error(ErrorCode::kFormat, loc, "byteStride smaller than the element");
  // Overflow-safe form of byteOffset + stride * (count - 1) + element <= byteLength.
  if (bv.byteOffset > buffer.size() || bv.byteLength > buffer.size() - bv.byteOffset ||
      a.byteOffset > bv.byteLength || element > bv.byteLength - a.byteOffset ||
      (a.count - 1) > (bv.byteLength - a.byteOffset - element) / v.stride) {
    return ctx.error(ErrorCode::kRange, loc, "accessor runs past the end of its buffer");
  }
  v.data = buffer.data() + bv.byteOffset + a.byteOffset;
  return v;
}

uint32_t index_at(const View& v, size_t i) {
  const unsigned char* p = v.data + i * v.stride;
  switch (v.component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return p[0];
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t x;
      std::memcpy(&x, p, 2);
      return x;
    }
    default: {
      uint32_t x;
      std::memcpy(&x, p, 4);
      return x;
    }
  }
}

// One triangle primitive as read: its corners as indices into its POSITION accessor, and
// their attributes (empty where the primitive has none).
struct PrimitiveCorners {
  int position_accessor = -1;
  size_t position_count = 0;
  std::vector<uint32_t> corners;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  uint32_t material = kNoMaterial;
};

float uv_component(const View& v, size_t i, int k) {
  const unsigned char* p = v.data + i * v.stride;
  switch (v.component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return p[k] / 255.0f;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t x;
      std::memcpy(&x, p + 2 * k, 2);
      return x / 65535.0f;
    }
    default: {
      float x;
      std::memcpy(&x, p + 4 * k, 4);
      return x;
    }
  }
}

// The primitive's NORMAL and TEXCOORD_0 at each of its corners.
Status read_corner_attributes(const Context& ctx, const tinygltf::Primitive& prim,
                              const std::string& where, PrimitiveCorners& out) {
  if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
    auto view = view_accessor(ctx, it->second, TINYGLTF_TYPE_VEC3, where + " NORMAL");
    if (!view) return view.error();
    if (view->component_type != TINYGLTF_COMPONENT_TYPE_FLOAT || view->count != out.position_count)
      return ctx.error(ErrorCode::kFormat, where, "NORMAL must be float VEC3, one per position");
    for (uint32_t v : out.corners) {
      float f[3];
      std::memcpy(f, view->data + v * view->stride, sizeof f);
      const glm::vec3 n(f[0], f[1], f[2]);
      const float length = glm::length(n);
      // A corner without a usable normal is shaded with its face's. A unit normal is kept
      // bit for bit, so that what a writer stores reads back the same.
      if (!(std::isfinite(length) && length > 0.0f)) {
        out.normals.push_back(glm::vec3(0.0f));
      } else {
        out.normals.push_back(std::abs(length - 1.0f) <= 1e-5f ? n : n / length);
      }
    }
  }
  if (auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end()) {
    auto view = view_accessor(ctx, it->second, TINYGLTF_TYPE_VEC2, where + " TEXCOORD_0");
    if (!view) return view.error();
    const int ct = view->component_type;
    if ((ct != TINYGLTF_COMPONENT_TYPE_FLOAT && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
         ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) ||
        view->count != out.position_count) {
      return ctx.error(ErrorCode::kFormat, where,
                       "TEXCOORD_0 must be float or normalized VEC2, one per position");
    }
    for (uint32_t v : out.corners) {
      glm::vec2 uv(uv_component(*view, v, 0), uv_component(*view, v, 1));
      if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = glm::vec2(0.0f);
      out.uvs.push_back(uv);
    }
  }
  return {};
}

// The primitive's vertex sequence (its indices, or 0..count-1) turned into triangle corners.
Status read_corners(const Context& ctx, const tinygltf::Primitive& prim, int mode,
                    const std::string& where, PrimitiveCorners& out, size_t& degenerate) {
  std::vector<uint32_t> seq;
  if (prim.indices >= 0) {
    auto idx = view_accessor(ctx, prim.indices, TINYGLTF_TYPE_SCALAR, where);
    if (!idx) return idx.error();
    const int ct = idx->component_type;
    if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      return ctx.error(ErrorCode::kFormat, where,
                       "index accessor must be an unsigned integer type");
    }
    seq.resize(idx->count);
    for (size_t i = 0; i < idx->count; ++i) {
      const uint32_t v = index_at(*idx, i);
      if (v >= out.position_count) {
        return ctx.error(ErrorCode::kRange, where + ", index " + std::to_string(i),
                         "vertex index " + std::to_string(v) + " out of range (" +
                             std::to_string(out.position_count) + " vertices)");
      }
      seq[i] = v;
    }
  } else {
    seq.resize(out.position_count);
    for (size_t i = 0; i < seq.size(); ++i) seq[i] = static_cast<uint32_t>(i);
  }
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (seq.size() % 3 != 0) {
      return ctx.error(
          ErrorCode::kFormat, where,
          std::to_string(seq.size()) + " vertices for TRIANGLES is not a multiple of 3");
    }
    out.corners = std::move(seq);
    return {};
  }
  if (!seq.empty() && seq.size() < 3) {
    return ctx.error(ErrorCode::kFormat, where, "strip or fan with fewer than 3 vertices");
  }
  for (size_t i = 0; i + 2 < seq.size(); ++i) {
    uint32_t t[3];
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // glTF 2.0 spec 3.7.2.1: p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}.
      t[0] = seq[i];
      t[1] = seq[i + 1 + i % 2];
      t[2] = seq[i + 2 - i % 2];
      // Repeated vertices only join strips; they are not faces of the surface.
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        ++degenerate;
        continue;
      }
    } else {
      t[0] = seq[i + 1];
      t[1] = seq[i + 2];
      t[2] = seq[0];
    }
    out.corners.insert(out.corners.end(), {t[0], t[1], t[2]});
  }
  return {};
}

// Appends the primitives to `out`. Primitives that share a POSITION accessor share its
// vertices, as the file intends; an accessor that other glTF meshes use too contributes only
// the vertices this mesh's primitives use, so that each mesh is its own and a writer does
// not copy the whole accessor into every one of them.
constexpr uint32_t kUnusedVertex = 0xffffffffu;

Status append_primitives(const Context& ctx, const std::vector<PrimitiveCorners>& prims,
                         const std::set<int>& shared_positions, const std::string& where,
                         Mesh& out) {
  std::map<int, std::vector<uint32_t>> vertex_of;  // POSITION accessor -> its vertex in `out`
  for (const PrimitiveCorners& p : prims) {
    auto [it, fresh] = vertex_of.try_emplace(p.position_accessor);
    if (!fresh) continue;
    const bool compact = shared_positions.count(p.position_accessor) > 0;
    std::vector<uint8_t> used(p.position_count, compact ? 0 : 1);
    for (const PrimitiveCorners& q : prims) {
      if (compact && q.position_accessor == p.position_accessor)
        for (uint32_t v : q.corners) used[v] = 1;
    }
    auto view = view_accessor(ctx, p.position_accessor, TINYGLTF_TYPE_VEC3, where);
    if (!view) return view.error();
    it->second.assign(p.position_count, kUnusedVertex);
    for (size_t i = 0; i < p.position_count; ++i) {
      if (!used[i]) continue;
      if (out.positions.size() >= std::numeric_limits<uint32_t>::max()) {
        return ctx.error(ErrorCode::kRange, where, "too many vertices for 32-bit indices");
      }
      float f[3];
      std::memcpy(f, view->data + i * view->stride, sizeof f);
      if (!std::isfinite(f[0]) || !std::isfinite(f[1]) || !std::isfinite(f[2])) {
        return ctx.error(ErrorCode::kFormat, where + ", vertex " + std::to_string(i),
                         "non-finite vertex coordinate");
      }
      it->second[i] = static_cast<uint32_t>(out.positions.size());
      out.positions.push_back({f[0], f[1], f[2]});
    }
  }
  bool normals = false, uvs = false, materials = false;
  for (const PrimitiveCorners& p : prims) {
    normals |= !p.normals.empty();
    uvs |= !p.uvs.empty();
    materials |= p.material != kNoMaterial;
  }
  for (const PrimitiveCorners& p : prims) {
    const std::vector<uint32_t>& map = vertex_of[p.position_accessor];
    for (uint32_t v : p.corners) out.indices.push_back(map[v]);
    if (normals) {
      if (p.normals.empty()) out.normals.resize(out.indices.size(), glm::vec3(0.0f));
      out.normals.insert(out.normals.end(), p.normals.begin(), p.normals.end());
    }
    if (uvs) {
      if (p.uvs.empty()) out.uvs.resize(out.indices.size(), glm::vec2(0.0f));
      out.uvs.insert(out.uvs.end(), p.uvs.begin(), p.uvs.end());
    }
    if (materials) out.face_materials.resize(out.indices.size() / 3, p.material);
  }
  return {};
}

// Every triangle primitive of glTF mesh `mi` as one geom::Mesh.
Status read_mesh(const Context& ctx, size_t mi, const std::set<int>& shared_positions, Mesh& out,
                 std::vector<std::string>& warnings) {
  const tinygltf::Mesh& gm = ctx.model.meshes[mi];
  out.name = gm.name.empty() ? "mesh" + std::to_string(mi) : gm.name;
  size_t skipped_degenerate = 0;
  size_t strips = 0, fans = 0;
  std::vector<PrimitiveCorners> prims;
  for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
    const tinygltf::Primitive& prim = gm.primitives[pi];
    const std::string where =
        "mesh " + std::to_string(mi) + " '" + out.name + "' primitive " + std::to_string(pi);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      static const char* kModeNames[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
      warnings.push_back(
          where + ": mode " + std::to_string(mode) +
          (mode >= 0 && mode < 4 ? std::string(" (") + kModeNames[mode] + ")" : std::string()) +
          " is not triangles, skipped");
      continue;
    }
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end())
      return ctx.error(ErrorCode::kFormat, where, "primitive without POSITION");
    auto pos = view_accessor(ctx, pos_it->second, TINYGLTF_TYPE_VEC3, where);
    if (!pos) return pos.error();
    if (pos->component_type != TINYGLTF_COMPONENT_TYPE_FLOAT) {
      return ctx.error(ErrorCode::kUnsupported, where,
                       "quantized (non-float) positions are not supported");
    }
    PrimitiveCorners& p = prims.emplace_back();
    p.position_accessor = pos_it->second;
    p.position_count = pos->count;
    if (prim.material >= 0 && static_cast<size_t>(prim.material) < ctx.model.materials.size()) {
      p.material = static_cast<uint32_t>(prim.material);
    }
    if (Status s = read_corners(ctx, prim, mode, where, p, skipped_degenerate); !s) return s;
    if (Status s = read_corner_attributes(ctx, prim, where, p); !s) return s;
    if (mode != TINYGLTF_MODE_TRIANGLES) ++(mode == TINYGLTF_MODE_TRIANGLE_STRIP ? strips : fans);
  }
  const std::string where = "mesh " + std::to_string(mi) + " '" + out.name + "'";
  if (Status s = append_primitives(ctx, prims, shared_positions, where, out); !s) return s;
  if (strips || fans) {
    std::string w = where + ": ";
    if (strips) w += std::to_string(strips) + " TRIANGLE_STRIP";
    if (strips && fans) w += " and ";
    if (fans) w += std::to_string(fans) + " TRIANGLE_FAN";
    w += " primitives converted to triangles";
    if (skipped_degenerate)
      w += " (" + std::to_string(skipped_degenerate) + " degenerate strip joins skipped)";
    warnings.push_back(w);
  }
  if (out.indices.empty()) warnings.push_back("mesh '" + out.name + "' has no triangles");
  return {};
}

// POSITION accessors that more than one glTF mesh reads.
std::set<int> shared_position_accessors(const tinygltf::Model& model) {
  std::map<int, size_t> users;
  for (const tinygltf::Mesh& mesh : model.meshes) {
    std::set<int> mine;
    for (const tinygltf::Primitive& prim : mesh.primitives) {
      if (auto it = prim.attributes.find("POSITION"); it != prim.attributes.end())
        mine.insert(it->second);
    }
    for (int a : mine) ++users[a];
  }
  std::set<int> shared;
  for (const auto& [accessor, count] : users) {
    if (count > 1) shared.insert(accessor);
  }
  return shared;
}

// What makes a material's base colour unreadable: a texture, image or sampler index outside
// the file's arrays, or a factor outside [0, 1] (dsm and rt multiply its alpha into the light
// passing through), as glTF 2.0 defines them; nullopt when it is sound.
std::optional<std::string> bad_base_color(const tinygltf::Model& model,
                                          const tinygltf::Material& gm) {
  const auto& pbr = gm.pbrMetallicRoughness;
  for (double c : pbr.baseColorFactor) {
    if (!(c >= 0.0 && c <= 1.0)) return "baseColorFactor outside [0, 1]";
  }
  const int t = pbr.baseColorTexture.index;
  if (t < 0) return std::nullopt;
  if (static_cast<size_t>(t) >= model.textures.size()) {
    return "baseColorTexture " + std::to_string(t) + " out of range (" +
           std::to_string(model.textures.size()) + " textures)";
  }
  const tinygltf::Texture& texture = model.textures[t];
  if (texture.source >= 0 && static_cast<size_t>(texture.source) >= model.images.size()) {
    return "texture " + std::to_string(t) + " names image " + std::to_string(texture.source) +
           " out of range (" + std::to_string(model.images.size()) + " images)";
  }
  if (texture.sampler >= 0 && static_cast<size_t>(texture.sampler) >= model.samplers.size()) {
    return "texture " + std::to_string(t) + " names sampler " + std::to_string(texture.sampler) +
           " out of range (" + std::to_string(model.samplers.size()) + " samplers)";
  }
  return std::nullopt;
}

// glTF materials, textures and samplers (image pixels come later: read_used_images).
Status read_materials(const Context& ctx, Scene& scene) {
  const tinygltf::Model& model = ctx.model;
  for (size_t mi = 0; mi < model.materials.size(); ++mi) {
    if (std::optional<std::string> why = bad_base_color(model, model.materials[mi])) {
      return ctx.error(ErrorCode::kFormat, "material " + std::to_string(mi), *why);
    }
  }
  for (const tinygltf::Image& gi : model.images) {
    Image image;
    image.name = gi.name;
    if (!tinygltf::IsDataURI(gi.uri) && gi.bufferView < 0) image.uri = gi.uri;
    scene.images.push_back(std::move(image));
  }
  for (const tinygltf::Material& gm : model.materials) {
    Material m;
    m.name = gm.name;
    const auto& pbr = gm.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4) {
      m.base_color_factor = {pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2],
                             pbr.baseColorFactor[3]};
    }
    m.metallic_factor = pbr.metallicFactor;
    m.roughness_factor = pbr.roughnessFactor;
    if (gm.emissiveFactor.size() == 3)
      m.emissive_factor = {gm.emissiveFactor[0], gm.emissiveFactor[1], gm.emissiveFactor[2]};
    m.alpha_mode = gm.alphaMode == "MASK"    ? AlphaMode::kMask
                   : gm.alphaMode == "BLEND" ? AlphaMode::kBlend
                                             : AlphaMode::kOpaque;
    m.alpha_cutoff = gm.alphaCutoff;
    m.double_sided = gm.doubleSided;
    const int t = pbr.baseColorTexture.index;
    // Only TEXCOORD_0 is read, so a texture on another set is left out.
    if (t >= 0 && static_cast<size_t>(t) < model.textures.size() &&
        pbr.baseColorTexture.texCoord == 0) {
      const tinygltf::Texture& texture = model.textures[t];
      if (texture.source >= 0 && static_cast<size_t>(texture.source) < model.images.size()) {
        m.base_color_texture.image = static_cast<uint32_t>(texture.source);
        if (texture.sampler >= 0 && static_cast<size_t>(texture.sampler) < model.samplers.size()) {
          const tinygltf::Sampler& gs = model.samplers[texture.sampler];
          m.base_color_texture.sampler = {std::max(gs.magFilter, 0), std::max(gs.minFilter, 0),
                                          gs.wrapS, gs.wrapT};
        }
      }
    }
    scene.materials.push_back(std::move(m));
  }
  return {};
}

// The bytes of every image stored in the file itself: bufferView images from the buffers,
// data-URI ones from what tinygltf decoded (`decoded`).
std::map<int, std::string> embedded_images(const tinygltf::Model& model,
                                           std::map<int, std::string> decoded) {
  for (size_t i = 0; i < model.images.size(); ++i) {
    const int bv = model.images[i].bufferView;
    if (bv < 0 || static_cast<size_t>(bv) >= model.bufferViews.size()) continue;
    const tinygltf::BufferView& view = model.bufferViews[bv];
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size()) continue;
    const auto& buffer = model.buffers[view.buffer].data;
    if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset)
      continue;  // read_used_images then warns that the image has no data
    const auto* begin = reinterpret_cast<const char*>(buffer.data() + view.byteOffset);
    decoded[static_cast<int>(i)].assign(begin, view.byteLength);
  }
  return decoded;
}

glm::dmat4 local_transform(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());  // column-major, as glTF
  glm::dmat4 m(1.0);
  if (node.translation.size() == 3) {
    m = glm::translate(m,
                       glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
  }
  if (node.rotation.size() == 4) {
    // glTF stores (x, y, z, w); glm's constructor takes w first.
    const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    m = m * glm::mat4_cast(glm::normalize(q));
  }
  if (node.scale.size() == 3)
    m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  return m;
}

int light_of(const tinygltf::Node& node) {
  auto it = node.extensions.find("KHR_lights_punctual");
  if (it == node.extensions.end() || !it->second.IsObject() || !it->second.Has("light")) return -1;
  const tinygltf::Value& v = it->second.Get("light");
  return v.IsNumber() ? v.GetNumberAsInt() : -1;
}

// The files a scene's buffers may read, planned from the JSON before tinygltf parses it:
// every external buffer resolved inside the scene's folder (geom::resolve_uri) with its
// declared size, which must not exceed what its source holds. tinygltf's file callbacks
// open these and nothing else, so its image reads find no file: textures, which geometry
// does not use, are never opened.
struct SceneFiles {
  struct Buffer {
    size_t byte_length = 0;
    std::string what;  // "buffer N"
  };
  std::map<std::string, Buffer> buffers;  // by canonical path
  std::string file;
  std::optional<Error> refused;  // why a callback refused, reported instead of tinygltf's text
};

Result<SceneFiles> plan_scene_files(std::string_view json, size_t bin_size,
                                    const std::filesystem::path& path) {
  SceneFiles files;
  files.file = path.string();
  const nlohmann::json doc = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return files;  // tinygltf names the syntax error
  auto uri_of = [](const nlohmann::json& item) -> const std::string* {
    if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) return nullptr;
    return item["uri"].get_ptr<const std::string*>();
  };
  if (doc.contains("images") && doc["images"].is_array()) {
    for (size_t i = 0; i < doc["images"].size(); ++i) {
      const std::string* uri = uri_of(doc["images"][i]);
      if (!uri || is_data_uri(*uri)) continue;
      auto checked = uri_relative_path(path, *uri, "image " + std::to_string(i));
      if (!checked) return checked.error();
    }
  }
  if (!doc.contains("buffers") || !doc["buffers"].is_array()) return files;
  for (size_t i = 0; i < doc["buffers"].size(); ++i) {
    const nlohmann::json& buffer = doc["buffers"][i];
    if (!buffer.is_object() || !buffer.contains("byteLength") ||
        !buffer["byteLength"].is_number_unsigned()) {
      continue;  // tinygltf reports it
    }
    const std::string what = "buffer " + std::to_string(i);
    const uint64_t length = buffer["byteLength"].get<uint64_t>();
    const std::string* uri = uri_of(buffer);
    // What the buffer's bytes can come from holds at most this many.
    uint64_t available = bin_size;
    std::string source = "the BIN chunk";
    if (uri && is_data_uri(*uri)) {
      available = uri->size() / 4 * 3 + 3;
      source = "its data URI";
    } else if (uri) {
      Result<std::filesystem::path> resolved = resolve_uri(path, *uri, what);
      if (!resolved) return resolved.error();
      std::error_code ec;
      available = std::filesystem::file_size(*resolved, ec);
      source = "its file";
      files.buffers[resolved->string()] = {static_cast<size_t>(length), what};
    }
    if (length > available) {
      return make_error(ErrorCode::kRange, files.file, what,
                        "byteLength " + std::to_string(length) + " is more than " + source +
                            " holds (" + std::to_string(available) + " bytes)");
    }
  }
  return files;
}

// tinygltf's file-system callbacks over a SceneFiles plan.
bool guarded_exists(const std::string& path, void* user) {
  const auto* files = static_cast<const SceneFiles*>(user);
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  return !ec && files->buffers.count(canonical.string()) > 0;
}

std::string same_path(const std::string& path, void*) {
  return path;
}

bool guarded_read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                  void* user) {
  auto* files = static_cast<SceneFiles*>(user);
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  const auto it = ec ? files->buffers.end() : files->buffers.find(canonical.string());
  if (it == files->buffers.end()) {
    if (err) *err = "not a buffer of this scene";
    return false;
  }
  Result<std::string> data = read_whole_file(canonical, it->second.byte_length);
  if (!data) {
    files->refused = make_error(data.error().code, files->file, it->second.what,
                                canonical.filename().string() + ": " + data.error().message);
    if (err) *err = data.error().message;
    return false;
  }
  out->assign(data->begin(), data->end());
  return true;
}

bool no_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}

}  // namespace

namespace {

// Roots: the default scene, else scene 0, else every node that is nobody's child.
Result<std::vector<int>> scene_roots(const tinygltf::Model& model, const std::string& file) {
  const int scene_index =
      model.defaultScene >= 0 ? model.defaultScene : (model.scenes.empty() ? -1 : 0);
  if (scene_index >= 0) {
    if (static_cast<size_t>(scene_index) >= model.scenes.size()) {
      return make_error(ErrorCode::kRange, file, "scene",
                        "default scene " + std::to_string(scene_index) + " does not exist");
    }
    return model.scenes[scene_index].nodes;
  }
  std::vector<bool> is_child(model.nodes.size(), false);
  for (const auto& n : model.nodes) {
    for (int c : n.children) {
      if (c >= 0 && static_cast<size_t>(c) < is_child.size()) is_child[c] = true;
    }
  }
  std::vector<int> roots;
  for (size_t i = 0; i < model.nodes.size(); ++i) {
    if (!is_child[i]) roots.push_back(static_cast<int>(i));
  }
  return roots;
}

// A node's perspective camera (others are skipped with a warning).
Status read_node_camera(const tinygltf::Model& model, const std::string& file, int ni,
                        const std::string& name, const glm::dmat4& world, Scene& scene) {
  const int ci = model.nodes[ni].camera;
  if (static_cast<size_t>(ci) >= model.cameras.size()) {
    return make_error(ErrorCode::kRange, file, "node " + std::to_string(ni),
                      "camera " + std::to_string(ci) + " does not exist");
  }
  const tinygltf::Camera& gc = model.cameras[ci];
  if (gc.type != "perspective") {
    scene.warnings.push_back("camera " + std::to_string(ci) + " is " + gc.type +
                             ", skipped (perspective only)");
    return {};
  }
  Camera c;
  c.name = gc.name.empty() ? name : gc.name;
  c.world_from_camera = world;
  c.yfov = gc.perspective.yfov;
  c.znear = gc.perspective.znear;
  c.zfar = gc.perspective.zfar;
  if (gc.perspective.aspectRatio > 0) c.aspect = gc.perspective.aspectRatio;
  scene.cameras.push_back(std::move(c));
  return {};
}

// A node's KHR_lights_punctual light, placed and aimed by the node's world transform.
Status read_node_light(const tinygltf::Model& model, const std::string& file, int ni, int li,
                       const std::string& name, const glm::dmat4& world, Scene& scene) {
  if (static_cast<size_t>(li) >= model.lights.size()) {
    return make_error(ErrorCode::kRange, file, "node " + std::to_string(ni),
                      "light " + std::to_string(li) + " does not exist");
  }
  const tinygltf::Light& gl = model.lights[li];
  Light l;
  l.name = gl.name.empty() ? name : gl.name;
  if (gl.type == "directional") {
    l.kind = LightKind::kDirectional;
  } else if (gl.type == "spot") {
    l.kind = LightKind::kSpot;
  } else if (gl.type == "point") {
    l.kind = LightKind::kPoint;
  } else {
    return make_error(ErrorCode::kFormat, file, "light " + std::to_string(li),
                      "unknown light type '" + gl.type + "'");
  }
  l.position = glm::dvec3(world * glm::dvec4(0, 0, 0, 1));
  const glm::dvec3 d = glm::dmat3(world) * glm::dvec3(0, 0, -1);
  l.direction = glm::length(d) > 0 ? glm::normalize(d) : glm::dvec3(0, 0, -1);
  if (gl.color.size() == 3) l.color = {gl.color[0], gl.color[1], gl.color[2]};
  l.intensity = gl.intensity;
  l.range = gl.range;
  if (l.kind == LightKind::kSpot) {
    l.inner_cone = gl.spot.innerConeAngle;
    l.outer_cone = gl.spot.outerConeAngle;
  }
  scene.lights.push_back(std::move(l));
  return {};
}

// The node tree from `roots`, depth-first with an explicit stack: instances, cameras and
// lights in world space. A node reached twice means a cycle or a node with two parents,
// both invalid glTF that would otherwise loop forever.
Status walk_nodes(const tinygltf::Model& model, const std::string& file,
                  const std::vector<int>& roots, Scene& scene) {
  std::vector<bool> seen(model.nodes.size(), false);
  std::vector<std::pair<int, glm::dmat4>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::dmat4(1.0)});
  while (!stack.empty()) {
    auto [ni, parent] = stack.back();
    stack.pop_back();
    const std::string where = "node " + std::to_string(ni);
    if (ni < 0 || static_cast<size_t>(ni) >= model.nodes.size()) {
      return make_error(ErrorCode::kRange, file, where, "node does not exist");
    }
    if (seen[ni]) {
      return make_error(ErrorCode::kFormat, file, where,
                        "node reached twice (cycle or several parents)");
    }
    seen[ni] = true;
    const tinygltf::Node& node = model.nodes[ni];
    const glm::dmat4 world = parent * local_transform(node);
    const std::string name = node.name.empty() ? "node" + std::to_string(ni) : node.name;
    if (node.mesh >= 0) {
      if (static_cast<size_t>(node.mesh) >= model.meshes.size()) {
        return make_error(ErrorCode::kRange, file, where,
                          "mesh " + std::to_string(node.mesh) + " does not exist");
      }
      scene.instances.push_back({name, static_cast<uint32_t>(node.mesh), world});
    }
    if (node.camera >= 0) {
      if (Status status = read_node_camera(model, file, ni, name, world, scene); !status) {
        return status;
      }
    }
    if (const int li = light_of(node); li >= 0) {
      if (Status status = read_node_light(model, file, ni, li, name, world, scene); !status) {
        return status;
      }
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
      stack.push_back({*it, world});
    }
  }
  return {};
}

}  // namespace

Result<Scene> read_gltf(const std::filesystem::path& path, const LoadOptions& options) {
  const std::string file = path.string();
  Result<std::string> bytes = read_file(path);
  if (!bytes) return bytes.error();
  const bool binary = extension_of(path) == ".glb";
  std::string_view json = *bytes, bin;
  if (binary) {
    Result<gltf::GlbChunks> chunks = gltf::split_glb(*bytes, file);
    if (!chunks) return chunks.error();
    json = chunks->json;
    bin = chunks->bin;
  }
  if (Status depth = check_json_depth(json, file); !depth) return depth.error();
  Result<SceneFiles> files = plan_scene_files(json, bin.size(), path);
  if (!files) return files.error();

  tinygltf::TinyGLTF loader;
  DataUriImages data_uri_images{options.images != ImageData::kNone, {}};
  loader.SetImageLoader(capture_image, &data_uri_images);
  loader.SetFsCallbacks({guarded_exists, same_path, guarded_read, no_write, &*files});
  tinygltf::Model model;
  std::string err, warn;
  const std::string folder = path.has_parent_path() ? path.parent_path().string() : ".";
  const auto* data = reinterpret_cast<const unsigned char*>(bytes->data());
  const auto size = static_cast<unsigned int>(bytes->size());
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, size, folder)
             : loader.LoadASCIIFromString(&model, &err, &warn, bytes->data(), size, folder);
  if (!ok) {
    if (files->refused) return *files->refused;
    return make_error(ErrorCode::kFormat, file, "",
                      err.empty() ? "tinygltf could not parse the file" : one_line(err));
  }
  const Context ctx{model, file};
  Scene scene;
  scene.meshes.resize(model.meshes.size());
  const std::set<int> shared_positions = shared_position_accessors(model);
  for (size_t mi = 0; mi < model.meshes.size(); ++mi) {
    Status status = read_mesh(ctx, mi, shared_positions, scene.meshes[mi], scene.warnings);
    if (!status) return status.error();
  }
  if (Status materials = read_materials(ctx, scene); !materials) return materials.error();
  if (options.images != ImageData::kNone) {
    read_used_images(scene, embedded_images(model, std::move(data_uri_images.bytes)), path,
                     options.images);
  }
  Result<std::vector<int>> roots = scene_roots(model, file);
  if (!roots) return roots.error();
  if (Status walked = walk_nodes(model, file, *roots, scene); !walked) return walked.error();

  size_t triangles = 0;
  for (const auto& inst : scene.instances) triangles += scene.meshes[inst.mesh].face_count();
  if (triangles == 0) {
    return make_error(
        ErrorCode::kEmpty, file, "",
        scene.instances.empty() ? "no mesh instances in the scene" : "no triangles in the scene");
  }
  return scene;
}

Status write_glb(const Mesh& mesh, const std::filesystem::path& path) {
  // glTF positions are float by specification; the text formats keep full precision.
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "shadowkit";
  tinygltf::Buffer buffer;
  const size_t pos_bytes = mesh.positions.size() * 12;
  buffer.data.resize(pos_bytes + mesh.indices.size() * 4);
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3 p(mesh.positions[i]);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    std::memcpy(buffer.data.data() + i * 12, &p[0], 12);
  }
  std::memcpy(buffer.data.data() + pos_bytes, mesh.indices.data(), mesh.indices.size() * 4);
  model.buffers.push_back(std::move(buffer));

  tinygltf::BufferView pv;
  pv.buffer = 0;
  pv.byteOffset = 0;
  pv.byteLength = pos_bytes;
  pv.target = TINYGLTF_TARGET_ARRAY_BUFFER;
  tinygltf::BufferView iv;
  iv.buffer = 0;
  iv.byteOffset = pos_bytes;
  iv.byteLength = mesh.indices.size() * 4;
  iv.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
  model.bufferViews = {pv, iv};

  tinygltf::Accessor pa;
  pa.bufferView = 0;
  pa.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  pa.count = mesh.positions.size();
  pa.type = TINYGLTF_TYPE_VEC3;
  pa.minValues = {lo.x, lo.y, lo.z};  // required for POSITION by the spec
  pa.maxValues = {hi.x, hi.y, hi.z};
  tinygltf::Accessor ia;
  ia.bufferView = 1;
  ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  ia.count = mesh.indices.size();
  ia.type = TINYGLTF_TYPE_SCALAR;
  model.accessors = {pa, ia};

  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = 0;
  prim.indices = 1;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh gm;
  gm.name = mesh.name;
  gm.primitives.push_back(prim);
  model.meshes.push_back(gm);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = mesh.name;
  model.nodes.push_back(node);
  tinygltf::Scene sc;
  sc.nodes = {0};
  model.scenes.push_back(sc);
  model.defaultScene = 0;

  tinygltf::TinyGLTF writer;
  std::ostringstream bytes;
  if (!writer.WriteGltfSceneToStream(&model, bytes, false, true)) {
    return make_error(ErrorCode::kIo, path.string(), "", "cannot encode glb");
  }
  return write_whole_file(path, bytes.str());
}

}  // namespace geom::io
