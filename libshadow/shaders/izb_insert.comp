#version 450 core
// Irregular z-buffer construction (Johnson et al. 2005, §5): one invocation per eye pixel, in
// 8x8 tiles of pixels as the paper processes them. Each light-facing pixel becomes a sample,
// prepended to its physical cell's list with an atomic exchange (the paper's lock per cell),
// and marks its logical cell in the mask of non-empty cells.
layout(local_size_x = 8, local_size_y = 8) in;
#include "izb_common.glsl"

layout(binding = 0) uniform sampler2D u_position;
layout(binding = 1) uniform sampler2D u_normal;

// Per work group: the views' sample bounds and counts, merged into the global ones once.
shared uint s_box[kMaxViews * 4];
shared uint s_count[kMaxViews];

void main() {
  uint local = gl_LocalInvocationIndex;
  if (local < uint(kMaxViews * 4)) s_box[local] = (local % 4u) < 2u ? 0xFFFFFFFFu : 0u;
  if (local < uint(kMaxViews)) s_count[local] = 0u;
  barrier();
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  // The sample index in tile order (izb/grid.hpp sample_index): one work group per tile.
  uint i = sample_index();
  znear[i] = kInfinityBits;
  Sample s;
  bool ok = false;
  if (pixel.x < u_size.x && pixel.y < u_size.y) {
    vec4 position = texelFetch(u_position, pixel, 0);
    ok = position.w != 0.0 && make_sample(position.xyz, texelFetch(u_normal, pixel, 0).xyz, s);
  }
  if (!ok) s = Sample(0.0, 0.0, 0.0, kEmpty);
  samples[i] = s;
  if (ok) {
    uint per_view = uint(u_logical * u_logical);
    uint view = s.cell / per_view;
    int in_view = int(s.cell % per_view);
    int li = in_view % u_logical, lj = in_view / u_logical;
    uint p = view * uint(u_physical * u_physical) + tiled_index(physical_coords(li, lj));
    next[i] = atomicExchange(head[p], i);
    atomicOr(mask[s.cell >> 5], 1u << (s.cell & 31u));
    atomicMin(s_box[view * 4u + 0u], uint(li));
    atomicMin(s_box[view * 4u + 1u], uint(lj));
    atomicMax(s_box[view * 4u + 2u], uint(li));
    atomicMax(s_box[view * 4u + 3u], uint(lj));
    atomicAdd(s_count[view], 1u);
  }
  barrier();
  if (local < uint(u_views * 4)) {
    uint value = s_box[local];
    if ((local % 4u) < 2u) {
      if (value != 0xFFFFFFFFu) atomicMin(bbox[local], value);
    } else if (s_box[local - 2u] != 0xFFFFFFFFu) {
      atomicMax(bbox[local], value);
    }
  }
  if (local < uint(u_views) && s_count[local] != 0u) atomicAdd(counters[local * 8u], s_count[local]);
}
