#version 450 core
// The hybrid's binning, first step: per row of screen tiles, the columns of its tiles that
// hold silhouette pixels, in increasing order (row_tiles[row * (tiles.x + 1)] counts them,
// the columns follow). hybrid_bin.comp then visits only those tiles of a triangle's span
// (a binary search in the row), not every tile the span crosses: with silhouette pixels a
// few percent of the image, most of a big volume triangle's tiles hold none.
#include "hybrid_common.glsl"

layout(local_size_x = 64) in;

void main() {
  int row = int(gl_GlobalInvocationID.x);
  if (row >= u_tiles.y) return;
  uint base = uint(row) * uint(u_tiles.x + 1);
  uint n = 0u;
  for (int x = 0; x < u_tiles.x; ++x) {
    uint tile = uint(row * u_tiles.x + x);
    if ((tile_bits[2u * tile] | tile_bits[2u * tile + 1u]) != 0u) row_tiles[base + 1u + n++] = uint(x);
  }
  row_tiles[base] = n;
}
