// SPDX-License-Identifier: GPL-3.0-or-later
// The SHADOWKIT_prepared glTF extension: writing and reading a prepared scene.
//
// Layout (version 3). The extension object at the root:
//   { "version": 3, "checksum": "fnv1a64:<16 hex digits>",
//     "kd": { "maxLeafTriangles": n, "maxDepth": n, "method": "median" | "sah" },
//     "meshBounds": A(f64 x 6 per mesh: min xyz, max xyz),
//     "meshes": [ { "blocker": bool, "repaired": bool, "reason": string,
//                   "self_intersection_free": bool (optional, false when absent),
//                   "splitVertices": A(u32: the mesh vertex each glTF vertex past the
//                   mesh's own repeats, written again for a normal or uv seam),
//                   blockers: "edges": A(u32 v0 v1 face0 face1), "faceEdges": A(u32),
//                   "openEdges": A(u32), "subObjects": A(u32 first_triangle triangle_count
//                   first_edge edge_count first_shared shared_count, f64 x 6 bounds),
//                   "kdNodes": A(u32 axis left right 0, f64 position, f64 x 6 bounds),
//                   "triangleOrder": A(u32), "triangleSubObject": A(u32),
//                   "subObjectEdges": A(u32), "sharedEdges": A(u32 edge other),
//                   "pieceFirst": A(u32), "pieceFaces": A(u32), "convexPieces": A(u32 0|1),
//                   optional "proxy": { "positions": A(f32 x 3), "indices": A(u32),
//                   "deviation": number, and its own edges, faceEdges, openEdges and
//                   pieces as above }, optional "proxyReason": string;
//                   other meshes: "partFirst": A(u32), "partFaces": A(u32),
//                   "reversedParts": A(u32 0|1), "convexParts": A(u32 0|1) } ],
//     "hierarchy": { "items": A(u32 instance sub_object, f64 x 6), "nodes": A(f64 x 6, u32
//                    first count), "itemOrder": A(u32) } }
// (*First, *Faces: geom::FaceGroups, one flag per group.)
// where A(...) is {"bufferView": i, "count": n, "stride": bytes}: n little-endian records
// in bufferView i of buffer 0, no padding (an empty array has no bufferView: glTF forbids
// empty ones). The checksum is FNV-1a 64 over the whole JSON
// document with the checksum member removed (nlohmann's canonical dump: sorted keys) and
// then the binary buffer, so editing either after prep is detected.
#include <cstring>
#include <fstream>
#include <string>

#include "geom/io.hpp"
#include "geom/prepared.hpp"
#include "gltf/glb.hpp"
#include "gltf/prepared_checksum.hpp"

