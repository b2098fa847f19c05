// One shadow-volume triangle as the hybrid's compute rasterizer sees it, from the eye.
// Vertices are homogeneous (w = 0 at infinity); p_i = v_i.xyz - v_i.w * eye is the direction
// from the eye to vertex i, so a ray direction d lies in the triangle's cone iff the three
// edge values dot(n_ij, d), n_ij = cross(p_i, p_j), share the sign of det = dot(p0, n12)
// (negative: counter-clockwise on screen, a front face). Each edge normal is computed from
// its lower-index end, as cross(p_lo, v_hi - v_lo) for two finite ends (the same plane
// without the cancellation of crossing two long, nearly parallel vectors: measured, that cut
// 40 pixels of 786,432 on knot where the test parted from the GL rasterizer), and negated
// for the other direction; with `precise`, the edge values of two triangles sharing an edge
// are exact negatives of each other, so that the tie rule in hybrid_raster.comp gives every
// pixel on a shared edge to exactly one of them.
layout(std430, binding = 3) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 4) readonly buffer Indices { uint indices[]; };

uniform vec3 u_eye;
// Eye rays through pixel coordinates: ray(x, y) = dx * x + dy * y + origin (up to a positive
// factor), so an edge plane through the eye is a 2D edge function a x + b y + c.
uniform vec3 u_ray_dx;
uniform vec3 u_ray_dy;
uniform vec3 u_ray_origin;

struct VolumeTriangle {
  uint i[3];
  vec4 v[3];
  vec3 n01, n12, n20;
  float det;
};

vec3 edge_normal(uint ia, vec4 va, uint ib, vec4 vb) {
  bool reversed = ib < ia;
  vec4 lo = reversed ? vb : va;
  vec4 hi = reversed ? va : vb;
  precise vec3 p_lo = lo.xyz - lo.w * u_eye;
  precise vec3 toward_hi = lo.w != 0.0 && hi.w != 0.0 ? hi.xyz - lo.xyz : hi.xyz - hi.w * u_eye;
  precise vec3 n = cross(p_lo, toward_hi);
  return reversed ? -n : n;
}

VolumeTriangle load_volume_triangle(uint tri) {
  VolumeTriangle t;
  for (int k = 0; k < 3; ++k) {
    t.i[k] = indices[3u * tri + uint(k)];
    t.v[k] = positions[t.i[k]];
  }
  t.n01 = edge_normal(t.i[0], t.v[0], t.i[1], t.v[1]);
  t.n12 = edge_normal(t.i[1], t.v[1], t.i[2], t.v[2]);
  t.n20 = edge_normal(t.i[2], t.v[2], t.i[0], t.v[0]);
  t.det = dot(t.v[0].xyz - t.v[0].w * u_eye, t.n12);
  return t;
}

// The triangle's edges as 2D edge functions of pixel coordinates, oriented so that the
// inside is >= 0 whichever way the triangle faces (for culling; the exact test is 3D).
void pixel_edges(VolumeTriangle t, out vec3 edges[3]) {
  float s = sign(t.det);
  vec3 normals[3] = vec3[3](t.n01 * s, t.n12 * s, t.n20 * s);
  for (int k = 0; k < 3; ++k) {
    edges[k] = vec3(dot(normals[k], u_ray_dx), dot(normals[k], u_ray_dy),
                    dot(normals[k], u_ray_origin));
  }
}
