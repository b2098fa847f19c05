// The irregular z-buffer's layout and sample test (izb/grid.hpp, izb/grid.cpp): the GL twin
// of the CPU back end, formula for formula. Included by izb_insert/raster/visibility.comp.
const uint kEmpty = 0xFFFFFFFFu;
const uint kInfinityBits = 0x7F800000u;
const int kTile = 8;
const int kMaxViews = 6;
const float kClassifySlack = 1e-5;
const float kCoverMargin = 0.05;
const float kFloatMax = 3.402823e38;

struct Sample {
  float ox, oy, oz;  // ray origin: surface point + normal * offset
  uint cell;         // view * logical^2 + lj * logical + li, kEmpty for no sample
};

layout(std430, binding = 0) buffer Samples { Sample samples[]; };
layout(std430, binding = 1) buffer Next { uint next[]; };
layout(std430, binding = 2) buffer Head { uint head[]; };
layout(std430, binding = 3) buffer Mask { uint mask[]; };
layout(std430, binding = 4) buffer Bounds { uint bbox[]; };  // per view: min li, lj, max li, lj
layout(std430, binding = 5) buffer Znear { uint znear[]; };  // float bits
// Per view: samples, grid fragments, masked, list visits, edge tests, sample tests, depth pass.
layout(std430, binding = 6) buffer Counters { uint counters[]; };
layout(std430, binding = 7) readonly buffer Triangles { vec4 triangles[]; };

uniform vec4 u_light;       // (position, 1) or (unit toward the light, 0)
uniform vec3 u_spot_dir;
uniform float u_cos_outer;  // -2 without a cone
uniform float u_offset;
uniform float u_reference;
uniform int u_cube;
uniform float u_clip_w_min;
uniform int u_logical;
uniform int u_physical;
uniform int u_views;
uniform ivec2 u_size;
uniform mat4 u_clip_from_world[kMaxViews];

// The invocation's sample in tile order (izb/grid.hpp sample_index), for 8x8 work groups
// dispatched over the frame's tiles.
uint sample_index() {
  return (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * uint(kTile * kTile) +
         gl_LocalInvocationIndex;
}

ivec2 physical_coords(int li, int lj) {
  return ivec2((li + (lj / u_physical) * kTile) % u_physical,
               (lj + (li / u_physical) * kTile) % u_physical);
}

uint tiled_index(ivec2 p) {
  int tiles_per_row = u_physical / kTile;
  int tile = (p.y / kTile) * tiles_per_row + p.x / kTile;
  return uint(tile * kTile * kTile + (p.y % kTile) * kTile + p.x % kTile);
}

float sample_depth(vec3 o) {
  if (u_light.w != 0.0) return length(u_light.xyz - o);
  return u_reference - dot(o, u_light.xyz);
}

int cube_face(vec3 v) {
  vec3 a = abs(v);
  if (a.x >= a.y && a.x >= a.z) return v.x >= 0.0 ? 0 : 1;
  if (a.y >= a.z) return v.y >= 0.0 ? 2 : 3;
  return v.z >= 0.0 ? 4 : 5;
}

bool make_sample(vec3 p, vec3 n, out Sample s) {
  s.cell = kEmpty;
  vec3 towards = u_light.xyz - u_light.w * p;
  float distance = length(towards);
  if (!(distance > 0.0)) return false;
  vec3 l = towards / distance;
  if (dot(n, l) <= -kClassifySlack) return false;
  if (u_cos_outer > -1.5 && dot(-l, u_spot_dir) <= u_cos_outer - kClassifySlack) return false;
  vec3 o = p + n * u_offset;
  int view = u_cube != 0 ? cube_face(o - u_light.xyz) : 0;
  vec4 clip = u_clip_from_world[view] * vec4(o, 1.0);
  if (!(clip.w > 0.0)) return false;
  float x = (clip.x / clip.w * 0.5 + 0.5) * float(u_logical);
  float y = (clip.y / clip.w * 0.5 + 0.5) * float(u_logical);
  int li = clamp(int(floor(x)), 0, u_logical - 1);
  int lj = clamp(int(floor(y)), 0, u_logical - 1);
  s.ox = o.x;
  s.oy = o.y;
  s.oz = o.z;
  s.cell = uint(view * u_logical * u_logical + lj * u_logical + li);
  return true;
}
