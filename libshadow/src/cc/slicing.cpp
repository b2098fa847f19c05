// SPDX-License-Identifier: GPL-3.0-or-later
// Discrete clamping of CC shadow volumes (Lloyd et al. 2004 §3.2.2, §3.2.3).
#include "cc/slicing.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "gl/program.hpp"

namespace shadow::cc {
namespace {

// Cells per side of the light-image grid that lists the casters for the per-pixel queries.
constexpr int kGridCells = 128;
constexpr int kMaxViews = 6;  // cc_slices.comp's arrays

// §3.2.3's enlarged bounds. A pixel within this many pixels of a slice boundary marks the
// slices on both sides, so that a clamping plane keeps that far from every shadowed pixel
// (measured: with 1.5, one wrong pixel at an occupied slice's edge on robots, directional).
constexpr double kSliceMarginPixels = 4.0;
// Each caster's light rectangle grows by this fraction of the window (float round-off of
// the positions read back from the G-buffer).
constexpr double kRectMargin = 1e-3;

}  // namespace

Slicing make_slicing(const glm::dmat4& clip_from_world, const glm::dvec4 light_world,
                     const int count) {
  Slicing out;
  out.count = std::max(count, 1);
  const glm::dvec4 c = clip_from_world * light_world;
  // Shadows run across the image away from the light's image (or, for a light behind the
  // eye, from its vanishing point): the strips are perpendicular to that direction.
  glm::dvec2 dir(c.x, c.y);
  if (std::abs(c.w) > 1e-12) dir /= c.w;
  const double length = glm::length(dir);
  out.direction = length > 1e-9 ? dir / length : glm::dvec2(1.0, 0.0);
  const double extent = std::abs(out.direction.x) + std::abs(out.direction.y);
  out.s0 = -extent;
  out.ds = 2.0 * extent / out.count;
  const glm::dmat4 world_from_clip_planes = glm::transpose(clip_from_world);
  for (int k = 0; k <= out.count; ++k) {
    // Clip plane dot(direction, xy) - s w = 0: it holds the eye (clip x = y = w = 0).
    const double s = out.s0 + k * out.ds;
    const glm::dvec4 plane =
        world_from_clip_planes * glm::dvec4(out.direction.x, out.direction.y, 0.0, -s);
    out.planes.push_back(plane / glm::length(glm::dvec3(plane)));  // unit normal
  }
  return out;
}

Wedge occupied_wedge(const Slicing& slicing, std::span<const uint8_t> flags) {
  Wedge out;
  int first = -1, last = -1;
  for (int k = 0; k < slicing.count; ++k) {
    if (!flags[static_cast<size_t>(k)]) continue;
    if (first < 0) first = k;
    last = k;
  }
  if (first < 0) return out;
  // Slices [first, last] in front of the eye: dot(P_first, x) >= 0 and dot(P_last+1, x) <= 0
  // (together they imply clip w >= 0). The frustum's own sides need no plane.
  if (first > 0) out.planes[out.count++] = slicing.planes[static_cast<size_t>(first)];
  if (last < slicing.count - 1)
    out.planes[out.count++] = -slicing.planes[static_cast<size_t>(last) + 1];
  return out;
}

void SliceQueries::prepare(size_t caster_count, int slices) {
  caster_count_ = caster_count;
  slices_ = std::max(slices, 1);
  const size_t n = std::max<size_t>(caster_count, 1);
  regions_ = gl::make_buffer(nullptr, 2 * n * sizeof(glm::vec4));
  flags_ = gl::make_buffer(nullptr, n * static_cast<size_t>(slices_) * sizeof(uint32_t));
}

geom::Result<std::vector<uint8_t>> SliceQueries::occupied(FrameContext& ctx, const Slicing& slicing,
                                                          const SliceQuery& query) {
  const size_t k = static_cast<size_t>(slices_);
  std::vector<uint8_t> out(caster_count_ * k, 0);
  auto program = ctx.programs.get({{GL_COMPUTE_SHADER, "cc_slices.comp"}});
  if (!program) return program.error();
  const int view_count = static_cast<int>(query.views.size());
  if (view_count < 1 || view_count > kMaxViews) {
    return geom::Error{.code = geom::ErrorCode::kUnsupported,
                       .message = "cc: slice queries take 1 to 6 light views"};
  }
  const bool perspective = query.views[0].projection == geom::LightProjection::kPerspective;
  // One margin for all views (their windows differ only for a spot's or a point's frusta).
  const geom::Rect& w = query.views[0].window;
  const double rect_margin =
      kRectMargin * std::max(double(w.max_x) - w.min_x, double(w.max_y) - w.min_y);
  // Each candidate's region: its light rectangle and depths zmin..far in its view, and,
  // grown by twice the shader's margins, the rectangle it is listed under in that view's
  // grid.
  std::vector<glm::vec4> regions(2 * caster_count_);
  std::vector<std::vector<uint32_t>> items(view_count);
  std::vector<std::vector<geom::Rect>> listed(view_count);
  for (uint32_t i = 0; i < caster_count_; ++i) {
    if (!query.candidates[i]) continue;
    const int v = query.view_of.empty() ? 0 : query.view_of[i];
    const geom::LightSpaceBox& b = query.light_boxes[i];
    const double far = std::max(query.far_depths[i], b.zmax);
    regions[2 * i] = glm::vec4(b.rect.min_x, b.rect.min_y, b.rect.max_x, b.rect.max_y);
    regions[2 * i + 1] = glm::vec4(static_cast<float>(b.zmin), static_cast<float>(far), 0.0f, 0.0f);
    items[v].push_back(i);
    listed[v].push_back({static_cast<float>(b.rect.min_x - 2.0 * rect_margin),
                         static_cast<float>(b.rect.min_y - 2.0 * rect_margin),
                         static_cast<float>(b.rect.max_x + 2.0 * rect_margin),
                         static_cast<float>(b.rect.max_y + 2.0 * rect_margin)});
  }
  // Per view, a grid (CSR over view * cells + cell: cell_start, cell_items) over where most
  // of its rectangles lie: from the 2nd percentile of their low sides to the 98th of their
  // high ones. Rectangles reaching past it are listed in its border cells, and points past
  // it look there (cc_slices.comp clamps the cell), so nothing is lost; a caster near the
  // light's plane has a huge rectangle, and a grid over all of them would list every
  // caster in a few cells.
  const int g = kGridCells;
  const size_t cells = static_cast<size_t>(g) * g;
  std::vector<uint32_t> start(cells * view_count + 1, 0);
  std::vector<glm::vec4> grids(kMaxViews, glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
  // In doubles first: a rectangle near the light's plane reaches far beyond int.
  auto cell = [](double f) {
    return static_cast<int>(std::clamp(std::floor(f), 0.0, static_cast<double>(kGridCells - 1)));
  };
  auto for_cells = [&](int v, const geom::Rect& r, auto&& visit) {
    const glm::vec4& grid = grids[v];
    const int x0 = cell((r.min_x - grid.x) / grid.z), x1 = cell((r.max_x - grid.x) / grid.z);
    const int y0 = cell((r.min_y - grid.y) / grid.w), y1 = cell((r.max_y - grid.y) / grid.w);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) visit(cells * v + static_cast<size_t>(y) * g + x);
    }
  };
  bool any = false;
  for (int v = 0; v < view_count; ++v) {
    if (listed[v].empty()) continue;
    any = true;
    auto quantile = [&](auto side, double q) {
      std::vector<float> values;
      values.reserve(listed[v].size());
      for (const geom::Rect& r : listed[v]) values.push_back(side(r));
      const size_t at =
          std::min(values.size() - 1, static_cast<size_t>(q * (values.size() - 1) + 0.5));
      std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(at),
                       values.end());
      return values[at];
    };
    geom::Rect all{quantile([](const geom::Rect& r) { return r.min_x; }, 0.02),
                   quantile([](const geom::Rect& r) { return r.min_y; }, 0.02),
                   quantile([](const geom::Rect& r) { return r.max_x; }, 0.98),
                   quantile([](const geom::Rect& r) { return r.max_y; }, 0.98)};
    if (!(all.min_x < all.max_x) || !(all.min_y < all.max_y)) {
      all = {all.min_x, all.min_y, all.min_x + 1.0f, all.min_y + 1.0f};
    }
    grids[v] = glm::vec4(all.min_x, all.min_y,
                         static_cast<float>(std::max(double(all.max_x) - all.min_x, 1e-9) / g),
                         static_cast<float>(std::max(double(all.max_y) - all.min_y, 1e-9) / g));
    for (const geom::Rect& r : listed[v]) for_cells(v, r, [&](size_t c) { ++start[c + 1]; });
  }
  if (!any) return out;
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<uint32_t> cell_items(start.back());
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (int v = 0; v < view_count; ++v) {
      for (size_t j = 0; j < items[v].size(); ++j) {
        for_cells(v, listed[v][j], [&](size_t c) { cell_items[fill[c]++] = items[v][j]; });
      }
    }
  }
  gl::Buffer cell_start = gl::make_buffer(start.data(), start.size() * sizeof(uint32_t));
  gl::Buffer cell_list = gl::make_buffer(cell_items.data(), cell_items.size() * sizeof(uint32_t));
  glNamedBufferSubData(regions_.id(), 0,
                       static_cast<GLsizeiptr>(regions.size() * sizeof(glm::vec4)), regions.data());
  const uint32_t zero = 0;
  glClearNamedBufferData(flags_.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);

  const gl::Program& p = **program;
  glUseProgram(p.id());
  glUniform2i(glGetUniformLocation(p.id(), "u_view_size"), ctx.width(), ctx.height());
  glUniform2f(glGetUniformLocation(p.id(), "u_direction"), static_cast<float>(slicing.direction.x),
              static_cast<float>(slicing.direction.y));
  glUniform2f(glGetUniformLocation(p.id(), "u_margin"), static_cast<float>(rect_margin),
              static_cast<float>(query.depth_margin));
  gl::set_uniform(p, "u_grid_cells", g);
  gl::set_uniform(p, "u_s0", static_cast<float>(slicing.s0));
  gl::set_uniform(p, "u_ds", static_cast<float>(slicing.ds));
  const double pixel = 2.0 / std::min(ctx.width(), ctx.height());
  gl::set_uniform(p, "u_eps", static_cast<float>(kSliceMarginPixels * pixel));
  gl::set_uniform(p, "u_slices", slices_);
  gl::set_uniform(p, "u_orthographic", perspective ? 0 : 1);
  gl::set_uniform(p, "u_views", view_count);
  std::vector<glm::vec3> origin(kMaxViews), u(kMaxViews), v(kMaxViews), axis(kMaxViews);
  for (int i = 0; i < view_count; ++i) {
    origin[i] = glm::vec3(query.views[i].origin);
    u[i] = glm::vec3(query.views[i].u);
    v[i] = glm::vec3(query.views[i].v);
    axis[i] = glm::vec3(query.views[i].axis);
  }
  glUniform3fv(glGetUniformLocation(p.id(), "u_origin"), kMaxViews, &origin[0].x);
  glUniform3fv(glGetUniformLocation(p.id(), "u_u"), kMaxViews, &u[0].x);
  glUniform3fv(glGetUniformLocation(p.id(), "u_v"), kMaxViews, &v[0].x);
  glUniform3fv(glGetUniformLocation(p.id(), "u_axis"), kMaxViews, &axis[0].x);
  glUniform4fv(glGetUniformLocation(p.id(), "u_grid"), kMaxViews, &grids[0].x);
  glUniform4f(glGetUniformLocation(p.id(), "u_light"), static_cast<float>(ctx.light_world.x),
              static_cast<float>(ctx.light_world.y), static_cast<float>(ctx.light_world.z),
              static_cast<float>(ctx.light_world.w));
  glBindTextureUnit(0, ctx.targets.position.id());
  glBindTextureUnit(1, ctx.targets.normal.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, cell_start.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, cell_list.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, flags_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, regions_.id());
  ctx.timer.begin("cc_slice_queries");
  glDispatchCompute(static_cast<GLuint>((ctx.width() + 7) / 8),
                    static_cast<GLuint>((ctx.height() + 7) / 8), 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<uint32_t> flags(out.size());
  glGetNamedBufferSubData(flags_.id(), 0, static_cast<GLsizeiptr>(flags.size() * sizeof(uint32_t)),
                          flags.data());
  ctx.timer.end();
  for (size_t i = 0; i < flags.size(); ++i) out[i] = flags[i] != 0;
  return out;
}

}  // namespace shadow::cc
