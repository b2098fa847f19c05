// SPDX-License-Identifier: GPL-3.0-or-later
#include "volumes/buffers.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include <glm/matrix.hpp>

#include "eye_depth.hpp"
#include "geom/shadow_volume.hpp"
#include "geom/silhouette.hpp"
#include "geom/soup_volume.hpp"
#include "light_view.hpp"

namespace shadow {

VolumeBuffers build_volume_buffers(const GpuScene& scene, glm::dvec4 light_world) {
  const size_t n = scene.blockers.size();
  std::vector<geom::VolumeGeometry> parts(n);
  // Blockers are world-space meshes, so the light needs no per-object transform.
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    const GpuScene::Blocker& b = scene.blockers[i];
    geom::SilhouetteEdges silhouette = geom::find_silhouette(b.mesh, b.adjacency, light_world);
    parts[i] = geom::build_shadow_volume(
        b.mesh, b.adjacency, silhouette, light_world,
        geom::volume_end(geom::compute_bounds(b.mesh), scene.bounds, light_world));
  });
  std::vector<glm::vec4> positions;
  std::vector<uint32_t> sides, caps;
  for (const geom::VolumeGeometry& part : parts) append_volume(part, positions, sides, caps);
  for (const geom::VolumeGeometry& part : build_soup_volumes(scene, light_world)) {
    append_volume(part, positions, sides, caps);
  }
  return upload_volume_buffers(positions, std::move(sides), caps);
}

