#version 450 core
// Discrete clamping's occlusion queries (cc_slicing.cpp, Lloyd et al. 2004 §3.2.2), every
// caster and slice at once. Instance i draws the light-frustum piece over caster u_items[i]'s
// light-image rectangle (from its zmin to the scene's far depth), which holds the caster's
// whole shadow volume. A fragment whose pixel shows a surface point X (G-buffer position)
// inside that piece marks the slice of its pixel, and, conservatively (§3.2.3), any slice
// within u_eps of it: flags[caster * u_slices + slice].
layout(std430, binding = 2) buffer Flags { uint flags[]; };
// Per caster: its light rectangle (min x, min y, max x, max y) and (zmin, -, -, -).
layout(std430, binding = 3) readonly buffer Regions { vec4 regions[]; };

layout(binding = 0) uniform sampler2D u_position;
uniform vec2 u_view_size;
uniform vec2 u_direction;  // the image direction across the strips (NDC)
uniform float u_s0;        // the first plane's offset along u_direction (NDC)
uniform float u_ds;        // the strips' width (NDC)
uniform float u_eps;       // the conservative margin (NDC)
uniform int u_slices;
uniform int u_orthographic;
uniform vec3 u_origin;
uniform vec3 u_u;
uniform vec3 u_v;
uniform vec3 u_axis;
uniform vec2 u_margin;  // (image units, depth units) added to every region

flat in uint v_item;

void main() {
  const vec4 p = texelFetch(u_position, ivec2(gl_FragCoord.xy), 0);
  if (p.w == 0.0) return;  // no surface
  vec3 l;
  if (u_orthographic != 0) {
    l = vec3(dot(u_u, p.xyz), dot(u_v, p.xyz), dot(u_axis, p.xyz));
  } else {
    const vec3 d = p.xyz - u_origin;
    l.z = dot(u_axis, d);
    if (l.z <= 0.0) return;
    l.xy = vec2(dot(u_u, d), dot(u_v, d)) / l.z;
  }
  const vec4 rect = regions[2u * v_item];
  const float zmin = regions[2u * v_item + 1u].x;
  if (any(lessThan(l.xy, rect.xy - u_margin.x)) || any(greaterThan(l.xy, rect.zw + u_margin.x)) ||
      l.z < zmin - u_margin.y) {
    return;
  }
  const vec2 ndc = gl_FragCoord.xy / u_view_size * 2.0 - 1.0;
  const float s = (dot(u_direction, ndc) - u_s0) / u_ds;
  const int lo = clamp(int(floor(s - u_eps / u_ds)), 0, u_slices - 1);
  const int hi = clamp(int(floor(s + u_eps / u_ds)), 0, u_slices - 1);
  for (int k = lo; k <= hi; ++k) flags[v_item * uint(u_slices) + uint(k)] = 1u;
}
