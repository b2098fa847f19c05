#version 450 core
// Chan-Durand hybrid, step 2: classify every eye-view pixel against the coarse shadow map.
// One 8x8 work group per screen tile. A light-facing pixel is a silhouette pixel when the
// depth comparisons against its four nearest shadow-map texels (textureGather: the 2x2
// footprint of bilinear percentage-closer filtering, the paper's Figure 4) disagree.
// Each texel compares with the midpoint of the first blocker's depths, where the light
// enters it (the nearest face) and where it leaves it (the nearest back face; Woo's
// midpoint map): blockers are closed, so a lit surface lies at or before the first entry
// and a shadowed one beyond the first exit, and the comparison needs no depth bias. (A
// slope-scaled bias pushed steep blocker faces past receivers close behind them: measured,
// 605 of 19200 pixels "lit" where rt had shadow, on a corridor wall under the roof lit at a
// grazing angle; a constant bias instead made acne of the robots' curved surfaces, a
// quarter of the image silhouette pixels.)
// A thin blocker can fall between the map's texel centres and leave no trace (the paper's
// Figure 9). CONSERVATIVE: a second pair of maps of the same view, rasterized
// conservatively, has every texel a blocker touches. Four conservative comparisons that all
// say lit prove the pixel lit (its own texel is one of them); otherwise four plain
// comparisons that all say shadowed make it shadowed; everything else is a silhouette pixel.
// (Measured at 160x120, tree with a directional light, eye near the floor, 512 map: 234
// pixels differed from rt with the plain test alone.) Writes each pixel's class and each
// tile's 64-bit silhouette mask (which also clears it).
#include "common.glsl"
#include "shadow_lookup.glsl"
#include "hybrid_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler2D u_position;
layout(binding = 1) uniform sampler2D u_normal;
// Raw depths: the nearest faces (3, 4) and the nearest back faces (5, 6).
#if defined(SHADOW_CUBE)
layout(binding = 3) uniform samplerCube u_shadow_cube;
layout(binding = 5) uniform samplerCube u_shadow_cube_back;
#ifdef CONSERVATIVE
layout(binding = 4) uniform samplerCube u_conservative_cube;
layout(binding = 6) uniform samplerCube u_conservative_cube_back;
#endif
#else
layout(binding = 3) uniform sampler2D u_shadow_map;
layout(binding = 5) uniform sampler2D u_shadow_map_back;
#ifdef CONSERVATIVE
layout(binding = 4) uniform sampler2D u_conservative_map;
layout(binding = 6) uniform sampler2D u_conservative_map_back;
#endif
#endif
layout(binding = 0, r8ui) uniform writeonly uimage2D u_classes;

// How many of four texels' midpoints (entry + exit) / 2 lie at or beyond `depth`: lit.
float lit_count(vec4 entry, vec4 exit, float depth) {
  return dot(vec4(lessThanEqual(vec4(depth), 0.5 * (entry + exit))), vec4(1.0));
}

// The sums of the four depth comparisons (1 lit) around world point p: plain, conservative.
vec2 lit_counts(vec3 p) {
#if defined(SHADOW_CUBE)
  vec3 v = p - u_light.xyz;
  float depth = shadow_cube_depth(v);
  float plain =
      lit_count(textureGather(u_shadow_cube, v), textureGather(u_shadow_cube_back, v), depth);
#ifdef CONSERVATIVE
  float conservative = lit_count(textureGather(u_conservative_cube, v),
                                 textureGather(u_conservative_cube_back, v), depth);
#else
  float conservative = plain;
#endif
#else
  vec3 c = shadow_map_coord(p);
  if (outside_shadow_map(c)) return vec2(4.0);
  float plain = lit_count(textureGather(u_shadow_map, c.xy), textureGather(u_shadow_map_back, c.xy),
                          c.z);
#ifdef CONSERVATIVE
  float conservative = lit_count(textureGather(u_conservative_map, c.xy),
                                 textureGather(u_conservative_map_back, c.xy), c.z);
#else
  float conservative = plain;
#endif
#endif
  return vec2(plain, conservative);
}

shared uint s_bits[2];

uint classify(ivec2 pixel) {
  vec4 position = texelFetch(u_position, pixel, 0);
  if (position.w == 0.0) return kClassOther;
  vec3 p = position.xyz;
  vec3 n = texelFetch(u_normal, pixel, 0).xyz;
  // Facing away from the light (or outside the cone): in shadow, never a silhouette pixel.
  vec3 l = to_light(p);
  if (dot(n, l) <= 0.0 || cone_factor(l) <= 0.0) return kClassOther;
  vec2 lit = lit_counts(p);
  return lit.y >= 4.0 ? kClassLit : (lit.x <= 0.0 ? kClassShadowed : kClassSilhouette);
}

void main() {
  if (gl_LocalInvocationIndex == 0u) {
    s_bits[0] = 0u;
    s_bits[1] = 0u;
  }
  barrier();
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (all(lessThan(pixel, u_size))) {
    uint cls = classify(pixel);
    imageStore(u_classes, pixel, uvec4(cls));
    uint bit = gl_LocalInvocationIndex;  // y * 8 + x within the tile
    if (cls == kClassSilhouette) atomicOr(s_bits[bit >> 5], 1u << (bit & 31u));
  }
  barrier();
  if (gl_LocalInvocationIndex == 0u) {
    uint tile = gl_WorkGroupID.y * uint(u_tiles.x) + gl_WorkGroupID.x;
    tile_bits[2u * tile] = s_bits[0];
    tile_bits[2u * tile + 1u] = s_bits[1];
    uint count = bitCount(s_bits[0]) + bitCount(s_bits[1]);
    if (count > 0u) {
      atomicAdd(counters.silhouette_pixels, count);
      atomicAdd(counters.silhouette_tiles, 1u);
    }
  }
}
