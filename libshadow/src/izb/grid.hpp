// SPDX-License-Identifier: GPL-3.0-or-later
// The irregular z-buffer's data structure (Johnson et al. 2005, §5, Figure 9) and its CPU back
// end. One layout, filled by either back end (the GL compute shaders izb_*.comp mirror these
// structs in std430) and read by the tests:
//   samples[i]      the eye-view sample of pixel i, or cell == kEmpty; i numbers the pixels
//                   in 8x8 eye-view tiles (sample_index), as the paper processes them, so
//                   that a cell's list stays within a few cache lines
//   next[i]         the next sample of the same physical cell's list, kEmpty ends it
//   head[view][c]   the first sample of physical cell c (tiled memory order), kEmpty if none
//   mask[view]      one bit per logical cell: set when a sample projects into it (the
//                   paper's stencil mask of empty cells)
//   bbox[view]      the logical cells holding samples (the paper's viewport clip)
//   znear[i]        nearest blocker depth along the sample's light ray (the CPU back end:
//                   the first one found, see rasterize), +inf if none; kept
//                   as float bits (uint) so both back ends can atomic-min it: positive
//                   floats order like their bit patterns
// Depths are measured along the ray from the sample toward the light, not in window depth:
// the sample's origin is moved off its surface by the same normal offset as rt's shadow
// rays, and a blocker counts when the ray meets it strictly between origin and light. That
// keeps the sample's own triangle out robustly without a depth bias (see depth_along_ray).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace shadow::izb {

inline constexpr uint32_t kEmpty = 0xFFFFFFFFu;
// Physical cells are stored in kTile x kTile tiles, each contiguous in memory (the paper
// tiles the physical grid after McCormack et al. 1998); the hash keeps such tiles intact.
inline constexpr int kTile = 8;
inline constexpr int kMaxViews = 6;

// Cells per side of the square logical and physical grids.
struct GridSize {
  int logical = 0;
  int physical = 0;
};

// 0 picks automatically: the logical grid near one cell per eye pixel (the paper: 1024^2 for
// 1280x1024), the physical grid half of it per side. Results are multiples of kTile with
// logical >= physical.
GridSize choose_grid_size(int width, int height, int logical, int physical);

// The paper's tile-preserving hash from logical cell (li, lj) to physical cell (pi, pj). The
// OCR of §5 reads
//   pgrid_i = (lgrid_i + floor(lgrid_j / pgrid_height) * tile_width) % pgrid_width
//   pgrid_j = (lgrid_j + floor(lgrid_i / pgrid_width) * tile_height) % pgrid_height
// i.e. each physical-grid-sized block of the logical grid is shifted by whole tiles, so that
// neighbouring blocks (a contiguous dense region crossing a block edge) do not fold back
// onto the same physical cells, while every aligned tile stays one aligned tile.
inline glm::ivec2 physical_coords(int li, int lj, int physical) {
  return {(li + (lj / physical) * kTile) % physical, (lj + (li / physical) * kTile) % physical};
}

// Index of physical cell (pi, pj) in tiled memory order.
inline uint32_t tiled_index(glm::ivec2 p, int physical) {
  const int tiles_per_row = physical / kTile;
  const int tile = (p.y / kTile) * tiles_per_row + p.x / kTile;
  return static_cast<uint32_t>(tile * kTile * kTile + (p.y % kTile) * kTile + p.x % kTile);
}

// std430 layout of izb_common.glsl's Sample.
struct Sample {
  float origin[3];  // world-space ray origin: surface point + normal * offset
  uint32_t cell;    // view * logical^2 + lj * logical + li, kEmpty for a non-sample pixel
};
static_assert(sizeof(Sample) == 16);

// The light as the sample test sees it.
struct Light {
  glm::vec4 light{0.0f};  // (position, 1) or (unit toward the light, 0)
  glm::vec3 spot_direction{0.0f};
  float cos_outer = -2.0f;  // spot cone, -2 without one
  float offset = 0.0f;      // ray origin offset along the normal (rt's 1e-6 of the diagonal)
  float reference = 0.0f;   // directional: depth origin, dot(point beyond the scene, toward)
  bool cube = false;
  std::vector<glm::mat4> clip_from_world;  // 1 or 6 (cube faces +X, -X, +Y, -Y, +Z, -Z)
  float clip_w_min = 0.0f;  // perspective views: triangles are clipped to clip w >= this
};