namespace geom {
namespace {

using nlohmann::json;

constexpr uint64_t kFnvOffset = 0xcbf29ce484222325ull;
constexpr uint64_t kFnvPrime = 0x100000001b3ull;

uint64_t fnv1a(uint64_t h, const uint8_t* data, size_t size) {
  for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * kFnvPrime;
  return h;
}

uint64_t document_checksum(const json& doc, const std::vector<uint8_t>& bin) {
  json copy = doc;
  copy["extensions"][kPreparedExtension].erase("checksum");
  const std::string text = copy.dump();
  uint64_t h = fnv1a(kFnvOffset, reinterpret_cast<const uint8_t*>(text.data()), text.size());
  return fnv1a(h, bin.data(), bin.size());
}

std::string hex64(uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<size_t>(i)] = kDigits[v & 15];
  return s;
}

struct Bytes {
  std::vector<uint8_t> data;
  void u32(uint32_t v) { put(&v, 4); }
  void f64(double v) { put(&v, 8); }
  void f32(float v) { put(&v, 4); }
  void bounds(const Bounds& b) {
    for (int k = 0; k < 3; ++k) f64(b.min[k]);
    for (int k = 0; k < 3; ++k) f64(b.max[k]);
  }
  void put(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    data.insert(data.end(), b, b + n);
  }
};

json add_array(gltf::Document& doc, const Bytes& bytes, size_t count, size_t stride) {
  SHADOWKIT_ASSERT(bytes.data.size() == count * stride);
  // glTF forbids empty bufferViews: an empty array has none.
  if (count == 0) return {{"count", 0}, {"stride", stride}};
  const int view = gltf::add_buffer_view(doc, bytes.data, 8, 0);
  return {{"bufferView", view}, {"count", count}, {"stride", stride}};
}

json u32_array(gltf::Document& doc, const std::vector<uint32_t>& v) {
  Bytes b;
  b.put(v.data(), v.size() * 4);
  return add_array(doc, b, v.size(), 4);
}

json flags_array(gltf::Document& doc, const std::vector<uint8_t>& flags) {
  return u32_array(doc, std::vector<uint32_t>(flags.begin(), flags.end()));
}

void add_groups(gltf::Document& doc, const FaceGroups& groups, const char* first, const char* faces,
                json& jm) {
  jm[first] = u32_array(doc, groups.first);
  jm[faces] = u32_array(doc, groups.faces);
}

const char* kd_method_name(KdSplitMethod method) {
  return method == KdSplitMethod::kSah ? "sah" : "median";
}

void add_adjacency(gltf::Document& doc, const EdgeAdjacency& adjacency, json& jm) {
  Bytes edges;
  for (const Edge& e : adjacency.edges) {
    edges.u32(e.v0);
    edges.u32(e.v1);
    edges.u32(e.face0);
    edges.u32(e.face1);
  }
  jm["edges"] = add_array(doc, edges, adjacency.edges.size(), 16);
  jm["faceEdges"] = u32_array(doc, adjacency.face_edges);
  jm["openEdges"] = u32_array(doc, adjacency.open_edges);
}

void add_split(gltf::Document& doc, const KdSplit& split, json& jm) {
  Bytes subs;
  for (const SubObject& s : split.sub_objects) {
    for (uint32_t v : {s.first_triangle, s.triangle_count, s.first_edge, s.edge_count,
                       s.first_shared, s.shared_count}) {
      subs.u32(v);
    }
    subs.bounds(s.bounds);
  }
  jm["subObjects"] = add_array(doc, subs, split.sub_objects.size(), 72);
  Bytes nodes;
  for (const KdNode& n : split.nodes) {
    nodes.u32(n.axis);
    nodes.u32(n.left);
    nodes.u32(n.right);
    nodes.u32(0);
    nodes.f64(n.position);
    nodes.bounds(n.bounds);
  }
  jm["kdNodes"] = add_array(doc, nodes, split.nodes.size(), 72);
  jm["triangleOrder"] = u32_array(doc, split.triangle_order);
  jm["triangleSubObject"] = u32_array(doc, split.triangle_sub_object);
  jm["subObjectEdges"] = u32_array(doc, split.edges);
  Bytes shared;
  for (const SharedEdge& s : split.shared_edges) {
    shared.u32(s.edge);
    shared.u32(s.other);
  }
  jm["sharedEdges"] = add_array(doc, shared, split.shared_edges.size(), 8);
}

void add_pieces(gltf::Document& doc, const Pieces& pieces, json& j) {
  add_groups(doc, pieces.faces, "pieceFirst", "pieceFaces", j);
  j["convexPieces"] = flags_array(doc, pieces.convex);
}

json proxy_json(gltf::Document& doc, const ShadowProxy& proxy) {
  Bytes positions;
  for (const glm::dvec3& p : proxy.mesh.positions) {
    for (int k = 0; k < 3; ++k) positions.f32(static_cast<float>(p[k]));
  }
  json j = {{"positions", add_array(doc, positions, proxy.mesh.positions.size(), 12)},
            {"indices", u32_array(doc, proxy.mesh.indices)},
            {"deviation", proxy.deviation}};
  add_adjacency(doc, proxy.adjacency, j);
  add_pieces(doc, proxy.pieces, j);
  return j;
}

// One entry of the extension's mesh list.
json prepared_mesh_json(gltf::Document& doc, const PreparedMesh& pm, size_t m) {
  json jm = {{"blocker", pm.verdict.blocker},
             {"repaired", pm.verdict.repaired},
             {"reason", pm.verdict.reason},
             {"self_intersection_free", pm.verdict.self_intersection_free},
             {"splitVertices", u32_array(doc, doc.split_vertices[m])}};
  if (pm.verdict.blocker) {
    add_adjacency(doc, pm.adjacency, jm);
    add_split(doc, pm.split, jm);
    add_pieces(doc, pm.pieces, jm);
    if (pm.proxy) jm["proxy"] = proxy_json(doc, *pm.proxy);
    if (!pm.proxy_reason.empty()) jm["proxyReason"] = pm.proxy_reason;
  } else {
    add_groups(doc, pm.closed_parts.parts, "partFirst", "partFaces", jm);
    jm["reversedParts"] = flags_array(doc, pm.closed_parts.reversed);
    jm["convexParts"] = flags_array(doc, pm.convex_parts);
  }
  return jm;
}

// Reading: a cursor over one array's bytes.
struct Cursor {
  const uint8_t* p = nullptr;
  template <class T>
  T next() {
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
  }
  uint32_t u32() { return next<uint32_t>(); }
  double f64() { return next<double>(); }
  double f32() { return next<float>(); }
  Bounds bounds() {
    Bounds b;
    for (int k = 0; k < 3; ++k) b.min[k] = f64();
    for (int k = 0; k < 3; ++k) b.max[k] = f64();
    return b;
  }
};

class Reader {
 public:
  Reader(const gltf::Document& doc, std::string file) : doc_(doc), file_(std::move(file)) {}

