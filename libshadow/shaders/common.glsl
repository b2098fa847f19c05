// Shared by the shading passes: the light and the mask classes of shadow/mask.hpp.
uniform vec4 u_light;          // homogeneous: (position, 1) or (toward the light, 0)
uniform vec3 u_light_dir;      // where a spot shines (unit)
uniform float u_cos_outer;     // spot cone; -2 for lights without a cone
uniform float u_cos_inner;
uniform vec3 u_light_color;

const float kMaskBackground = 0.0;
const float kMaskFacingAway = 64.0 / 255.0;
const float kMaskShadowed = 128.0 / 255.0;
const float kMaskLit = 1.0;

vec3 to_light(vec3 p) { return normalize(u_light.xyz - u_light.w * p); }

// 0 outside the cone (or facing away), 1 inside the inner cone; `l` = to_light(p), which the
// callers have at hand.
float cone_factor(vec3 l) {
  if (u_cos_outer < -1.5) return 1.0;
  float c = dot(-l, u_light_dir);
  if (c <= u_cos_outer) return 0.0;
  return smoothstep(u_cos_outer, max(u_cos_inner, u_cos_outer + 1e-4), c);
}