// Samples' depth Zp and a blocker's depth along the sample's light ray, both as distances
// from the light (point, spot) or from the reference plane (directional). A blocker occludes
// the sample iff 0 <= z < Zp. Shared formulas: izb_common.glsl computes the same in float.
float sample_depth(const Light& light, const glm::vec3& origin);

// Per light view counters: the paper's Table 1.
struct ViewStats {
  uint64_t samples = 0;
  uint64_t logical_cells_used = 0;     // logical cells holding >= 1 sample
  uint64_t physical_cells_used = 0;    // non-empty lists
  uint64_t grid_fragments = 0;         // logical cells the triangles overlap (conservative)
  uint64_t grid_fragments_masked = 0;  // of those, cells holding samples (after the mask)
  uint64_t list_visits = 0;            // list elements walked (hash collisions included)
  uint64_t edge_tests = 0;             // samples of the cell tested against the triangle
  uint64_t sample_tests = 0;           // samples inside the triangle (before the depth test)
  uint64_t depth_pass = 0;             // of those, the ones that lowered Znear
  // CPU back end: list elements of the cell skipped as already shadowed (shadow needs any
  // blocker, not the nearest; see rasterize). Always 0 on the GL back end.
  uint64_t shadowed_skips = 0;
  // CPU back end: masked cells skipped whole, all their samples already shadowed (their
  // list elements are not visited, so not in list_visits). 0 on the GL back end.
  uint64_t shadowed_cells = 0;
};

struct Grid {
  GridSize size;
  int views = 0;
  int width = 0, height = 0;     // eye-view pixels
  std::vector<Sample> samples;   // sample_count(): tile order, see sample_index
  std::vector<uint32_t> next;    // sample_count()
  std::vector<uint32_t> head;    // views * physical^2
  std::vector<uint32_t> mask;    // views * logical^2 bits, 32 per word
  std::vector<glm::ivec4> bbox;  // per view: min li, min lj, max li, max lj; empty: min > max
  std::vector<uint32_t> znear;   // sample_count(), float bits
  std::vector<ViewStats> stats;  // per view

  // Allocates and clears for a frame: no samples, empty lists and mask, Znear = +inf.
  void reset(int width, int height, GridSize size, int views);
  // Pixel (x, y) (GL rows, y = 0 at the bottom) in 8x8 tiles, the tiles row by row; the
  // frame is padded to whole tiles.
  int tiles_x() const { return (width + kTile - 1) / kTile; }
  size_t sample_count() const {
    return static_cast<size_t>(tiles_x()) * ((height + kTile - 1) / kTile) * kTile * kTile;
  }
  uint32_t sample_index(int x, int y) const {
    return static_cast<uint32_t>(((y / kTile) * tiles_x() + x / kTile) * kTile * kTile +
                                 (y % kTile) * kTile + x % kTile);
  }
  glm::ivec2 sample_pixel(uint32_t i) const {
    const int tile = static_cast<int>(i) / (kTile * kTile),
              in = static_cast<int>(i) % (kTile * kTile);
    return {(tile % tiles_x()) * kTile + in % kTile, (tile / tiles_x()) * kTile + in / kTile};
  }
  uint32_t physical_cells() const {
    return static_cast<uint32_t>(size.physical) * static_cast<uint32_t>(size.physical);
  }
  uint64_t logical_cells() const {
    return static_cast<uint64_t>(size.logical) * static_cast<uint64_t>(size.logical);
  }
  bool cell_used(int view, int li, int lj) const {
    const uint64_t bit = view * logical_cells() + static_cast<uint64_t>(lj) * size.logical + li;
    return (mask[bit >> 5] >> (bit & 31)) & 1u;
  }
  // Fills the per-view sample, cell and list counts from the layout (either back end).
  void count_cells();
};

// Whether a G-buffer point becomes a sample (light-facing, inside the spot cone: the test of
// resolve.frag, with a little slack so every pixel resolve calls light-facing has a sample),
// and if so its record. Shared by the construction and the tests.
bool make_sample(const Light& light, const GridSize& size, const glm::vec3& position,
                 const glm::vec3& normal, Sample& sample);