  // The records of array `key` of `owner`, checked against the buffer. count is returned.
  bool array(const json& owner, const char* key, size_t stride, Cursor& cursor, size_t& count,
             const std::string& where) {
    const auto it = owner.find(key);
    if (it == owner.end() || !it->is_object())
      return fail(where, std::string("missing array ") + key);
    const json& a = *it;
    if (!a.contains("count") || !a["count"].is_number_unsigned() || !a.contains("stride") ||
        a["stride"] != stride) {
      return fail(where, std::string("malformed array ") + key);
    }
    if (a["count"] == 0 && !a.contains("bufferView")) {
      count = 0;
      cursor.p = nullptr;
      return true;
    }
    if (!a.contains("bufferView") || !a["bufferView"].is_number_unsigned()) {
      return fail(where, std::string("malformed array ") + key);
    }
    const size_t view = a["bufferView"].get<size_t>();
    count = a["count"].get<size_t>();
    const json& views = doc_.json["bufferViews"];
    if (!views.is_array() || view >= views.size())
      return fail(where, std::string(key) + ": no such bufferView");
    const json& v = views[view];
    const size_t offset = v.value("byteOffset", size_t{0});
    const size_t length = v.value("byteLength", size_t{0});
    if (length != count * stride || offset > doc_.bin.size() || length > doc_.bin.size() - offset) {
      return fail(where, std::string(key) + ": does not fit the buffer");
    }
    cursor.p = doc_.bin.data() + offset;
    return true;
  }

  bool u32_array(const json& owner, const char* key, std::vector<uint32_t>& out,
                 const std::string& where) {
    Cursor c;
    size_t n = 0;
    if (!array(owner, key, 4, c, n, where)) return false;
    out.resize(n);
    if (n > 0) std::memcpy(out.data(), c.p, n * 4);
    return true;
  }

  bool fail(const std::string& where, const std::string& message) {
    if (!error_) error_ = Error{ErrorCode::kFormat, message, file_, where};
    return false;
  }
  bool check(bool ok, const std::string& where, const std::string& message) {
    return ok || fail(where, message);
  }
  const Error& error() const { return *error_; }

