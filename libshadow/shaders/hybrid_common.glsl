// The hybrid's data between its compute passes (hybrid.cpp owns the buffers; keep the
// layouts in step with it). Screen tiles are 8x8 pixels.
const uint kClassShadowed = 0u;    // the shadow map says shadowed
const uint kClassLit = 1u;         // the shadow map says lit
const uint kClassSilhouette = 2u;  // the comparisons disagree: shadow volumes decide
const uint kClassOther = 3u;       // background, or facing away from the light

uniform ivec2 u_size;    // frame pixels
uniform ivec2 u_tiles;   // tiles per row, rows

layout(std430, binding = 0) buffer TileBits { uint tile_bits[]; };     // 2 words per tile
layout(std430, binding = 2) buffer Counters {
  uint silhouette_pixels;
  uint silhouette_tiles;
  uint pairs;        // (tile, triangle) pairs the binning produced (may exceed capacity)
  uint pixel_tests;  // silhouette pixels tested against a triangle
  uint fragments;    // of those, covered by the triangle (a rasterizer's fragments)
  uint updates;      // of those, behind the surface (z-fail stencil updates)
} counters;
layout(std430, binding = 6) buffer TileFill { uint tile_fill[]; };    // pairs per tile
layout(std430, binding = 7) buffer TileStart { uint tile_start[]; };  // first pair per tile
// Per tile row: the count of its tiles with silhouette pixels, then their columns
// (stride tiles.x + 1; hybrid_rows.comp).
layout(std430, binding = 8) buffer RowTiles { uint row_tiles[]; };
