// SPDX-License-Identifier: GPL-3.0-or-later
// The scene as the renderer holds it: world-space triangles on the GPU, and the blockers
// (welded world meshes with edge adjacency) that shadow volumes and shadow maps use.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "geom/adjacency.hpp"
#include "geom/error.hpp"
#include "geom/kd_split.hpp"
#include "geom/mesh.hpp"
#include "geom/prepared.hpp"
#include "geom/scene.hpp"
#include "geom/soup_volume.hpp"
#include "gl/gl.hpp"
#include "shadow/renderer.hpp"

namespace shadow {

// One vertex of the G-buffer geometry, per triangle corner.
struct SceneVertex {
  float position[4];        // world space, w = 1 (vec4 so volumes share the same vertex shader)
  float normal[3];          // geometric normal of the triangle, counter-clockwise side: the
                            // mask's facing test
  float albedo[3];          // linear: the material's base colour factor, else a palette colour
  float shading_normal[3];  // the mesh's vertex normal, world space; zero: shade with `normal`
  float uv[2];              // TEXCOORD_0
  float cutout[2];          // glTF MASK: alpha factor and cutoff; cutoff -1: never cut out
  uint32_t texture;         // base colour texture slot (0: none), sorts the draws; not read
  uint32_t closed_box;      // 1 + its valid blocker's box in GpuScene's list (0: none); not read
  uint32_t group;           // its instance, or run of an open instance's triangles: the draws
                            // split where it changes (GpuScene::draw_all); not read
};

// Where the eye stands and how far from it its near plane reaches (shadow::near_plane_reach):
// a valid blocker whose box lies farther from the eye than that shows it only front faces.
struct EyeView {
  glm::dvec3 position{0.0};
  double near_reach = 0.0;
  // The view's four side planes (world space, a x + b y + c z + d >= 0 inside), through the
  // eye: a draw whose box lies wholly outside one is not drawn. All zero: none culled.
  std::array<glm::dvec4, 4> sides{};
  // False where the frame draws both sides of every surface (Method::counts_volumes): of a
  // valid blocker whose box keeps the eye out, it still draws only the back faces at the eye's
  // silhouette, the only ones that could round nearer than the front faces (GpuScene::draw_all).
  bool culls_back_faces = true;
};

// A closed surface's triangle as the eye's facing test needs it: its outward unit normal, one
// corner's position, and its corners' ids (welded by position).
struct FacingTriangle {
  glm::vec3 normal;
  glm::vec3 corner;
  std::array<uint32_t, 3> corners;
};

// The surface programs' define (surface.glsl) for a scene without base colour textures.
inline constexpr const char* kUntexturedDefine = "UNTEXTURED";
// The surface programs' define for a scene with glTF MASK materials: the eye sees through
// their cut-outs (surface.glsl's discard_cut_out), which only such scenes pay for.
inline constexpr const char* kCutoutsDefine = "CUTOUTS";

// Attribute locations of scene.vert.
inline constexpr GLuint kAttribPosition = 0;
inline constexpr GLuint kAttribNormal = 1;
inline constexpr GLuint kAttribAlbedo = 2;
inline constexpr GLuint kAttribShadingNormal = 3;
inline constexpr GLuint kAttribUv = 4;
inline constexpr GLuint kAttribCutout = 5;

class GpuScene {
 public:
  struct Blocker {
    std::string name;
    geom::Mesh mesh;  // world space, welded by bit-identical position (same floats as drawn)
    geom::EdgeAdjacency adjacency;
    // Its edge-connected pieces (each closed), for the bound on stencil counts
    // (volume_count_bound): a convex piece's volume holds a point at most once.
    struct Piece {
      geom::Bounds box;
      bool convex = false;          // geom::is_convex of the piece alone
      std::vector<uint32_t> faces;  // face ids of `mesh`
    };
    std::vector<Piece> pieces;
    // The prepared scene's k-d split of the mesh (made with GpuScene::kd, bounds in world
    // space), for methods that split with those options; none for a closed part of another
    // mesh.
    std::optional<geom::KdSplit> split;
  };