 private:
  const gltf::Document& doc_;
  std::string file_;
  std::optional<Error> error_;
};

bool all_below(const std::vector<uint32_t>& v, size_t limit) {
  for (uint32_t x : v) {
    if (x >= limit) return false;
  }
  return true;
}

// Maps the vertices written again for attribute seams (the last split.size() of the mesh)
// back onto the ones they repeat, which must hold the same position.
bool join_split_vertices(Mesh& mesh, const std::vector<uint32_t>& split) {
  if (split.size() > mesh.vertex_count()) return false;
  const size_t n = mesh.vertex_count() - split.size();
  for (size_t i = 0; i < split.size(); ++i) {
    if (split[i] >= n || mesh.positions[n + i] != mesh.positions[split[i]]) return false;
  }
  for (uint32_t& index : mesh.indices) {
    if (index >= n) index = split[index - n];
  }
  mesh.positions.resize(n);
  return true;
}

}  // namespace

Status write_prepared(const PreparedScene& prepared, const std::filesystem::path& path) {
  const std::string file = path.string();
  if (extension_of(path) != ".glb") {
    return Error{ErrorCode::kUnsupported, "a prepared scene is a .glb file", file, ""};
  }
  if (prepared.meshes.size() != prepared.scene.meshes.size()) {
    return Error{ErrorCode::kRange, "prepared meshes do not match the scene's", file, ""};
  }
  Result<gltf::Document> built = gltf::build_scene_document(prepared.scene, file);
  if (!built) return built.error();
  gltf::Document doc = std::move(built).value();

  json ext = {{"version", kPreparedVersion},
              {"kd",
               {{"maxLeafTriangles", prepared.kd.max_leaf_triangles},
                {"maxDepth", prepared.kd.max_depth},
                {"method", kd_method_name(prepared.kd.method)}}}};
  Bytes bounds;
  for (const PreparedMesh& pm : prepared.meshes) bounds.bounds(pm.bounds);
  ext["meshBounds"] = add_array(doc, bounds, prepared.meshes.size(), 48);
  json meshes = json::array();
  for (size_t m = 0; m < prepared.meshes.size(); ++m) {
    meshes.push_back(prepared_mesh_json(doc, prepared.meshes[m], m));
  }
  ext["meshes"] = std::move(meshes);
  const Hierarchy& h = prepared.hierarchy;
  Bytes items, nodes;
  for (const HierarchyItem& it : h.items) {
    items.u32(it.instance);
    items.u32(it.sub_object);
    items.bounds(it.bounds);
  }
  for (const BvhNode& n : h.nodes) {
    nodes.bounds(n.bounds);
    nodes.u32(n.first);
    nodes.u32(n.count);
  }
  ext["hierarchy"] = {{"items", add_array(doc, items, h.items.size(), 56)},
                      {"nodes", add_array(doc, nodes, h.nodes.size(), 56)},
                      {"itemOrder", u32_array(doc, h.item_order)}};

  doc.json["extensions"][kPreparedExtension] = std::move(ext);
  doc.json["extensionsUsed"].push_back(kPreparedExtension);
  // Fix the buffer's final size before the checksum covers it (write_document would set it).
  while (doc.bin.size() % 4 != 0) doc.bin.push_back(0);
  doc.json["buffers"][0]["byteLength"] = doc.bin.size();
  doc.json["extensions"][kPreparedExtension]["checksum"] =
      gltf::prepared_checksum(doc.json, doc.bin);
  return gltf::write_document(std::move(doc), path);
}

