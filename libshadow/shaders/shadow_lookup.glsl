// Where a world point falls in the light's depth map, shared by the resolve and the hybrid's
// classification so that both compare exactly the same numbers. Needs common.glsl (u_light).
#if defined(SHADOW_MAP_2D)
uniform mat4 u_shadow_from_world;
// [0,1]^3 map coordinates and window depth; outside() when the map does not cover p.
// A point behind a perspective view's light (w <= 0: a point light's one 2D view covers less
// than the space around it) is outside too.
vec3 shadow_map_coord(vec3 p) {
  vec4 s = u_shadow_from_world * vec4(p, 1.0);
  if (!(s.w > 0.0)) return vec3(-1.0);
  return s.xyz / s.w;
}
bool outside_shadow_map(vec3 c) {
  return any(lessThan(c.xy, vec2(0.0))) || any(greaterThan(c.xy, vec2(1.0)));
}
#elif defined(SHADOW_CUBE)
uniform float u_cube_near;
uniform float u_cube_far;
// Window depth of a 90-degree perspective cube face at view depth `major` (the largest
// component of p - light).
float shadow_cube_depth(vec3 v) {
  vec3 a = abs(v);
  float major = max(a.x, max(a.y, a.z));
  float n = u_cube_near, f = u_cube_far;
  float ndc = (f + n) / (f - n) - 2.0 * f * n / ((f - n) * major);
  return ndc * 0.5 + 0.5;
}
#endif
