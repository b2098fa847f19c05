// SPDX-License-Identifier: GPL-3.0-or-later
// The irregular z-buffer's grid of lists and its CPU back end (Johnson et al. 2005, §4-§5).
// izb_common.glsl is the GL twin of the sample test here; keep the two formula for formula.
#include "izb/grid.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include "geom/error.hpp"
#include "light_view.hpp"

namespace shadow::izb {
namespace {

constexpr uint32_t kInfinityBits = 0x7F800000u;
// Slack on the sample classification, so that every pixel the resolve pass (with its own
// float rounding) calls light-facing and inside the cone gets a sample; the others are
// classified by resolve itself, so an extra sample costs only time.
constexpr float kClassifySlack = 1e-5f;

int round_to_tile(int n) {
  return std::max(kTile, (n + kTile - 1) / kTile * kTile);
}

bool less(const glm::vec3& a, const glm::vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

// The triangle's edge equations and plane, in world space relative to the light. Each edge
// is set up from its two vertices in a canonical (lexicographic) order and signed by the
// winding, so the two triangles sharing an edge evaluate exactly negated values: a ray
// through a shared edge cannot slip between them (the tests below are inclusive).
struct TriangleTest {
  glm::vec3 edge[3];
  glm::vec3 anchor[3];
  glm::vec3 normal;
  glm::vec3 a;
};

TriangleTest setup(const Light& light, const glm::vec3 v[3]) {
  TriangleTest t;
  const glm::vec3 l(light.light);
  for (int k = 0; k < 3; ++k) {
    glm::vec3 p = v[k], q = v[(k + 1) % 3];
    float sign = 1.0f;
    if (less(q, p)) {
      std::swap(p, q);
      sign = -1.0f;
    }
    if (light.light.w != 0.0f) {
      t.edge[k] = sign * glm::cross(p - l, q - l);
      t.anchor[k] = l;
    } else {
      t.edge[k] = sign * glm::cross(q - p, l);
      t.anchor[k] = p;
    }
  }
  t.normal = glm::cross(v[1] - v[0], v[2] - v[0]);
  t.a = v[0];
  return t;
}

bool inside(const TriangleTest& t, const glm::vec3& o) {
  const float e0 = glm::dot(t.edge[0], o - t.anchor[0]);
  const float e1 = glm::dot(t.edge[1], o - t.anchor[1]);
  const float e2 = glm::dot(t.edge[2], o - t.anchor[2]);
  return (e0 >= 0.0f && e1 >= 0.0f && e2 >= 0.0f) || (e0 <= 0.0f && e1 <= 0.0f && e2 <= 0.0f);
}

// Depth of the triangle's plane along the sample's ray (see izb/grid.hpp); +inf when the ray
// runs parallel to it.
float depth_along_ray(const Light& light, const TriangleTest& t, const glm::vec3& o, float zp) {
  const glm::vec3 dir = light.light.w != 0.0f ? glm::vec3(light.light) - o : glm::vec3(light.light);
  const float denom = glm::dot(t.normal, dir);
  if (denom == 0.0f) return std::numeric_limits<float>::infinity();
  const float s = glm::dot(t.normal, t.a - o) / denom;
  return light.light.w != 0.0f ? (1.0f - s) * zp : zp - s;
}

// physical_coords + tiled_index without the divisions when the physical grid is a power of
// two (as choose_grid_size makes it unless told otherwise): the hash runs once per sample in
// construct() and once per masked cell in rasterize(), where its four integer divisions
// would cost as much as the cell's edge tests.
struct Hash {
  int physical;
  int shift = -1;  // log2(physical) when a power of two

  explicit Hash(int p) : physical(p) {
    if (std::has_single_bit(static_cast<unsigned>(p)))
      shift = std::countr_zero(static_cast<unsigned>(p));
  }
  uint32_t operator()(int li, int lj) const {
    if (shift < 0) return tiled_index(physical_coords(li, lj, physical), physical);
    const int m = physical - 1;
    const glm::ivec2 p(((li + ((lj >> shift) << 3)) & m), ((lj + ((li >> shift) << 3)) & m));
    return static_cast<uint32_t>((((p.y >> 3) << (shift - 3)) + (p.x >> 3)) * 64 + (p.y & 7) * 8 +
                                 (p.x & 7));
  }
};
static_assert(kTile == 8, "Hash hard-codes 8x8 tiles");

}  // namespace

GridSize choose_grid_size(int width, int height, int logical, int physical) {
  GridSize size;
  if (logical > 0) {
    size.logical = round_to_tile(logical);
  } else {
    // About one logical cell per eye pixel, a power of two (Table 1: 1024^2 for 1.3M samples).
    const double side = std::sqrt(std::max(1.0, static_cast<double>(width) * height));
    size.logical = std::max(kTile, 1 << static_cast<int>(std::lround(std::log2(side))));
  }
  size.logical = std::min(size.logical, 8192);  // cell ids of 6 views stay in 32 bits
  size.physical = physical > 0 ? round_to_tile(physical) : round_to_tile(size.logical / 2);
  size.physical = std::min(size.physical, size.logical);
  return size;
}

float sample_depth(const Light& light, const glm::vec3& origin) {
  if (light.light.w != 0.0f) return glm::length(glm::vec3(light.light) - origin);
  return light.reference - glm::dot(origin, glm::vec3(light.light));
}

void Grid::reset(int w, int h, GridSize s, int view_count) {
  width = w;
  height = h;
  size = s;
  views = view_count;
  samples.resize(sample_count());  // construct() writes every entry
  next.resize(sample_count());
  znear.resize(sample_count());
  head.assign(static_cast<size_t>(views) * physical_cells(), kEmpty);
  mask.assign((views * logical_cells() + 31) / 32, 0u);
  bbox.assign(views, glm::ivec4(s.logical, s.logical, -1, -1));
  stats.assign(views, ViewStats{});
}

void Grid::count_cells() {
  for (int v = 0; v < views; ++v) {
    ViewStats& s = stats[v];
    s.physical_cells_used = 0;
    for (uint32_t c = 0; c < physical_cells(); ++c) {
      s.physical_cells_used += head[v * static_cast<size_t>(physical_cells()) + c] != kEmpty;
    }
    s.logical_cells_used = 0;
    const uint64_t begin = v * logical_cells(), end = begin + logical_cells();
    for (uint64_t bit = begin; bit < end;) {
      if ((bit & 31) == 0 && bit + 32 <= end) {
        s.logical_cells_used += std::popcount(mask[bit >> 5]);
        bit += 32;
      } else {
        s.logical_cells_used += (mask[bit >> 5] >> (bit & 31)) & 1u;
        ++bit;
      }
    }
  }
}

namespace {

// make_sample, also returning the sample's view and logical cell (li, lj), which construct()
// would otherwise recover from Sample::cell with three divisions.
bool classify(const Light& light, const GridSize& size, const glm::vec3& p, const glm::vec3& n,
              Sample& sample, glm::ivec3& view_cell) {
  const glm::vec3 towards = glm::vec3(light.light) - light.light.w * p;
  const float distance = glm::length(towards);
  if (!(distance > 0.0f)) return false;
  const glm::vec3 l = towards / distance;
  if (glm::dot(n, l) <= -kClassifySlack) return false;
  if (light.cos_outer > -1.5f &&
      glm::dot(-l, light.spot_direction) <= light.cos_outer - kClassifySlack)
    return false;
  const glm::vec3 o = p + n * light.offset;
  const int view = light.cube ? cube_face(o - glm::vec3(light.light)) : 0;
  const glm::vec4 clip = light.clip_from_world[view] * glm::vec4(o, 1.0f);
  if (!(clip.w > 0.0f)) return false;
  const int logical = size.logical;
  const float x = (clip.x / clip.w * 0.5f + 0.5f) * logical;
  const float y = (clip.y / clip.w * 0.5f + 0.5f) * logical;
  const int li = std::clamp(static_cast<int>(std::floor(x)), 0, logical - 1);
  const int lj = std::clamp(static_cast<int>(std::floor(y)), 0, logical - 1);
  sample.origin[0] = o.x;
  sample.origin[1] = o.y;
  sample.origin[2] = o.z;
  sample.cell = static_cast<uint32_t>(view * logical * logical + lj * logical + li);
  view_cell = glm::ivec3(view, li, lj);
  return true;
}

}  // namespace

bool make_sample(const Light& light, const GridSize& size, const glm::vec3& p, const glm::vec3& n,
                 Sample& sample) {
  glm::ivec3 view_cell;
  return classify(light, size, p, n, sample, view_cell);
}

void construct(const Light& light, std::span<const glm::vec4> position,
               std::span<const glm::vec4> normal, Grid& grid) {
  SHADOWKIT_ASSERT(position.size() == static_cast<size_t>(grid.width) * grid.height &&
                   normal.size() == position.size() && grid.samples.size() == grid.sample_count());
  std::mutex merge;
  const int logical = grid.size.logical;
  const Hash hash(grid.size.physical);
  const int tiles_x = grid.tiles_x();
  // Rows of eye-view tiles in parallel, pixel by pixel within each tile (the paper's order),
  // the pixel from the loop counters rather than sample_pixel's divisions. With Hash and the
  // mask's load first, perf samples in this step over both frames of a render: robots
  // 450 -> 345, corridor 380 -> 255.
  const int tile_rows = (grid.height + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range<int>(0, tile_rows, 2), [&](const auto& rows) {
    glm::ivec4 box[kMaxViews];
    uint64_t count[kMaxViews] = {};
    std::fill(box, box + kMaxViews, glm::ivec4(logical, logical, -1, -1));
    for (int ty = rows.begin(); ty != rows.end(); ++ty) {
      for (int tx = 0; tx < tiles_x; ++tx) {
        const uint32_t tile = static_cast<uint32_t>((ty * tiles_x + tx) * kTile * kTile);
        for (int in = 0; in < kTile * kTile; ++in) {
          const uint32_t i = tile + static_cast<uint32_t>(in);
          const int x = tx * kTile + in % kTile, y = ty * kTile + in / kTile;
          Sample& s = grid.samples[i];
          grid.znear[i] = kInfinityBits;
          const size_t g = static_cast<size_t>(y) * grid.width + x;
          glm::ivec3 vc;
          if (x >= grid.width || y >= grid.height || position[g].w == 0.0f ||
              !classify(light, grid.size, glm::vec3(position[g]), glm::vec3(normal[g]), s, vc)) {
            s.cell = kEmpty;
            continue;
          }
          const int view = vc.x, li = vc.y, lj = vc.z;
          const size_t p = view * static_cast<size_t>(grid.physical_cells()) + hash(li, lj);
          grid.next[i] = std::atomic_ref<uint32_t>(grid.head[p]).exchange(i);
          // Neighbouring pixels mostly share a cell (samples per used logical cell: cubes 5.1,
          // corridor 16.3): a plain load first saves most of the locked read-modify-writes.
          std::atomic_ref<uint32_t> word(grid.mask[s.cell >> 5]);
          const uint32_t bit = 1u << (s.cell & 31);
          if (!(word.load(std::memory_order_relaxed) & bit)) {
            word.fetch_or(bit, std::memory_order_relaxed);
          }
          box[view] =
              glm::ivec4(glm::min(glm::ivec2(box[view]), glm::ivec2(li, lj)),
                         glm::max(glm::ivec2(box[view].z, box[view].w), glm::ivec2(li, lj)));
          ++count[view];
        }
      }
    }
    std::lock_guard<std::mutex> lock(merge);
    for (int v = 0; v < grid.views; ++v) {
      glm::ivec4& b = grid.bbox[v];
      b = glm::ivec4(glm::min(glm::ivec2(b), glm::ivec2(box[v])),
                     glm::max(glm::ivec2(b.z, b.w), glm::ivec2(box[v].z, box[v].w)));
      grid.stats[v].samples += count[v];
    }
  });
}

Footprint footprint(const Light& light, int view, int logical, const glm::vec3 triangle[3]) {
  Footprint f;
  glm::vec4 clip[3];
  for (int k = 0; k < 3; ++k) clip[k] = light.clip_from_world[view] * glm::vec4(triangle[k], 1.0f);
  // Sutherland-Hodgman against w >= clip_w_min (only perspective views get a positive one);
  // the part nearer the light holds no blocker a sample's ray can meet (light_view.hpp's near
  // plane lies beyond it).
  glm::vec4 poly[4];
  int n = 0;
  const float w_min = light.clip_w_min;
  for (int k = 0; k < 3; ++k) {
    const glm::vec4& a = clip[k];
    const glm::vec4& b = clip[(k + 1) % 3];
    const float da = a.w - w_min, db = b.w - w_min;
    if (da >= 0.0f) poly[n++] = a;
    if ((da >= 0.0f) != (db >= 0.0f)) poly[n++] = a + (b - a) * (da / (da - db));
  }
  if (n < 3) return f;
  glm::vec2 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (int k = 0; k < n; ++k) {
    f.vertex[k] = (glm::vec2(poly[k]) / poly[k].w * 0.5f + 0.5f) * static_cast<float>(logical);
    lo = glm::min(lo, f.vertex[k]);
    hi = glm::max(hi, f.vertex[k]);
  }
  f.vertex_count = n;
  f.lo = lo;
  f.hi = hi;
  // Orientation from the signed area; a polygon seen edge-on covers nothing (the rays in its
  // plane run parallel to it).
  float area = 0.0f;
  for (int k = 0; k < n; ++k) {
    const glm::vec2 a = f.vertex[k], b = f.vertex[(k + 1) % n];
    area += a.x * b.y - a.y * b.x;
  }
  f.flat = area == 0.0f;
  const float sign = area > 0.0f ? 1.0f : -1.0f;
  for (int k = 0; k < n; ++k) {
    const glm::vec2 a = f.vertex[k], b = f.vertex[(k + 1) % n];
    const float ex = -sign * (b.y - a.y), ey = sign * (b.x - a.x);
    f.edge[k] = glm::vec3(ex, ey, -kCoverMargin * (std::abs(ex) + std::abs(ey)));
  }
  const glm::vec2 cell_lo = glm::floor(glm::max(lo - kCoverMargin, glm::vec2(-1.0f)));
  const glm::vec2 cell_hi = glm::floor(glm::min(hi + kCoverMargin, glm::vec2(logical + 1.0f)));
  f.cells =
      glm::ivec4(std::max(0, static_cast<int>(cell_lo.x)), std::max(0, static_cast<int>(cell_lo.y)),
                 std::min(logical - 1, static_cast<int>(cell_hi.x)),
                 std::min(logical - 1, static_cast<int>(cell_hi.y)));
  return f;
}

namespace {

// covers()'s predicates one by one, so that covered_span() evaluates exactly the same
// expressions. Each is monotonic in li for a fixed row.
bool below_hi(const Footprint& f, float x0) {
  return !(f.hi.x < x0 - kCoverMargin);
}
bool above_lo(const Footprint& f, float x0) {
  return !(f.lo.x > x0 + 1.0f + kCoverMargin);
}
bool row_overlaps(const Footprint& f, float y0) {
  return !(f.hi.y < y0 - kCoverMargin || f.lo.y > y0 + 1.0f + kCoverMargin);
}
// Separating axis of edge k: the cell corner furthest inside the edge decides.
bool edge_passes(const Footprint& f, int k, float x0, float y0) {
  const glm::vec3& e = f.edge[k];
  const float cx = e.x > 0.0f ? x0 + 1.0f : x0, cy = e.y > 0.0f ? y0 + 1.0f : y0;
  return e.x * (cx - f.vertex[k].x) + e.y * (cy - f.vertex[k].y) >= e.z;
}

// The first li in [lo, hi + 1] where `pass` (false, then true as li grows) holds, walked
// from a guess: exact whatever the guess, cheap when it is close.
template <typename Pass>
int first_passing(int lo, int hi, float guess, Pass pass) {
  int li = static_cast<int>(std::clamp(guess, static_cast<float>(lo), static_cast<float>(hi + 1)));
  while (li > lo && pass(li - 1)) --li;
  while (li <= hi && !pass(li)) ++li;
  return li;
}

}  // namespace

bool covers(const Footprint& f, int li, int lj) {
  if (f.vertex_count < 3) return false;
  const float x0 = static_cast<float>(li), y0 = static_cast<float>(lj);
  if (!below_hi(f, x0) || !above_lo(f, x0) || !row_overlaps(f, y0)) return false;
  if (f.flat) return false;
  // Separating axes: the box's (the bounds above) and each edge normal.
  for (int k = 0; k < f.vertex_count; ++k) {
    if (!edge_passes(f, k, x0, y0)) return false;
  }
  return true;
}

glm::ivec2 covered_span(const Footprint& f, int lj, int x0, int x1) {
  const float y0 = static_cast<float>(lj);
  if (f.vertex_count < 3 || f.flat || x0 > x1 || !row_overlaps(f, y0)) return {x0, x0 - 1};
  auto fx = [](int li) { return static_cast<float>(li); };
  int first = first_passing(x0, x1, std::ceil(f.lo.x - 1.0f - kCoverMargin),
                            [&](int li) { return above_lo(f, fx(li)); });
  int last = first_passing(x0, x1, std::floor(f.hi.x + kCoverMargin) + 1.0f,
                           [&](int li) { return !below_hi(f, fx(li)); }) -
             1;
  for (int k = 0; k < f.vertex_count && first <= last; ++k) {
    const glm::vec3& e = f.edge[k];
    if (e.x == 0.0f) {  // the same for every cell of the row
      if (!edge_passes(f, k, fx(first), y0)) return {x0, x0 - 1};
      continue;
    }
    // Where e.x * (cx - vx) + e.y * (cy - vy) = e.z, cx the decisive corner: only a guess,
    // first_passing makes it exact.
    const float cy = e.y > 0.0f ? y0 + 1.0f : y0;
    const float cross = f.vertex[k].x + (e.z - e.y * (cy - f.vertex[k].y)) / e.x;
    if (e.x > 0.0f) {  // passes from some li on (cx = li + 1)
      first = first_passing(first, last, std::ceil(cross - 1.0f),
                            [&](int li) { return edge_passes(f, k, fx(li), y0); });
    } else {  // passes up to some li (cx = li)
      last = first_passing(first, last, std::floor(cross) + 1.0f,
                           [&](int li) { return !edge_passes(f, k, fx(li), y0); }) -
             1;
    }
  }
  return {first, last};
}

void build_ranges(const Light& light, const Grid& grid, CellRanges& ranges) {
  const size_t heads = grid.head.size();
  ranges.offset.resize(heads + 1);
  ranges.offset[0] = 0;
  // List lengths, then their prefix sum, then the lists copied in order: a counting sort of
  // the samples by physical cell that reads only the shared layout.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, heads, 4096), [&](const auto& range) {
    for (size_t c = range.begin(); c != range.end(); ++c) {
      uint32_t n = 0;
      for (uint32_t s = grid.head[c]; s != kEmpty; s = grid.next[s]) ++n;
      ranges.offset[c + 1] = n;
    }
  });
  for (size_t c = 0; c < heads; ++c) ranges.offset[c + 1] += ranges.offset[c];
  const size_t total = ranges.offset[heads];
  ranges.element.resize(total);
  ranges.sample.resize(total);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, heads, 4096), [&](const auto& range) {
    for (size_t c = range.begin(); c != range.end(); ++c) {
      uint32_t at = ranges.offset[c];
      for (uint32_t s = grid.head[c]; s != kEmpty; s = grid.next[s], ++at) {
        const Sample& sample = grid.samples[s];
        const glm::vec3 o(sample.origin[0], sample.origin[1], sample.origin[2]);
        ranges.element[at] = {{o.x, o.y, o.z}, sample_depth(light, o), sample.cell};
        ranges.sample[at] = s;
      }
    }
  });
  ranges.live = grid.mask;
}

