#version 450 core
// Chan-Durand hybrid, step 3b: the z-fail stencil update, rasterized only at silhouette
// pixels. One invocation per (tile, triangle) pair from the binning: for each silhouette
// pixel of the tile, the ray from the eye through that pixel's visible surface point S
// (d = S - eye, so S is at t = 1) is tested against the triangle; where it crosses the
// triangle behind S (depth fail), back faces add 1 and front faces subtract 1
// (Everitt-Kilgard). For caps, S counts as moved toward the eye by a relative u_epsilon, so
// caps that coincide with the surface fall behind it, as in the GL z-fail pass (LESS fails
// on ties).
// COUNT: instead of updating, count the fragments per pixel (the untimed statistics pass).
#include "hybrid_common.glsl"
#include "hybrid_volume.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = 5) readonly buffer Pairs { uvec2 pairs[]; };
layout(binding = 0) uniform sampler2D u_position;
#ifdef COUNT
layout(binding = 1, r32ui) uniform uimage2D u_counts;
#else
layout(binding = 0, r32i) uniform iimage2D u_stencil;
#endif

uniform int u_pairs;
uniform float u_epsilon;

// An edge value of exactly zero belongs to the triangle whose edge runs from the lower to
// the higher vertex index: its neighbour sees the same edge reversed.
bool negative(float s, uint a, uint b) { return s < 0.0 || (s == 0.0 && a < b); }

// Whether the ray eye + t d meets the triangle's plane at t >= 1 - epsilon (S is at t = 1).
// From the plane through a finite vertex a, as t - 1 = dot(n, a - S) / dot(n, d): small,
// accurate differences, where the eye-relative edge vectors of hybrid_volume.glsl would lose
// the digits for a small triangle far away (measured: 0.35% wrong pixels on the knot).
// A triangle with every vertex at infinity is behind everything.
vec3 toward(vec4 v, vec3 a) { return v.w == 0.0 ? v.xyz : v.xyz - a; }

bool behind_surface(VolumeTriangle t, vec3 surface, vec3 d) {
  int a = t.v[0].w != 0.0 ? 0 : (t.v[1].w != 0.0 ? 1 : (t.v[2].w != 0.0 ? 2 : -1));
  if (a < 0) return true;
  vec3 origin = t.v[a].xyz;
  vec3 n = cross(toward(t.v[(a + 1) % 3], origin), toward(t.v[(a + 2) % 3], origin));
  float den = dot(n, d);
  if (den == 0.0) return false;
  // Only a cap (every vertex finite) can coincide with the visible surface; a side meeting S
  // there is an ordinary crossing, judged without slack as the GL depth test would.
  bool cap = t.v[0].w != 0.0 && t.v[1].w != 0.0 && t.v[2].w != 0.0;
  return dot(n, origin - surface) / den >= (cap ? -u_epsilon : 0.0);
}

void main() {
  uint id = gl_WorkGroupID.y * gl_NumWorkGroups.x * 64u + gl_GlobalInvocationID.x;
  if (id >= uint(u_pairs)) return;
  uvec2 pair = pairs[id];
  VolumeTriangle t = load_volume_triangle(pair.y);
  ivec2 tile = ivec2(int(pair.x) % u_tiles.x, int(pair.x) / u_tiles.x) * 8;
  vec3 edges[3];
  pixel_edges(t, edges);
  // Pixels whose centre is clearly (by 1/64 pixel) outside an edge need no exact test.
  vec3 slack = vec3(abs(edges[0].x) + abs(edges[0].y), abs(edges[1].x) + abs(edges[1].y),
                    abs(edges[2].x) + abs(edges[2].y)) * (-1.0 / 64.0);
  uint tested = 0u, covered = 0u, behind = 0u;
  for (uint word = 0u; word < 2u; ++word) {
    uint bits = tile_bits[2u * pair.x + word];
    while (bits != 0u) {
      int k = findLSB(bits) + 32 * int(word);
      bits &= bits - 1u;
      ivec2 pixel = tile + ivec2(k & 7, k >> 3);
      ++tested;
      vec2 centre = vec2(pixel) + 0.5;
      vec3 e = vec3(dot(edges[0].xy, centre), dot(edges[1].xy, centre),
                    dot(edges[2].xy, centre)) + vec3(edges[0].z, edges[1].z, edges[2].z);
      if (any(lessThan(e, slack))) continue;
      vec3 surface = texelFetch(u_position, pixel, 0).xyz;
      vec3 d = surface - u_eye;
      precise float s01 = dot(t.n01, d);
      precise float s12 = dot(t.n12, d);
      precise float s20 = dot(t.n20, d);
      bool n01 = negative(s01, t.i[0], t.i[1]);
      bool n12 = negative(s12, t.i[1], t.i[2]);
      bool n20 = negative(s20, t.i[2], t.i[0]);
      bool front = n01 && n12 && n20;
      bool back = !n01 && !n12 && !n20;
      if (!front && !back) continue;
      ++covered;
#ifdef COUNT
      imageAtomicAdd(u_counts, pixel, 1u);
#endif
      if (!behind_surface(t, surface, d)) continue;
      ++behind;
#ifndef COUNT
      imageAtomicAdd(u_stencil, pixel, back ? 1 : -1);
#endif
    }
  }
#ifdef COUNT
  atomicAdd(counters.pixel_tests, tested);
  atomicAdd(counters.fragments, covered);
  atomicAdd(counters.updates, behind);
#endif
}