const VolumeBuffers& VolumeBufferCache::get(const FrameContext& ctx, Stats& stats) {
  const auto start = std::chrono::steady_clock::now();
  if (!light_ || !same_shadow_light(*light_, ctx.frame.light)) {
    buffers_ = build_volume_buffers(ctx.scene, ctx.light_world);
    light_ = ctx.frame.light;
  }
  stats.cpu_ms.emplace_back(
      "volume_geometry",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  return buffers_;
}

std::vector<geom::VolumeGeometry> build_soup_volumes(const GpuScene& scene,
                                                     glm::dvec4 light_world) {
  std::vector<geom::VolumeGeometry> parts(scene.soups.size());
  tbb::parallel_for(size_t{0}, parts.size(), [&](size_t i) {
    const GpuScene::Soup& soup = scene.soups[i];
    parts[i] = geom::build_soup_shadow_volume(
        soup.mesh, soup.edges, light_world,
        geom::volume_end(geom::compute_bounds(soup.mesh), scene.bounds, light_world));
  });
  return parts;
}

void append_volume(const geom::VolumeGeometry& part, std::vector<glm::vec4>& positions,
                   std::vector<uint32_t>& sides, std::vector<uint32_t>& caps) {
  const uint32_t base = static_cast<uint32_t>(positions.size());
  positions.insert(positions.end(), part.positions.begin(), part.positions.end());
  for (uint32_t i : part.side_indices) sides.push_back(base + i);
  for (uint32_t i : part.front_cap_indices) caps.push_back(base + i);
  for (uint32_t i : part.back_cap_indices) caps.push_back(base + i);
}

VolumeBuffers upload_volume_buffers(const std::vector<glm::vec4>& positions,
                                    std::vector<uint32_t> sides, const std::vector<uint32_t>& caps,
                                    const std::vector<uint32_t>& zpass) {
  VolumeBuffers out;
  out.side_index_count = static_cast<GLsizei>(sides.size());
  out.cap_index_count = static_cast<GLsizei>(caps.size());
  out.zpass_index_count = static_cast<GLsizei>(zpass.size());
  sides.insert(sides.end(), caps.begin(), caps.end());
  sides.insert(sides.end(), zpass.begin(), zpass.end());
  out.positions = gl::make_buffer(positions.data(), positions.size() * sizeof(glm::vec4));
  out.indices = gl::make_buffer(sides.data(), sides.size() * sizeof(uint32_t));
  out.vao = make_position_vao(out.positions, &out.indices);
  return out;
}

namespace {

constexpr int kBoundGrid = 256;  // cells per side of each light view (volume_count_bound)

// One layer of a caster's volume on a point's ray to the light: points whose convex hull
// holds that part of the caster, which the ray crosses at most once.
using Layer = std::vector<glm::dvec3>;

// The grid cell of a normalized device coordinate, clamped to the grid.
int grid_cell(double ndc) {
  return std::clamp(static_cast<int>(std::floor((ndc + 1.0) * 0.5 * kBoundGrid)), 0,
                    kBoundGrid - 1);
}

// Per grid row, kBoundGrid + 1 differences (a row's count at x is the sum up to x), and a
// count for every cell.
struct LayerGrid {
  std::vector<int64_t> rows =
      std::vector<int64_t>(static_cast<size_t>(kBoundGrid) * (kBoundGrid + 1));
  int64_t everywhere = 0;

  void add_span(int y, int x0, int x1, int64_t weight = 1) {
    int64_t* row = &rows[static_cast<size_t>(y) * (kBoundGrid + 1)];
    row[x0] += weight;
    row[x1 + 1] -= weight;
  }
};

// The x extent of segment ab within the band ya <= y <= yb, merged into [lo, hi].
void band_extent(const glm::dvec2& a, const glm::dvec2& b, double ya, double yb, double& lo,
                 double& hi) {
  double t0 = 0.0, t1 = 1.0;
  if (a.y == b.y) {
    if (a.y < ya || a.y > yb) return;
  } else {
    t0 = (ya - a.y) / (b.y - a.y);
    t1 = (yb - a.y) / (b.y - a.y);
    if (t0 > t1) std::swap(t0, t1);
    t0 = std::max(t0, 0.0);
    t1 = std::min(t1, 1.0);
    if (t0 > t1) return;
  }
  const double x0 = a.x + t0 * (b.x - a.x), x1 = a.x + t1 * (b.x - a.x);
  lo = std::min({lo, x0, x1});
  hi = std::max({hi, x0, x1});
}

// The convex hull of `points`, counter-clockwise (Andrew's monotone chain).
std::vector<glm::dvec2> convex_hull(std::vector<glm::dvec2> points) {
  std::sort(points.begin(), points.end(), [](const glm::dvec2& a, const glm::dvec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  if (points.size() < 3) return points;
  auto cross = [](const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::vector<glm::dvec2> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

// Adds one to every cell that the image of the layer's convex hull touches in one light view:
// per row, the extent of the hull's edges in the row's band. A layer reaching behind a
// perspective view's light plane touches every cell: its points no longer bound its image.
void add_layer(const glm::dmat4& clip_from_world, const Layer& layer, LayerGrid& grid) {
  std::vector<glm::dvec2> image;
  size_t behind = 0;
  for (const glm::dvec3& p : layer) {
    const glm::dvec4 c = clip_from_world * glm::dvec4(p, 1.0);
    if (c.w <= 0.0) {
      ++behind;
    } else {
      image.emplace_back(glm::dvec2(c) / c.w);
    }
  }
  if (behind == layer.size()) return;
  if (behind > 0) {
    ++grid.everywhere;
    return;
  }
  double lo_y = 1e300, hi_y = -1e300;
  for (const glm::dvec2& q : image) lo_y = std::min(lo_y, q.y), hi_y = std::max(hi_y, q.y);
  if (hi_y < -1.0 || lo_y > 1.0) return;
  const std::vector<glm::dvec2> hull = convex_hull(std::move(image));
  constexpr double kSlack = 1e-9;  // a point on a band's edge belongs to both rows
  for (int y = grid_cell(lo_y); y <= grid_cell(hi_y); ++y) {
    const double ya = -1.0 + 2.0 * y / kBoundGrid - kSlack;
    const double yb = -1.0 + 2.0 * (y + 1) / kBoundGrid + kSlack;
    double lo = 1e300, hi = -1e300;
    for (size_t i = 0; i < hull.size(); ++i) {
      band_extent(hull[i], hull[(i + 1) % hull.size()], ya, yb, lo, hi);
    }
    if (lo > hi || hi < -1.0 || lo > 1.0) continue;
    grid.add_span(y, grid_cell(lo), grid_cell(hi));
  }
}

// The edges that bound a set of triangles counter-clockwise in the light's views (lit, or
// turned to face the light), each with its multiplicity, directed as the triangles run.
struct BoundaryEdges {
  std::vector<glm::dvec3> from, to;
  std::vector<int64_t> multiplicity;

  void add(const glm::dvec3& a, const glm::dvec3& b, int64_t k) {
    from.push_back(a);
    to.push_back(b);
    multiplicity.push_back(k);
  }
};

// What one caster adds to the bound. A volume holds a point once per light-facing triangle
// of a non-convex caster that the point's ray crosses, at most once per such triangle whose
// light image covers the point's; being counter-clockwise there, their number at an image
// point is the winding number of their boundary (a dense surface's inner edges cancel,
// so this stays near the depth complexity where a layer per triangle would not). Per cell:
// the winding number at its centre plus the multiplicity of every boundary edge touching the
// cell (each changes it by that much within). That needs every vertex in front of a view's
// light plane; other views take the triangles as layers of their own.
struct CasterBound {
  std::vector<Layer> convex;     // a layer per convex piece
  BoundaryEdges boundary;        // of the other light-facing triangles
  std::vector<Layer> triangles;  // the same triangles, for views the boundary cannot serve
  const geom::Mesh* mesh = nullptr;
};

Layer triangle_layer(const geom::Mesh& mesh, size_t f) {
  return {mesh.positions[mesh.indices[3 * f]], mesh.positions[mesh.indices[3 * f + 1]],
          mesh.positions[mesh.indices[3 * f + 2]]};
}

// A blocker: its convex pieces as layers, the lit faces of the others by their silhouette
// (which runs against the lit faces: geom/silhouette.hpp).
CasterBound blocker_bound(const GpuScene::Blocker& blocker, glm::dvec4 light_world) {
  const geom::Mesh& mesh = blocker.mesh;
  CasterBound out{.mesh = &mesh};
  std::vector<uint8_t> convex(mesh.face_count(), 0);
  bool all_convex = true;
  for (const GpuScene::Blocker::Piece& piece : blocker.pieces) {
    all_convex &= piece.convex;
    if (!piece.convex) continue;
    std::vector<uint32_t> vertices;
    for (uint32_t f : piece.faces) {
      convex[f] = 1;
      for (int k = 0; k < 3; ++k) vertices.push_back(mesh.indices[3 * f + k]);
    }
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    Layer& points = out.convex.emplace_back();
    for (uint32_t v : vertices) points.push_back(mesh.positions[v]);
  }
  if (all_convex) return out;
  const geom::SilhouetteEdges silhouette =
      geom::find_silhouette(mesh, blocker.adjacency, light_world);
  for (const geom::SilhouetteEdge& e : silhouette.edges) {
    if (convex[blocker.adjacency.edges[e.edge].face0]) continue;
    out.boundary.add(mesh.positions[e.v1], mesh.positions[e.v0], 1);
  }
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    if (!convex[f] && silhouette.light_facing[f]) out.triangles.push_back(triangle_layer(mesh, f));
  }
  return out;
}

// A soup: its triangles turned to the light, bounded by its side edges (soup_volume.hpp).
CasterBound soup_bound(const GpuScene::Soup& soup, glm::dvec4 light_world) {
  const geom::Mesh& mesh = soup.mesh;
  CasterBound out{.mesh = &mesh};
  const std::vector<int8_t> turn = geom::turn_faces_to_light(mesh, light_world);
  for (size_t e = 0; e < soup.edges.edge_count(); ++e) {
    const int m = geom::edge_multiplicity(soup.edges, turn, e);
    if (m == 0) continue;
    const glm::dvec3& a = mesh.positions[soup.edges.v0[e]];
    const glm::dvec3& b = mesh.positions[soup.edges.v1[e]];
    out.boundary.add(m > 0 ? a : b, m > 0 ? b : a, std::abs(m));
  }
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    if (turn[f] != 0) out.triangles.push_back(triangle_layer(mesh, f));
  }
  return out;
}

// The winding number of `boundary` at every cell centre, and its slack, added to one view.
void add_boundary(const glm::dmat4& clip_from_world, const BoundaryEdges& boundary,
                  LayerGrid& grid) {
  auto image = [&](const glm::dvec3& p) {
    const glm::dvec4 c = clip_from_world * glm::dvec4(p, 1.0);
    return glm::dvec2(c) / c.w;
  };
  constexpr double kSlack = 1e-9;
  for (size_t i = 0; i < boundary.from.size(); ++i) {
    const glm::dvec2 a = image(boundary.from[i]), b = image(boundary.to[i]);
    const int64_t k = boundary.multiplicity[i];
    // An edge crossing a row of centres counts for the cells left of the crossing, +k going
    // up, -k going down (half-open in y, so that a shared vertex counts once).
    const double lo = std::min(a.y, b.y), hi = std::max(a.y, b.y);
    for (int y = grid_cell(lo); y <= grid_cell(hi); ++y) {
      const double yc = -1.0 + 2.0 * (y + 0.5) / kBoundGrid;
      if (!(yc >= lo && yc < hi)) continue;
      const double x = a.x + (yc - a.y) / (b.y - a.y) * (b.x - a.x);
      // The cells whose centre -1 + 2 (c + 0.5) / n lies left of x.
      const int end = std::clamp(static_cast<int>(std::ceil((x + 1.0) * 0.5 * kBoundGrid - 0.5)), 0,
                                 kBoundGrid);
      if (end > 0) grid.add_span(y, 0, end - 1, b.y > a.y ? k : -k);
    }
    if (hi < -1.0 || lo > 1.0) continue;
    for (int y = grid_cell(lo); y <= grid_cell(hi); ++y) {
      const double ya = -1.0 + 2.0 * y / kBoundGrid - kSlack;
      const double yb = -1.0 + 2.0 * (y + 1) / kBoundGrid + kSlack;
      double x0 = 1e300, x1 = -1e300;
      band_extent(a, b, ya, yb, x0, x1);
      if (x0 > x1 || x1 < -1.0 || x0 > 1.0) continue;
      grid.add_span(y, grid_cell(x0), grid_cell(x1), k);
    }
  }
}

void add_caster(const glm::dmat4& clip_from_world, const CasterBound& caster, LayerGrid& grid) {
  for (const Layer& layer : caster.convex) add_layer(clip_from_world, layer, grid);
  if (caster.triangles.empty()) return;
  const bool in_front = std::all_of(
      caster.mesh->positions.begin(), caster.mesh->positions.end(),
      [&](const glm::dvec3& p) { return (clip_from_world * glm::dvec4(p, 1.0)).w > 0.0; });
  if (in_front) {
    add_boundary(clip_from_world, caster.boundary, grid);
  } else {
    for (const Layer& layer : caster.triangles) add_layer(clip_from_world, layer, grid);
  }
}

}  // namespace

uint64_t volume_count_bound(const GpuScene& scene, const geom::Light& light,
                            glm::dvec4 light_world) {
  const size_t closed = scene.blockers.size();
  std::vector<CasterBound> casters(closed + scene.soups.size());
  tbb::parallel_for(size_t{0}, casters.size(), [&](size_t i) {
    casters[i] = i < closed ? blocker_bound(scene.blockers[i], light_world)
                            : soup_bound(scene.soups[i - closed], light_world);
  });
  const LightViews views = light_views(light, scene.bounds, scene.blocker_bounds);
  uint64_t bound = 0;
  for (const glm::dmat4& clip_from_world : views.clip_from_world) {
    LayerGrid grid;
    for (const CasterBound& caster : casters) add_caster(clip_from_world, caster, grid);
    for (int y = 0; y < kBoundGrid; ++y) {
      int64_t count = grid.everywhere;
      for (int x = 0; x < kBoundGrid; ++x) {
        count += grid.rows[static_cast<size_t>(y) * (kBoundGrid + 1) + x];
        bound = std::max(bound, static_cast<uint64_t>(std::max<int64_t>(count, 0)));
      }
    }
  }
  return bound;
}

bool needs_wide_count(const FrameContext& ctx, uint64_t range, Stats& stats,
                      CountBoundCache& cache) {
  const auto start = std::chrono::steady_clock::now();
  if (!cache.light || !same_shadow_light(*cache.light, ctx.frame.light)) {
    cache.bound = volume_count_bound(ctx.scene, ctx.frame.light, ctx.light_world);
    cache.light = ctx.frame.light;
  }
  const uint64_t bound = cache.bound;
  const bool wide = bound >= range;
  stats.cpu_ms.emplace_back(
      "count_bound",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  stats.extra.emplace_back("volume_count_bound", static_cast<double>(bound));
  stats.extra.emplace_back("stencil_wide", wide ? 1.0 : 0.0);
  return wide;
}

geom::Status count_volumes_wide(FrameContext& ctx, std::span<const WideDraw> draws,
                                const WidePasses& passes) {
  auto counting = ctx.programs.get(
      {{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "stencil_volume.frag"}},
      {"WIDE_COUNT"});
  if (!counting) return counting.error();
  auto marking = ctx.programs.get(
      {{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "stencil_volume.frag"}},
      {"WIDE_MARK"});
  if (!marking) return marking.error();
  ctx.bind_gbuffer_for_stencil();
  ctx.clear_and_bind_counts();
  glUseProgram((*counting)->id());
  gl::set_uniform(**counting, "u_clip_from_world", ctx.clip_from_world);
  for (const WideDraw& d : draws) {
    apply(d.zfail ? passes.zfail : passes.zpass);
    gl::set_uniform(**counting, "u_front", d.zfail ? -1 : 1);  // both faces, opposite signs
    d.draw();
  }
  glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
  glUseProgram((*marking)->id());
  apply(passes.mark);
  glBindVertexArray(ctx.targets.empty.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  return {};
}

namespace {

void draw_range(GLsizei count, size_t first) {
  glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT,
                 reinterpret_cast<const void*>(first * sizeof(uint32_t)));
}

}  // namespace

void draw_volume_buffers(const VolumeBuffers& volumes, bool caps) {
  const GLsizei count = volumes.side_index_count + (caps ? volumes.cap_index_count : 0);
  if (count == 0) return;
  glBindVertexArray(volumes.vao.id());
  draw_range(count, 0);
}

void draw_zpass_volume_buffers(const VolumeBuffers& volumes) {
  if (volumes.zpass_index_count == 0) return;
  const size_t first = static_cast<size_t>(volumes.side_index_count + volumes.cap_index_count);
  glBindVertexArray(volumes.vao.id());
  draw_range(volumes.zpass_index_count, first);
}

geom::Result<VolumeCounts> count_volume_fragments(FrameContext& ctx, const VolumeBuffers& volumes,
                                                  bool caps) {
  VolumeCounts counts;
  // Every fragment, then those in front of the visible surface; the same two for the
  // z-pass group alone, when it has any.
  const bool zpass = volumes.zpass_index_count > 0;
  for (int pass = 0; pass < (zpass ? 4 : 2); ++pass) {
    const bool depth_test = pass % 2 == 1;
    const bool zpass_only = pass >= 2;
    std::vector<std::string> defines = {"COUNT"};
    if (depth_test) defines.push_back("COUNT_EARLY_DEPTH");
    auto program = ctx.programs.get(
        {{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "stencil_volume.frag"}}, defines);
    if (!program) return program.error();
    ctx.bind_gbuffer_for_stencil();
    ctx.clear_and_bind_counts();
    apply(depth_test ? kCountFragmentsInFront : kCountFragments);
    glUseProgram((*program)->id());
    gl::set_uniform(**program, "u_clip_from_world", ctx.clip_from_world);
    if (!zpass_only) draw_volume_buffers(volumes, caps);
    draw_zpass_volume_buffers(volumes);
    std::vector<uint32_t> per_pixel = ctx.read_counts();
    uint64_t sum = 0, covered = 0;
    for (uint32_t c : per_pixel) {
      sum += c;
      covered += c != 0 ? 1 : 0;
    }
    switch (pass) {
      case 0:
        counts.fragments = sum;
        counts.pixels = covered;
        counts.per_pixel = std::move(per_pixel);
        break;
      case 1:
        counts.depth_pass = sum;
        break;
      case 2:
        counts.zpass_fragments = sum;
        break;
      default:
        counts.zpass_depth_pass = sum;
        break;
    }
  }
  return counts;
}

}  // namespace shadow