namespace {

// The SHADOWKIT_prepared extension of `doc`, its version this reader's and its checksum the
// document's; else why not.
Result<const json*> prepared_extension(const gltf::Document& doc, const std::string& file,
                                       std::string& checksum) {
  const json* ext = nullptr;
  if (doc.json.contains("extensions") && doc.json["extensions"].is_object() &&
      doc.json["extensions"].contains(kPreparedExtension)) {
    ext = &doc.json["extensions"][kPreparedExtension];
  }
  if (ext == nullptr || !ext->is_object()) {
    return Error{ErrorCode::kFormat,
                 "not a prepared scene (no SHADOWKIT_prepared extension; run shadowkit prep)", file,
                 ""};
  }
  const json& e = *ext;
  if (!e.contains("version") || !e["version"].is_number_unsigned()) {
    return Error{ErrorCode::kFormat, "SHADOWKIT_prepared has no version", file, ""};
  }
  const uint32_t version = e["version"].get<uint32_t>();
  if (version != kPreparedVersion) {
    return Error{ErrorCode::kUnsupported,
                 "prepared with format version " + std::to_string(version) +
                     ", this shadowkit reads version " + std::to_string(kPreparedVersion) +
                     " (run shadowkit prep again)",
                 file, ""};
  }
  checksum = gltf::prepared_checksum(doc.json, doc.bin);
  if (!e.contains("checksum") || !e["checksum"].is_string() || e["checksum"] != checksum) {
    return Error{
        ErrorCode::kFormat,
        "checksum mismatch: the file was changed after shadowkit prep (expected " + checksum + ")",
        file, "SHADOWKIT_prepared"};
  }
  return ext;
}

// A blocker's k-d split arrays (sub-objects, nodes, shared edges) from mesh entry `jm`.
bool read_split(Reader& r, const json& jm, const std::string& where, KdSplit& split) {
  Cursor c;
  size_t n = 0;
  if (!r.u32_array(jm, "triangleOrder", split.triangle_order, where) ||
      !r.u32_array(jm, "triangleSubObject", split.triangle_sub_object, where) ||
      !r.u32_array(jm, "subObjectEdges", split.edges, where)) {
    return false;
  }
  if (!r.array(jm, "subObjects", 72, c, n, where)) return false;
  split.sub_objects.resize(n);
  for (SubObject& s : split.sub_objects) {
    s.first_triangle = c.u32();
    s.triangle_count = c.u32();
    s.first_edge = c.u32();
    s.edge_count = c.u32();
    s.first_shared = c.u32();
    s.shared_count = c.u32();
    s.bounds = c.bounds();
  }
  if (!r.array(jm, "kdNodes", 72, c, n, where)) return false;
  split.nodes.resize(n);
  for (KdNode& node : split.nodes) {
    node.axis = static_cast<uint8_t>(c.u32());
    node.left = c.u32();
    node.right = c.u32();
    c.u32();
    node.position = c.f64();
    node.bounds = c.bounds();
  }
  if (!r.array(jm, "sharedEdges", 8, c, n, where)) return false;
  split.shared_edges.resize(n);
  for (SharedEdge& s : split.shared_edges) s = {c.u32(), c.u32()};
  return true;
}

// Every index of a blocker's adjacency and split in range, so that a consumer can index
// without checking.
bool adjacency_in_range(const EdgeAdjacency& adjacency, size_t faces) {
  const size_t edges = adjacency.edges.size();
  return adjacency.face_edges.size() == 3 * faces && all_below(adjacency.face_edges, edges) &&
         all_below(adjacency.open_edges, edges);
}

bool in_range(const PreparedMesh& pm, size_t faces) {
  const size_t edges = pm.adjacency.edges.size();
  const KdSplit& split = pm.split;
  const size_t subs = split.sub_objects.size();
  bool ok = adjacency_in_range(pm.adjacency, faces) && split.triangle_order.size() == faces &&
            all_below(split.triangle_order, faces) && split.triangle_sub_object.size() == faces &&
            all_below(split.triangle_sub_object, subs) && all_below(split.edges, edges);
  for (const SubObject& s : split.sub_objects) {
    ok = ok && size_t{s.first_triangle} + s.triangle_count <= faces &&
         size_t{s.first_edge} + s.edge_count <= split.edges.size() &&
         size_t{s.first_shared} + s.shared_count <= split.shared_edges.size();
  }
  for (const SharedEdge& s : split.shared_edges) ok = ok && s.edge < edges && s.other < subs;
  for (const KdNode& node : split.nodes) {
    ok = ok && node.axis <= 3 &&
         (node.leaf() ? node.left < subs
                      : node.left < split.nodes.size() && node.right < split.nodes.size());
  }
  return ok;
}

// Groups `first` and `faces` of mesh entry `jm`, well formed for `face_count` faces, with
// no face in two groups.
bool read_groups(Reader& r, const json& jm, const char* first, const char* faces, size_t face_count,
                 const std::string& where, FaceGroups& groups) {
  if (!r.u32_array(jm, first, groups.first, where) ||
      !r.u32_array(jm, faces, groups.faces, where)) {
    return false;
  }
  bool ok = groups.well_formed(face_count);
  std::vector<uint8_t> seen(ok ? face_count : 0, 0);
  for (size_t i = 0; ok && i < groups.faces.size(); ++i) ok = seen[groups.faces[i]]++ == 0;
  return r.check(ok, where, std::string(first) + " and " + faces + " are not groups of faces");
}

// One flag (0 or 1) per group.
bool read_flags(Reader& r, const json& jm, const char* key, size_t count, const std::string& where,
                std::vector<uint8_t>& flags) {
  std::vector<uint32_t> values;
  if (!r.u32_array(jm, key, values, where)) return false;
  bool ok = values.size() == count;
  for (uint32_t v : values) ok = ok && v <= 1;
  flags.assign(values.begin(), values.end());
  return r.check(ok, where, std::string(key) + ": not one 0 or 1 per group");
}

// A blocker's pieces hold each face once: they bound its stencil counts.
bool read_pieces(Reader& r, const json& jm, size_t faces, const std::string& where,
                 Pieces& pieces) {
  return read_groups(r, jm, "pieceFirst", "pieceFaces", faces, where, pieces.faces) &&
         r.check(pieces.faces.faces.size() == faces, where, "pieces do not hold every face") &&
         read_flags(r, jm, "convexPieces", pieces.faces.size(), where, pieces.convex);
}

// A receiver's closed parts: faces, turn and convexity of each.
bool read_closed_parts(Reader& r, const json& jm, size_t faces, const std::string& where,
                       PreparedMesh& pm) {
  ClosedPartFaces& parts = pm.closed_parts;
  return read_groups(r, jm, "partFirst", "partFaces", faces, where, parts.parts) &&
         read_flags(r, jm, "reversedParts", parts.parts.size(), where, parts.reversed) &&
         read_flags(r, jm, "convexParts", parts.parts.size(), where, pm.convex_parts);
}

// Edge adjacency arrays of `j` ("edges", "faceEdges", "openEdges") over `mesh`.
bool read_adjacency(Reader& r, const json& j, const Mesh& mesh, const std::string& where,
                    EdgeAdjacency& adjacency) {
  const size_t faces = mesh.face_count();
  Cursor c;
  size_t n = 0;
  if (!r.array(j, "edges", 16, c, n, where)) return false;
  adjacency.edges.resize(n);
  for (Edge& edge : adjacency.edges) {
    edge = {c.u32(), c.u32(), c.u32(), c.u32()};
    if (!r.check(edge.v0 < mesh.vertex_count() && edge.v1 < mesh.vertex_count() &&
                     edge.face0 < faces && (edge.face1 < faces || edge.face1 == kNoFace),
                 where, "edge refers to a missing vertex or face")) {
      return false;
    }
  }
  return r.u32_array(j, "faceEdges", adjacency.face_edges, where) &&
         r.u32_array(j, "openEdges", adjacency.open_edges, where) &&
         r.check(adjacency_in_range(adjacency, faces), where, "adjacency out of range");
}

// A blocker's shadow proxy: its own mesh (float positions), adjacency, pieces, deviation.
bool read_proxy(Reader& r, const json& j, const std::string& where, ShadowProxy& proxy) {
  if (!r.check(j.is_object() && j.value("deviation", json()).is_number(), where,
               "malformed proxy")) {
    return false;
  }
  Cursor c;
  size_t n = 0;
  if (!r.array(j, "positions", 12, c, n, where)) return false;
  proxy.mesh.positions.resize(n);
  for (glm::dvec3& p : proxy.mesh.positions) {
    for (int k = 0; k < 3; ++k) p[k] = c.f32();
  }
  if (!r.u32_array(j, "indices", proxy.mesh.indices, where) ||
      !r.check(proxy.mesh.indices.size() % 3 == 0 && !proxy.mesh.indices.empty() &&
                   all_below(proxy.mesh.indices, n),
               where, "proxy indices out of range")) {
    return false;
  }
  proxy.deviation = j["deviation"].get<double>();
  return read_adjacency(r, j, proxy.mesh, where, proxy.adjacency) &&
         read_pieces(r, j, proxy.mesh.face_count(), where, proxy.pieces);
}

// One entry of the extension's mesh list: the verdict, the split vertices, and for a
// blocker its adjacency, k-d split and pieces, for another mesh its closed parts.
bool read_prepared_mesh(Reader& r, const json& jm, const std::string& where, Mesh& mesh,
                        PreparedMesh& pm) {
  if (!r.check(jm.is_object() && jm.value("blocker", json()).is_boolean() &&
                   jm.value("repaired", json()).is_boolean() &&
                   jm.value("reason", json()).is_string(),
               where, "malformed verdict")) {
    return false;
  }
  // Files from before the key have none: their receivers' parts get checked.
  const json free = jm.value("self_intersection_free", json(false));
  pm.verdict = {jm["blocker"].get<bool>(), jm["repaired"].get<bool>(),
                jm["reason"].get<std::string>(), free.is_boolean() && free.get<bool>()};
  std::vector<uint32_t> repeated;
  if (!r.u32_array(jm, "splitVertices", repeated, where) ||
      !r.check(join_split_vertices(mesh, repeated), where,
               "splitVertices do not repeat the mesh's vertices")) {
    return false;
  }
  const size_t faces = mesh.face_count();
  if (!pm.verdict.blocker) return read_closed_parts(r, jm, faces, where, pm);
  if (!read_adjacency(r, jm, mesh, where, pm.adjacency) || !read_split(r, jm, where, pm.split) ||
      !read_pieces(r, jm, faces, where, pm.pieces) ||
      !r.check(in_range(pm, faces), where, "arrays out of range")) {
    return false;
  }
  pm.proxy_reason = jm.value("proxyReason", std::string());
  if (!jm.contains("proxy")) return true;
  pm.proxy.emplace();
  return read_proxy(r, jm["proxy"], where + " proxy", *pm.proxy);
}

// The k-d options the blockers were split with.
bool read_kd_options(Reader& r, const json& e, KdSplitOptions& kd) {
  const json& j = e.contains("kd") ? e["kd"] : json();
  const bool ok = j.is_object() && j.value("maxLeafTriangles", json()).is_number_unsigned() &&
                  j.value("maxDepth", json()).is_number_unsigned() &&
                  (j.value("method", json()) == "median" || j.value("method", json()) == "sah");
  if (!r.check(ok, "SHADOWKIT_prepared", "missing or malformed kd options")) return false;
  kd.max_leaf_triangles = j["maxLeafTriangles"].get<uint32_t>();
  kd.max_depth = j["maxDepth"].get<uint32_t>();
  kd.method = j["method"] == "sah" ? KdSplitMethod::kSah : KdSplitMethod::kMedian;
  return r.check(kd.max_leaf_triangles > 0, "SHADOWKIT_prepared", "kd maxLeafTriangles is 0");
}

// The scene hierarchy (items over instances' sub-objects, BVH nodes, item order).
bool read_hierarchy(Reader& r, const json& e, size_t instance_count, Hierarchy& h) {
  const json& jh = e.contains("hierarchy") ? e["hierarchy"] : json();
  if (!r.check(jh.is_object(), "SHADOWKIT_prepared", "missing hierarchy")) return false;
  Cursor c;
  size_t n = 0;
  if (!r.array(jh, "items", 56, c, n, "hierarchy")) return false;
  h.items.resize(n);
  for (HierarchyItem& it : h.items) {
    it.instance = c.u32();
    it.sub_object = c.u32();
    it.bounds = c.bounds();
    if (!r.check(it.instance < instance_count, "hierarchy", "item names a missing instance")) {
      return false;
    }
  }
  if (!r.array(jh, "nodes", 56, c, n, "hierarchy")) return false;
  h.nodes.resize(n);
  for (BvhNode& node : h.nodes) {
    node.bounds = c.bounds();
    node.first = c.u32();
    node.count = c.u32();
  }
  if (!r.u32_array(jh, "itemOrder", h.item_order, "hierarchy")) return false;
  bool ok = all_below(h.item_order, h.items.size());
  for (const BvhNode& node : h.nodes) {
    ok = ok && (node.leaf() ? size_t{node.first} + node.count <= h.item_order.size()
                            : size_t{node.first} + 1 < h.nodes.size());
  }
  return r.check(ok, "hierarchy", "arrays out of range");
}

}  // namespace