  // Any other caster (open, non-manifold, inconsistently oriented, self-intersecting): its
  // triangles cast one by one (geom/soup_volume.hpp).
  struct Soup {
    std::string name;
    geom::Mesh mesh;  // world space, welded by bit-identical position (same floats as drawn)
    geom::SoupEdges edges;
  };

  // Uploads a prepared scene (every mesh prepared: geom::prepare_added_meshes), casting as
  // it decided; see Renderer::create. Errors: no triangles.
  static geom::Result<GpuScene> create(const geom::PreparedScene& prepared,
                                       Casters casters = Casters::kAll);

  // Draws every triangle (attributes 0-5, each base colour texture bound to unit 0 for its
  // triangles), nearest first seen from `eye` (nearest_first). Where `eye` culls back faces,
  // those of every valid blocker (closed, outward, not self-intersecting) whose box the eye
  // and its near plane keep out of are culled, as its front faces hide them; where it does not,
  // only those at the eye's silhouette are drawn (a corner shared with a front face). Every
  // other surface is drawn on both sides, a valid blocker's back faces after every front face.
  void draw_all(const EyeView& eye) const;
  // Whether any draw has a base colour texture of its own (else the shading programs skip the
  // lookup of the white one: their define kUntexturedDefine).
  bool textured() const { return textures_.size() > 1; }
  // Whether any triangle has a MASK material (kCutoutsDefine).
  bool has_cutouts() const { return cutouts_; }
  // The surface programs' defines for this scene: kUntexturedDefine, kCutoutsDefine.
  std::vector<std::string> surface_defines() const;
  // Draws every caster's triangles (attribute 0), both sides.
  void draw_casters() const;

  // The casters' triangles in drawing order, in runs of kCasterChunkTriangles (a caster's
  // triangles lie together; no run holds both closed blockers' and soups' triangles), each
  // with its world bounds: what a small light view (an adaptive shadow map's tile, a cube
  // map's face) needs of them.
  struct CasterChunk {
    GLint first = 0;  // vertex
    GLsizei count = 0;
    geom::Bounds bounds;
    bool closed = false;  // a closed blocker's triangles (else a soup's)
  };
  static constexpr size_t kCasterChunkTriangles = 256;
  std::vector<CasterChunk> caster_chunks;
  // Draws the casters' vertex runs [first[i], first[i] + count[i]) (attribute 0) at once.
  void draw_caster_runs(const std::vector<GLint>& first, const std::vector<GLsizei>& count) const;

  std::vector<Blocker> blockers;  // valid closed blockers: the silhouette path
  geom::KdSplitOptions kd;        // what Blocker::split was made with
  std::vector<Soup> soups;        // every other caster (none with Casters::kValid)
  // Every caster as a scene of world-space meshes (for rt and dsm), with the scene's
  // materials and the images of the BLEND and MASK ones (the others left empty): the face
  // materials and uvs that the meshes keep give their alpha.
  geom::Scene blocker_scene;
  geom::Bounds bounds;          // of everything
  geom::Bounds blocker_bounds;  // of every caster
  // World space: the instances that are not valid closed blockers, soups included (CC's
  // receivers besides the blockers' own surfaces).
  std::vector<geom::Mesh> receiver_meshes;
  std::vector<CasterPath> caster_paths;  // per instance drawn
  std::vector<std::string> warnings;
  size_t triangle_count = 0;

 private:
  // Uploads the base colour textures the vertices name and orders the vertices by texture
  // (stable, so a scene without textures keeps its order), one draw per texture.
  void upload_textures(const geom::Scene& scene, std::vector<SceneVertex>& vertices);

