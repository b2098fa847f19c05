// The shading normal rides in the geometric normal target's spare w, so that the G-buffer
// keeps three targets: octahedral, 11 bits a component, stored as the integer
// 1 + x + 2048 y (exact in a float); 0 means "none: shade with the geometric normal".
float encode_shading_normal(vec3 n) {
  float length_1 = abs(n.x) + abs(n.y) + abs(n.z);
  if (!(length_1 > 1e-20)) return 0.0;
  n /= length_1;
  vec2 o = n.z >= 0.0 ? n.xy : (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
  uvec2 q = uvec2(clamp(round((o * 0.5 + 0.5) * 2047.0), 0.0, 2047.0));
  return float(1u + q.x + 2048u * q.y);
}

// What decode_shading_normal(encode_shading_normal(n), geometric) gives, to within the code's
// rounding.
vec3 unit_shading_normal(vec3 n, vec3 geometric) {
  return abs(n.x) + abs(n.y) + abs(n.z) > 1e-20 ? normalize(n) : geometric;
}

vec3 decode_shading_normal(float w, vec3 geometric) {
  if (w < 0.5) return geometric;
  uint k = uint(w) - 1u;
  vec2 o = vec2(float(k % 2048u), float(k / 2048u)) / 2047.0 * 2.0 - 1.0;
  vec3 n = vec3(o, 1.0 - abs(o.x) - abs(o.y));
  if (n.z < 0.0) n.xy = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
  return normalize(n);
}
