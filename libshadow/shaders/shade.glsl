// The shading and the mask classes of one visible point, shared by the full-screen resolve
// (resolve.frag, from the G-buffer) and the forward shading (forward.frag, from the fragment).
// Visibility source by define: SHADOW_STENCIL (drawn twice under the stencil test, u_shadowed 0
// or 1), SHADOW_MAP_2D, SHADOW_CUBE, SHADOW_TEXTURE, SHADOW_DEEP (deep_lookup.glsl), none (all
// lit). PCF: 3x3 taps of the hardware 2x2 compare. Needs common.glsl, shadow_lookup.glsl and a
// `uniform vec3 u_eye`.
uniform float u_bias;

#if defined(SHADOW_STENCIL)
uniform float u_shadowed;
#elif defined(SHADOW_MAP_2D)
layout(binding = 3) uniform sampler2DShadow u_shadow_map;
#elif defined(SHADOW_CUBE)
layout(binding = 3) uniform samplerCubeShadow u_shadow_cube;
#elif defined(SHADOW_TEXTURE)
layout(binding = 3) uniform sampler2D u_visibility;
#elif defined(SHADOW_DEEP)
#include "deep_lookup.glsl"
#endif

// p the surface point, n its geometric normal (facing the light where this is called).
float visibility(vec3 p, vec3 n) {
#if defined(SHADOW_STENCIL)
  return 1.0 - u_shadowed;
#elif defined(SHADOW_MAP_2D)
  vec3 c = shadow_map_coord(p);
  if (outside_shadow_map(c)) return 1.0;
  c.z -= u_bias;
#ifdef PCF
  vec2 texel = 1.0 / vec2(textureSize(u_shadow_map, 0));
  float sum = 0.0;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) sum += texture(u_shadow_map, vec3(c.xy + vec2(x, y) * texel, c.z));
  return sum / 9.0;
#else
  return texture(u_shadow_map, c);
#endif
#elif defined(SHADOW_CUBE)
  vec3 v = p - u_light.xyz;
  float depth = shadow_cube_depth(v) - u_bias;
#ifdef PCF
  float sum = 0.0;
  vec3 axis1 = normalize(cross(v, abs(v.y) < 0.9 * length(v) ? vec3(0, 1, 0) : vec3(1, 0, 0)));
  vec3 axis2 = cross(normalize(v), axis1);
  vec3 a = abs(v);
  float step_size = 2.0 * max(a.x, max(a.y, a.z)) / float(textureSize(u_shadow_cube, 0).x);
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x)
      sum += texture(u_shadow_cube, vec4(v + (axis1 * x + axis2 * y) * step_size, depth));
  return sum / 9.0;
#else
  return texture(u_shadow_cube, vec4(v, depth));
#endif
#elif defined(SHADOW_TEXTURE)
  return texelFetch(u_visibility, ivec2(gl_FragCoord.xy), 0).r;
#elif defined(SHADOW_DEEP)
  return deep_visibility(p, n);
#else
  return 1.0;
#endif
}

// The light-free term: all that a shadowed or facing-away point receives.
vec3 ambient(vec3 albedo) {
  return 0.18 * albedo;
}

// The albedo target's alpha in a frame shaded lit first (forward.frag's LIT_FIRST): 1 where
// the surface faces the light, half where it faces away, 0 where no surface is; a texel at
// least this faces the light.
const float kLitFirstFacing = 0.75;

// x^48 by squaring: a software rasterizer pays for pow's log and exp in every fragment.
float pow48(float x) {
  float x2 = x * x, x4 = x2 * x2, x8 = x4 * x4, x16 = x8 * x8;
  return x16 * x16 * x16;
}

// Blinn-Phong with ambient and the light, in linear colour (the colour target is sRGB: the
// store encodes it, cheaper than a pow per channel); the mask class from the geometric
// normal `n` and the spot cone; the light's visibility (0 where it faces away).
void shade(vec3 p, vec3 n, vec3 shading, vec3 albedo, out vec4 color_out, out float mask,
           out float light_visibility) {
  vec3 l = to_light(p);
  float n_dot_l = dot(n, l);
  float cone = cone_factor(l);
  vec3 color = ambient(albedo);
  if (n_dot_l <= 0.0 || cone <= 0.0) {
    mask = kMaskFacingAway;
    light_visibility = 0.0;
  } else {
    float v = visibility(p, n);
    mask = v < 0.5 ? kMaskShadowed : kMaskLit;
    light_visibility = v;
    vec3 h = normalize(l + normalize(u_eye - p));
    float spec = pow48(max(dot(shading, h), 0.0));
    color += v * cone * u_light_color * (albedo * max(dot(shading, l), 0.0) + 0.25 * spec);
  }
  color_out = vec4(clamp(color, 0.0, 1.0), 1.0);
}