// Step 2 of the paper on the CPU (TBB): every pixel of the G-buffer (`position` and `normal`
// as the renderer draws them, GL row order, position.w == 0 where uncovered) that is a
// sample is prepended to its physical cell's list with an atomic exchange. `grid` must be
// reset() for the frame.
void construct(const Light& light, std::span<const glm::vec4> position,
               std::span<const glm::vec4> normal, Grid& grid);

// A blocker triangle projected into one light view, clipped to w >= clip_w_min: a convex
// polygon in logical-cell coordinates (x = li + fraction), with its bounding cells.
struct Footprint {
  int vertex_count = 0;  // 0: nothing in front of the light
  glm::vec2 vertex[4];
  glm::vec2 lo{0.0f}, hi{-1.0f};  // bounds of the vertices
  // Per edge: inward normal (x, y) and the value at the cell corner furthest inside that
  // still counts, -kCoverMargin * (|x| + |y|) (z); set up once per triangle.
  glm::vec3 edge[4];
  bool flat = true;                // seen edge-on (zero area): covers nothing
  glm::ivec4 cells{0, 0, -1, -1};  // min li, min lj, max li, max lj, clamped to the grid
};
Footprint footprint(const Light& light, int view, int logical, const glm::vec3 triangle[3]);

// Conservative coverage: whether the footprint overlaps logical cell (li, lj) at all (not
// just its centre), with a margin of kCoverMargin cells for the float projections.
inline constexpr float kCoverMargin = 0.05f;
bool covers(const Footprint& f, int li, int lj);

// The logical cells li in [x0, x1] of row lj that covers() accepts, as [first, last]
// (first > last: none). covers() is an AND of predicates each monotonic in li (also in
// float: every operation is), so they form one interval, found from each edge's crossing
// and corrected by evaluating the exact predicates, so the result equals testing covers()
// on every cell of the row.
glm::ivec2 covered_span(const Footprint& f, int lj, int x0, int x1);

// The CPU raster step's compacted view of the lists: each physical cell's list copied into
// one contiguous range (in list order), with the sample's depth Zp computed once. Derived
// from the shared layout (head, next, samples) after construct() and read only by
// rasterize(); the layout itself stays as the GL back end and the tests see it. Kept by the
// caller across frames so that its storage is reused.
// One record per element rather than separate x, y, z, Zp, cell arrays: lists are short (1.1
// to 16.6 elements), so the walk is bound by cache misses, not arithmetic (perf: the time
// sits on the loads of the range, the cell and Zp), and one record holding all the test
// reads costs one miss where separate arrays cost one each (process CPU time with cell and
// origin+Zp apart -> together: robots 1603 -> 1576 ms, corridor 1946 -> 1659 ms, medians of
// 5 on the loaded machine).
struct CellElement {
  float origin[3];  // Sample::origin
  float zp;         // sample_depth(origin); -inf once the sample is shadowed
  uint32_t cell;    // Sample::cell
};
struct CellRanges {
  std::vector<uint32_t> offset;      // views * physical^2 + 1: cell c's range, tiled order
  std::vector<CellElement> element;  // the lists' elements, range by range
  std::vector<uint32_t> sample;      // per element: its index in Grid::samples
  std::vector<uint32_t> live;        // Grid::mask less the cells whose samples all are shadowed
};
void build_ranges(const Light& light, const Grid& grid, CellRanges& ranges);

// Step 3 on the CPU (TBB over triangles): every blocker triangle (3 world-space vertices
// each) rasterized conservatively into every light view, tested against the samples of the
// cells it overlaps (through `ranges`, built from `grid` by build_ranges). A sample stops
// being tested once a blocker is found for it, so on this back end znear[i] holds the depth
// of the first blocker found (some depth < Zp, not necessarily the nearest); the mask, which
// asks only Znear < Zp, is the same.
void rasterize(const Light& light, std::span<const glm::vec3> triangles, Grid& grid,
               CellRanges& ranges);

// Step 4: 0 shadowed, 255 lit per pixel (width * height, GL row order); non-samples are lit
// (resolve classifies them).
std::vector<uint8_t> visibility(const Light& light, const Grid& grid);

}  // namespace shadow::izb