  struct Draw {
    GLint first = 0;
    GLsizei count = 0;
    size_t texture = 0;       // into textures_
    uint32_t closed_box = 0;  // SceneVertex::closed_box
    // A valid blocker's: its first triangle in facing_, its corners' count once welded.
    uint32_t facing_first = 0;
    uint32_t corner_count = 0;
  };
  // Whether the box of the draw's valid blocker keeps the eye and its near plane out (its
  // front faces hide its back faces).
  bool box_hides_back_faces(const Draw& draw, const EyeView& eye) const;
  void weld_facing(const std::vector<SceneVertex>& vertices);
  // The back faces at the eye's silhouette of every valid blocker, seen from `eye`, into
  // rim_indices_ (kept while the eye stands still), each draw's range in rim_ranges_.
  void update_rim(const glm::dvec3& eye) const;
  struct RimRange {
    GLsizei first = 0;  // index
    GLsizei count = 0;
  };
  // One call's worth of a draw_all: a draw with the faces it culls (GL_NONE: none), or (`rim`)
  // a valid blocker's back faces at the eye's silhouette.
  struct Part {
    const Draw* draw;
    GLenum culled;
    const RimRange* rim;
  };
  // The parts of draw_all from `eye`: every draw in view nearest first, then the back faces.
  std::vector<Part> parts_seen_from(const EyeView& eye) const;
  // Draws `parts` in order, consecutive ones of one texture, culling and kind as one call.
  void submit(std::span<const Part> parts) const;
  std::vector<FacingTriangle> facing_;
  mutable std::optional<glm::dvec3> rim_eye_;
  mutable gl::Buffer rim_indices_;
  mutable std::vector<RimRange> rim_ranges_;

  std::vector<geom::Bounds> closed_boxes_;  // world bounds of each valid blocker instance
  std::vector<gl::Texture> textures_;       // 0: 1x1 white
  bool cutouts_ = false;
  std::vector<Draw> draws_;
  std::vector<geom::Bounds> draw_bounds_;  // of each draw's triangles
  // nearest_first of the draws from order_eye_, kept while the eye stands still.
  mutable std::optional<glm::dvec3> order_eye_;
  mutable std::vector<size_t> order_;
  gl::Buffer vertices_;
  gl::VertexArray vao_;
  GLsizei vertex_count_ = 0;
  gl::Buffer blocker_vertices_;  // closed blockers' triangles, then the soups'
  gl::VertexArray blocker_vao_;
  GLsizei closed_vertex_count_ = 0;
  GLsizei soup_vertex_count_ = 0;
};

// The triangles of a closed, outward surface that the eye at `eye` (outside it) sees from
// behind and that share a corner with one it sees from the front: its back faces at the eye's
// silhouette, the only ones that could round nearer than its front faces. Triangles nearly
// edge-on count both ways. `corner_count`: one past the largest corner id.
std::vector<uint32_t> silhouette_back_faces(std::span<const FacingTriangle> triangles,
                                            uint32_t corner_count, const glm::dvec3& eye);

// The side planes of the view `clip_from_world` (EyeView::sides).
std::array<glm::dvec4, 4> view_sides(const glm::dmat4& clip_from_world);

// Whether `box` lies wholly outside one of `sides` (by more than a rounding of its size).
bool outside_view(const geom::Bounds& box, const std::array<glm::dvec4, 4>& sides);

// The order to draw boxes in, nearest first seen from `eye`: by the distance to each box's
// farthest corner. What stands near the eye then hides what lies behind it before that is
// shaded (the rasterizer tests depth first), and a large receiver such as a floor, reaching
// far, goes after what stands on it.
std::vector<size_t> nearest_first(std::span<const geom::Bounds> boxes, const glm::dvec3& eye);

// A VAO reading vec4 positions at location 0 from `buffer` (tightly packed).
gl::VertexArray make_position_vao(const gl::Buffer& buffer, const gl::Buffer* indices);

}  // namespace shadow