Result<PreparedScene> read_prepared(const std::filesystem::path& path, const LoadOptions& options) {
  const std::string file = path.string();
  Result<gltf::Document> read = gltf::read_glb(path);
  if (!read) return read.error();
  const gltf::Document& doc = read.value();
  std::string checksum;
  Result<const json*> ext = prepared_extension(doc, file, checksum);
  if (!ext) return ext.error();
  const json& e = **ext;

  Result<Scene> scene = load(path, options);
  if (!scene) return scene.error();
  PreparedScene out;
  out.scene = std::move(scene).value();
  out.version = kPreparedVersion;
  out.checksum = std::stoull(checksum.substr(8), nullptr, 16);

  Reader r(doc, file);
  const json& meshes = e.contains("meshes") ? e["meshes"] : json();
  if (!r.check(meshes.is_array() && meshes.size() == out.scene.meshes.size(), "SHADOWKIT_prepared",
               "mesh list does not match the scene's " + std::to_string(out.scene.meshes.size()) +
                   " meshes")) {
    return r.error();
  }
  out.meshes.resize(meshes.size());
  Cursor c;
  size_t n = 0;
  if (!r.array(e, "meshBounds", 48, c, n, "SHADOWKIT_prepared") ||
      !r.check(n == meshes.size(), "meshBounds", "wrong count")) {
    return r.error();
  }
  for (PreparedMesh& pm : out.meshes) pm.bounds = c.bounds();
  for (size_t m = 0; m < meshes.size(); ++m) {
    const std::string where = "SHADOWKIT_prepared mesh " + std::to_string(m);
    if (!read_prepared_mesh(r, meshes[m], where, out.scene.meshes[m], out.meshes[m])) {
      return r.error();
    }
  }
  if (!read_hierarchy(r, e, out.scene.instances.size(), out.hierarchy) ||
      !read_kd_options(r, e, out.kd)) {
    return r.error();
  }
  return out;
}

std::string gltf::prepared_checksum(const json& doc, const std::vector<uint8_t>& bin) {
  return "fnv1a64:" + hex64(document_checksum(doc, bin));
}

bool is_prepared_file(const std::filesystem::path& path) {
  if (extension_of(path) != ".glb") return false;
  Result<gltf::Document> doc = gltf::read_glb(path);
  return doc && doc->json.contains("extensions") && doc->json["extensions"].is_object() &&
         doc->json["extensions"].contains(kPreparedExtension);
}

}  // namespace geom
