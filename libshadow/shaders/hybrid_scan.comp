#version 450 core
// The hybrid's counting sort of (tile, triangle) pairs, middle step: one work group turns
// the pair count of every tile into the start of its run (exclusive prefix sum), clears the
// counts for the writing sweep, and stores the total.
#include "hybrid_common.glsl"

layout(local_size_x = 1024) in;

shared uint s_sums[1024];

void main() {
  uint lane = gl_LocalInvocationID.x;
  uint tiles = uint(u_tiles.x * u_tiles.y);
  uint per_lane = (tiles + 1023u) / 1024u;
  uint first = min(lane * per_lane, tiles), last = min(first + per_lane, tiles);
  uint sum = 0u;
  for (uint t = first; t < last; ++t) sum += tile_fill[t];
  s_sums[lane] = sum;
  barrier();
  // Hillis-Steele inclusive scan of the lane sums.
  for (uint step = 1u; step < 1024u; step <<= 1) {
    uint add = lane >= step ? s_sums[lane - step] : 0u;
    barrier();
    s_sums[lane] += add;
    barrier();
  }
  uint start = s_sums[lane] - sum;
  for (uint t = first; t < last; ++t) {
    uint n = tile_fill[t];
    tile_start[t] = start;
    tile_fill[t] = 0u;
    start += n;
  }
  if (lane == 1023u) counters.pairs = s_sums[1023];
}
