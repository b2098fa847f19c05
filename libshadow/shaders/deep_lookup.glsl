// dsm: the deep shadow map's lookup (Lokovic and Veach 2000, §4.3 of the paper; the survey's
// §4): each texel's compressed visibility function evaluated at the point's depth, bilinearly
// filtered over the four nearest texels. The build is deep/deep_map.cpp; evaluate() there is
// deep_function() here. Needs common.glsl (u_light).
layout(std430, binding = 0) readonly buffer DeepTexels {
  uvec2 deep_texels[];  // per face, per texel: offset and count into deep_vertices
};
layout(std430, binding = 1) readonly buffer DeepVertices {
  vec2 deep_vertices[];  // (depth, transmittance)
};
uniform mat4 u_deep_clip_from_world[6];
uniform vec4 u_deep_plane[6];     // depth = dot(plane, (p, 1))
uniform float u_deep_texel[6];    // texel width = texel * depth (perspective) or texel
uniform int u_deep_size;          // texels per side
uniform int u_deep_cube;          // 1: six faces picked by the major axis from the light
uniform int u_deep_perspective;
uniform float u_deep_bias_texels;  // constant depth bias, in texels
uniform float u_deep_slope_texels; // slope-scaled depth bias, in texels per unit tangent

float deep_function(uint offset, uint count, float depth) {
  if (count == 0u) return 1.0;
  vec2 a = deep_vertices[offset];
  if (depth < a.x) return a.y;
  for (uint i = 1u; i < count; ++i) {
    vec2 b = deep_vertices[offset + i];
    if (depth < b.x) return mix(a.y, b.y, (depth - a.x) / (b.x - a.x));
    a = b;
  }
  return a.y;
}

float deep_texel(int face, ivec2 t, float depth) {
  t = clamp(t, ivec2(0), ivec2(u_deep_size - 1));
  uvec2 entry = deep_texels[(face * u_deep_size + t.y) * u_deep_size + t.x];
  return deep_function(entry.x, entry.y, depth);
}

int deep_face(vec3 d) {
  vec3 a = abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x >= 0.0 ? 0 : 1;
  if (a.y >= a.z) return d.y >= 0.0 ? 2 : 3;
  return d.z >= 0.0 ? 4 : 5;
}

float deep_visibility(vec3 p, vec3 n) {
  int face = u_deep_cube != 0 ? deep_face(p - u_light.xyz) : 0;
  vec4 clip = u_deep_clip_from_world[face] * vec4(p, 1.0);
  vec2 uv = clip.xy / clip.w * 0.5 + 0.5;
  if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) return 1.0;
  float depth = dot(u_deep_plane[face], vec4(p, 1.0));
  // A texel's samples spread over its surface's depths: the lookup compares a little nearer,
  // more where the surface tilts away from the light (as sm's slope-scaled offset does).
  float texel = u_deep_texel[face] * (u_deep_perspective != 0 ? depth : 1.0);
  float cos_theta = clamp(dot(n, to_light(p)), 1e-3, 1.0);
  float tangent = min(sqrt(1.0 - cos_theta * cos_theta) / cos_theta, 8.0);
  depth -= texel * (u_deep_bias_texels + u_deep_slope_texels * tangent);
  vec2 t = uv * float(u_deep_size) - 0.5;
  ivec2 i = ivec2(floor(t));
  vec2 f = t - vec2(i);
  float v00 = deep_texel(face, i, depth);
  float v10 = deep_texel(face, i + ivec2(1, 0), depth);
  float v01 = deep_texel(face, i + ivec2(0, 1), depth);
  float v11 = deep_texel(face, i + ivec2(1, 1), depth);
  return mix(mix(v00, v10, f.x), mix(v01, v11, f.x), f.y);
}
