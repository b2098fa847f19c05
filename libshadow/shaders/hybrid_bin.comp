#version 450 core
// Chan-Durand hybrid, step 3a: bin the shadow-volume triangles into the screen tiles that
// hold silhouette pixels. One invocation per volume triangle: its screen bounds (clipped at
// the near plane), then the tiles holding silhouette pixels that its
// three edge functions do not exclude, row by row, visiting only the row's marked tiles
// (hybrid_rows.comp). Work per triangle grows with the tile rows it spans and the marked
// tiles its edges allow, never with its screen area in pixels.
// Two dispatches sort the pairs by tile (a counting sort): plain, count the pairs per tile;
// WRITE (after hybrid_scan.comp turned the counts into starts and cleared them), place each
// pair in its tile's run, so that neighbouring invocations of the raster pass share a tile.
#include "hybrid_common.glsl"
#include "hybrid_volume.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = 5) writeonly buffer Pairs { uvec2 pairs[]; };  // (tile, triangle)

uniform mat4 u_clip_from_world;
uniform int u_triangles;
uniform int u_capacity;

// The x range (pixels) where all three edge functions a x + b y + c can be >= 0 for some y
// in [y0, y1]; empty when x > y.
vec2 tile_row_span(vec3 edges[3], float y0, float y1) {
  vec2 span = vec2(-1e30, 1e30);
  for (int k = 0; k < 3; ++k) {
    vec3 e = edges[k];
    float r = -(e.z + max(e.y * y0, e.y * y1));  // need a x >= r
    if (e.x > 0.0) {
      span.x = max(span.x, r / e.x);
    } else if (e.x < 0.0) {
      span.y = min(span.y, r / e.x);
    } else if (r > 0.0) {
      return vec2(1.0, -1.0);
    }
  }
  return span;
}

// Pixel bounds (x0, y0, x1, y1) of the part of the triangle beyond the near plane; false
// when nothing is. Unbounded projections (a point at w = 0 in clip space) give the screen.
bool screen_bounds(vec4 v[3], out vec4 bounds) {
  vec4 c[3];
  for (int k = 0; k < 3; ++k) c[k] = u_clip_from_world * v[k];
  vec2 lo = vec2(1e30), hi = vec2(-1e30);
  bool any_point = false, unbounded = false;
  for (int k = 0; k < 3; ++k) {
    vec4 a = c[k], b = c[(k + 1) % 3];
    float da = a.w - a.z, db = b.w - b.z;  // >= 0 beyond the near plane (reversed Z: z <= w)
    vec4 points[2];
    int n = 0;
    if (da >= 0.0) points[n++] = a;
    if ((da >= 0.0) != (db >= 0.0)) points[n++] = mix(a, b, da / (da - db));
    for (int i = 0; i < n; ++i) {
      any_point = true;
      if (points[i].w <= 1e-20) {
        unbounded = true;
      } else {
        vec2 ndc = points[i].xy / points[i].w;
        lo = min(lo, ndc);
        hi = max(hi, ndc);
      }
    }
  }
  if (!any_point) return false;
  if (unbounded) {
    bounds = vec4(0.0, 0.0, vec2(u_size) - 1.0);
    return true;
  }
  vec2 size = vec2(u_size);
  vec2 p0 = clamp(floor((lo * 0.5 + 0.5) * size) - 1.0, vec2(0.0), size - 1.0);
  vec2 p1 = clamp(ceil((hi * 0.5 + 0.5) * size) + 1.0, vec2(0.0), size - 1.0);
  bounds = vec4(p0, p1);
  return hi.x >= -1.0 - 1e-3 && hi.y >= -1.0 - 1e-3 && lo.x <= 1.0 + 1e-3 && lo.y <= 1.0 + 1e-3;
}

void main() {
  int tri = int(gl_GlobalInvocationID.x);
  if (tri >= u_triangles) return;
  VolumeTriangle t = load_volume_triangle(uint(tri));
  if (t.det == 0.0) return;  // edge-on from the eye: covers no pixel
  vec4 rect;
  if (!screen_bounds(t.v, rect)) return;
  vec3 edges[3];
  pixel_edges(t, edges);
  ivec4 tiles = ivec4(rect) / 8;
  for (int ty = tiles.y; ty <= tiles.w; ++ty) {
    uint row = uint(ty) * uint(u_tiles.x + 1);
    uint marked = row_tiles[row];
    if (marked == 0u) continue;
    // The span of tile columns the three edges allow in this tile row (one pixel of margin:
    // the exact test uses the surface point's ray, not the pixel centre's).
    vec2 span = tile_row_span(edges, float(ty * 8 - 1), float(ty * 8 + 9));
    int tx0 = max(tiles.x, int(ceil((max(span.x, -16.0) - 9.0) / 8.0)));
    int tx1 = min(tiles.z, int(floor((min(span.y, float(u_size.x) + 16.0) + 1.0) / 8.0)));
    // The row's first marked column >= tx0 (binary search), then the marked ones up to tx1.
    uint lo = 0u, hi = marked;
    while (lo < hi) {
      uint mid = (lo + hi) / 2u;
      if (int(row_tiles[row + 1u + mid]) < tx0) {
        lo = mid + 1u;
      } else {
        hi = mid;
      }
    }
    for (uint k = lo; k < marked; ++k) {
      int tx = int(row_tiles[row + 1u + k]);
      if (tx > tx1) break;
      uint tile = uint(ty * u_tiles.x + tx);
      uint slot = atomicAdd(tile_fill[tile], 1u);
#ifdef WRITE
      slot += tile_start[tile];
      if (slot < uint(u_capacity)) pairs[slot] = uvec2(tile, tri);
#endif
    }
  }
}