void rasterize(const Light& light, std::span<const glm::vec3> triangles, Grid& grid,
               CellRanges& ranges) {
  SHADOWKIT_ASSERT(triangles.size() % 3 == 0);
  SHADOWKIT_ASSERT(ranges.offset.size() == grid.head.size() + 1);
  const int logical = grid.size.logical;
  const Hash hash(grid.size.physical);
  const size_t triangle_count = triangles.size() / 3;
  constexpr float kShadowed = -std::numeric_limits<float>::infinity();
  // Locals, not members: the atomic stores below would otherwise make the compiler reload
  // them from the structs for every element.
  CellElement* const element = ranges.element.data();
  const uint32_t* const sample = ranges.sample.data();
  uint32_t* const znear = grid.znear.data();
  uint32_t* const live = ranges.live.data();
  const uint32_t* const mask = grid.mask.data();
  std::mutex merge;
  // Triangles outermost, views within: the triangle's setup is shared by the six cube faces,
  // and one pass over the triangles keeps each in cache. Grain 16, not 64: corridor's few
  // large triangles balance better over the cores (its izb cpu_ms 223 -> 184, medians of 5
  // on the loaded machine; the other scenes unchanged within noise).
  tbb::parallel_for(tbb::blocked_range<size_t>(0, triangle_count, 16), [&](const auto& range) {
    ViewStats local[kMaxViews] = {};
    for (size_t t = range.begin(); t != range.end(); ++t) {
      const glm::vec3* v = &triangles[3 * t];
      TriangleTest test;
      bool have_test = false;
      for (int view = 0; view < grid.views; ++view) {
        const glm::ivec4 box = grid.bbox[view];
        if (box.x > box.z) continue;
        const Footprint f = footprint(light, view, logical, v);
        const int x0 = std::max(f.cells.x, box.x), x1 = std::min(f.cells.z, box.z);
        const int y0 = std::max(f.cells.y, box.y), y1 = std::min(f.cells.w, box.w);
        if (f.vertex_count < 3 || f.flat || x0 > x1 || y0 > y1) continue;
        if (!have_test) test = setup(light, v), have_test = true;
        ViewStats& stats = local[view];
        const uint64_t view_base = view * grid.logical_cells();
        const uint32_t* offset =
            ranges.offset.data() + view * static_cast<size_t>(grid.physical_cells());
        for (int lj = y0; lj <= y1; ++lj) {
          // Per row, the covered cells' span, not covers() per cell: corridor's large
          // triangles cover hundreds of cells per row (perf samples in the raster step over
          // both frames of a render, covers() per cell -> span: corridor 1970 -> 870,
          // robots 1360 -> 670).
          const glm::ivec2 span = covered_span(f, lj, x0, x1);
          if (span.x > span.y) continue;
          stats.grid_fragments += static_cast<uint64_t>(span.y - span.x + 1);
          // The mask's set bits within the span, a word at a time: most covered cells hold
          // no sample (robots: 1 in 5).
          const uint64_t row = view_base + static_cast<uint64_t>(lj) * logical;
          const uint64_t first = row + span.x, last = row + span.y;
          for (uint64_t word = first >> 5; word <= last >> 5; ++word) {
            uint32_t in_span = ~0u;
            if (word == first >> 5) in_span &= ~0u << (first & 31);
            if (word == last >> 5) in_span &= ~0u >> (31 - (last & 31));
            std::atomic_ref<uint32_t> live_ref(live[word]);
            uint32_t bits = live_ref.load(std::memory_order_relaxed) & in_span;
            const int masked = std::popcount(mask[word] & in_span);
            stats.grid_fragments_masked += static_cast<uint64_t>(masked);
            stats.shadowed_cells += static_cast<uint64_t>(masked - std::popcount(bits));
            while (bits != 0) {
              const int bit_in_word = std::countr_zero(bits);
              bits &= bits - 1;
              const uint64_t bit = (word << 5) | static_cast<uint64_t>(bit_in_word);
              const uint32_t cell = static_cast<uint32_t>(bit);
              const uint32_t p = hash(static_cast<int>(bit - row), lj);
              bool any_lit = false;
              for (uint32_t s = offset[p], end = offset[p + 1]; s != end; ++s) {
                ++stats.list_visits;
                CellElement& e = element[s];
                if (e.cell != cell) continue;  // another logical cell hashed here
                // Shadow needs any blocker, so a sample found shadowed is done: with depth
                // complexity 13.8 (corridor) most tests would otherwise repeat a known answer.
                std::atomic_ref<float> zp_ref(e.zp);
                const float zp = zp_ref.load(std::memory_order_relaxed);
                if (zp == kShadowed) {
                  ++stats.shadowed_skips;
                  continue;
                }
                ++stats.edge_tests;
                const glm::vec3 o(e.origin[0], e.origin[1], e.origin[2]);
                if (!inside(test, o)) {
                  any_lit = true;
                  continue;
                }
                ++stats.sample_tests;
                const float z = depth_along_ray(light, test, o, zp);
                if (!(z > 0.0f && z < zp)) {
                  any_lit = true;
                  continue;
                }
                ++stats.depth_pass;
                // Racing threads may both get here: each stores a depth < Zp, either will do.
                std::atomic_ref<uint32_t>(znear[sample[s]])
                    .store(std::bit_cast<uint32_t>(z), std::memory_order_relaxed);
                zp_ref.store(kShadowed, std::memory_order_relaxed);
              }
              // Every sample of the cell shadowed (shadowing only grows, so a race cannot
              // make this wrong): later triangles skip the cell without walking its list.
              if (!any_lit) live_ref.fetch_and(~(1u << bit_in_word), std::memory_order_relaxed);
            }
          }
        }
      }
    }
    std::lock_guard<std::mutex> lock(merge);
    for (int view = 0; view < grid.views; ++view) {
      ViewStats& total = grid.stats[view];
      const ViewStats& l = local[view];
      total.grid_fragments += l.grid_fragments;
      total.grid_fragments_masked += l.grid_fragments_masked;
      total.list_visits += l.list_visits;
      total.edge_tests += l.edge_tests;
      total.sample_tests += l.sample_tests;
      total.depth_pass += l.depth_pass;
      total.shadowed_skips += l.shadowed_skips;
      total.shadowed_cells += l.shadowed_cells;
    }
  });
}

std::vector<uint8_t> visibility(const Light& light, const Grid& grid) {
  std::vector<uint8_t> out(static_cast<size_t>(grid.width) * grid.height, 255);
  tbb::parallel_for(tbb::blocked_range<int>(0, grid.height, 16), [&](const auto& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      for (int x = 0; x < grid.width; ++x) {
        const uint32_t i = grid.sample_index(x, y);
        const Sample& s = grid.samples[i];
        // No blocker (+inf) cannot be below Zp: skip the square root of sample_depth.
        if (s.cell == kEmpty || grid.znear[i] == kInfinityBits) continue;
        const glm::vec3 o(s.origin[0], s.origin[1], s.origin[2]);
        if (std::bit_cast<float>(grid.znear[i]) < sample_depth(light, o)) {
          out[static_cast<size_t>(y) * grid.width + x] = 0;
        }
      }
    }
  });
  return out;
}

}  // namespace shadow::izb
