#version 450 core
// Conservative depth-map rasterization: every texel a blocker triangle touches gets a depth.
// The triangle is overestimated as in Hasselgren, Akenine-Moller and Ohlsson, "Conservative
// Rasterization", GPU Gems 2 ch. 42: each edge is pushed out by the texel's half diagonal
// in the edge's normal direction (h (|nx| + |ny|)), the new corners are the intersections of
// neighbouring edges (limited to a few texels for slivers), and the depth continues the
// triangle's plane. The hybrid uses it so that a blocker thinner than a texel still marks
// the texels it crosses (the paper's Figure 9 misses them). Depths are not clamped here:
// a grown corner's plane depth may lie before the near plane, and clamping it per vertex
// tilted the triangle's plane (a deeper depth over the texels beside it: "lit" where rt had
// shadow, measured on a point light over the corridor); the map is drawn with
// GL_DEPTH_CLAMP instead, which clamps per fragment, to the nearest. Triangles reaching behind the
// light's plane (w <= 0) pass unchanged.
// INNER: the underestimate instead, every edge pulled in by the half diagonal, so that only
// texels the triangle covers wholly get its depth (a triangle too thin for any is dropped,
// as are those reaching behind the light's plane). The hybrid trusts "shadowed" only there,
// so that a gap between blockers narrower than a texel is never taken for shadow.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

uniform float u_half_texel;  // half a texel in NDC: 1 / size
const float kMaxGrowth = 8.0;  // half texels a corner may move

void main() {
  vec4 c[3] = vec4[3](gl_in[0].gl_Position, gl_in[1].gl_Position, gl_in[2].gl_Position);
  bool grow = c[0].w > 0.0 && c[1].w > 0.0 && c[2].w > 0.0;
  vec3 p[3];
  float area = 0.0;
  if (grow) {
    for (int k = 0; k < 3; ++k) p[k] = c[k].xyz / c[k].w;
    area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
    grow = abs(area) > 1e-14;
  }
  if (!grow) {
#ifdef INNER
    return;  // covers no texel wholly that we could vouch for
#endif
    for (int k = 0; k < 3; ++k) {
      gl_Position = c[k];
      EmitVertex();
    }
    EndPrimitive();
    return;
  }
  // Edge k runs from p[k] to p[k + 1]; n . x + d = 0 is the pushed-out line, > 0 outside.
  float orientation = sign(area);
  vec3 lines[3];
  for (int k = 0; k < 3; ++k) {
    vec2 e = p[(k + 1) % 3].xy - p[k].xy;
    vec2 n = orientation * vec2(e.y, -e.x);
#ifdef INNER
    lines[k] = vec3(n, -dot(n, p[k].xy) + u_half_texel * (abs(n.x) + abs(n.y)));
#else
    lines[k] = vec3(n, -dot(n, p[k].xy) - u_half_texel * (abs(n.x) + abs(n.y)));
#endif
  }
  // The depth plane z = z0 + a (x - x0) + b (y - y0).
  vec3 normal = cross(p[1] - p[0], p[2] - p[0]);
  vec2 slope = -normal.xy / normal.z;
#ifdef INNER
  // The pulled-in lines' corners. The lines keep their directions, so their triangle is the
  // original scaled about a centre; pulled in past its inradius the scale turns negative,
  // which in the plane is a half turn (same orientation, but outside and possibly huge): keep
  // the triangle only while every edge still points the original way.
  vec2 q[3];
  for (int k = 0; k < 3; ++k) {
    vec3 corner = cross(lines[(k + 2) % 3], lines[k]);
    if (abs(corner.z) <= 1e-20) return;
    q[k] = corner.xy / corner.z;
  }
  for (int k = 0; k < 3; ++k) {
    int j = (k + 1) % 3;
    if (!(dot(q[j] - q[k], p[j].xy - p[k].xy) > 0.0)) return;  // thinner than a texel
  }
  for (int k = 0; k < 3; ++k) {
    float z = p[0].z + dot(slope, q[k] - p[0].xy);
    gl_Position = vec4(q[k], z, 1.0);
    EmitVertex();
  }
  EndPrimitive();
  return;
#endif
  for (int k = 0; k < 3; ++k) {
    vec3 corner = cross(lines[(k + 2) % 3], lines[k]);  // the lines into and out of corner k
    vec2 xy = p[k].xy;
    if (abs(corner.z) > 1e-20) {
      vec2 moved = corner.xy / corner.z - p[k].xy;
      float limit = kMaxGrowth * u_half_texel;
      float length_moved = length(moved);
      xy += length_moved > limit ? moved * (limit / length_moved) : moved;
    }
    // Nearer by the plane's rise over half a texel's diagonal: a texel the triangle only
    // touches gets no deeper a depth than the triangle has inside it, so that "lit" read
    // from this map is never wrong (the polygon offset still keeps receivers off themselves).
    float z = p[0].z + dot(slope, xy - p[0].xy) - (abs(slope.x) + abs(slope.y)) * u_half_texel;
    gl_Position = vec4(xy, z, 1.0);
    EmitVertex();
  }
  EndPrimitive();
}
