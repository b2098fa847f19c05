#version 450 core
// Discrete clamping's occlusion queries (cc/slicing.cpp, Lloyd et al. 2004 §3.2.2), every
// caster and slice at once, per pixel rather than per rasterized box: a grid over the light's
// image lists the casters whose (grown) light rectangle meets each cell (the border cells
// also those reaching past the grid). The pixel's surface
// point X (G-buffer position) looks up its cell and, for each caster listed there whose
// region (rectangle, depths zmin..zmax) holds X, marks the slice of the pixel and,
// conservatively (§3.2.3), any slice within u_eps of it: flags[caster * u_slices + slice].
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) readonly buffer CellStart { uint cell_start[]; };
layout(std430, binding = 1) readonly buffer CellItems { uint cell_items[]; };
layout(std430, binding = 2) buffer Flags { uint flags[]; };
// Per caster: its light rectangle (min x, min y, max x, max y) and (zmin, zmax, -, -).
layout(std430, binding = 3) readonly buffer Regions { vec4 regions[]; };

layout(binding = 0) uniform sampler2D u_position;
layout(binding = 1) uniform sampler2D u_normal;
uniform vec4 u_light;  // homogeneous: (position, 1) or (toward the light, 0)
uniform ivec2 u_view_size;
uniform vec2 u_direction;  // the image direction across the strips (NDC)
uniform float u_s0;        // the first plane's offset along u_direction (NDC)
uniform float u_ds;        // the strips' width (NDC)
uniform float u_eps;       // the conservative margin (NDC)
uniform int u_slices;
uniform int u_orthographic;
// The light's views (1, or a point light's six cube faces), each with its grid; a caster's
// region is given in its own view and listed in that view's grid only.
uniform int u_views;
uniform vec3 u_origin[6];
uniform vec3 u_u[6];
uniform vec3 u_v[6];
uniform vec3 u_axis[6];
uniform vec4 u_grid[6];     // light-image origin (x, y) and cell size (w, h)
uniform vec2 u_margin;      // (image units, depth units) added to every region
uniform int u_grid_cells;   // per side

void main() {
  const ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(pixel, u_view_size))) return;
  const vec4 p = texelFetch(u_position, pixel, 0);
  if (p.w == 0.0) return;  // no surface
  // A surface facing away from the light is unlit whatever the volumes say (its mask class
  // comes from the same normal, resolve.frag); a little slack keeps the float tests apart.
  const vec3 to_light = u_light.xyz - p.xyz * u_light.w;
  if (dot(texelFetch(u_normal, pixel, 0).xyz, to_light) < -1e-3 * length(to_light)) return;
  const vec2 ndc = (vec2(pixel) + 0.5) / vec2(u_view_size) * 2.0 - 1.0;
  const float s = (dot(u_direction, ndc) - u_s0) / u_ds;
  const int lo = clamp(int(floor(s - u_eps / u_ds)), 0, u_slices - 1);
  const int hi = clamp(int(floor(s + u_eps / u_ds)), 0, u_slices - 1);
  for (int v = 0; v < u_views; ++v) {
    vec3 l;
    if (u_orthographic != 0) {
      l = vec3(dot(u_u[v], p.xyz), dot(u_v[v], p.xyz), dot(u_axis[v], p.xyz));
    } else {
      const vec3 d = p.xyz - u_origin[v];
      l.z = dot(u_axis[v], d);
      if (l.z <= 0.0) continue;  // behind this view: none of its casters shadows it
      l.xy = vec2(dot(u_u[v], d), dot(u_v[v], d)) / l.z;
    }
    // Points past the grid look in its border cells, where the casters reaching past it are.
    const ivec2 cell = ivec2(
        clamp(floor((l.xy - u_grid[v].xy) / u_grid[v].zw), vec2(0.0), vec2(u_grid_cells - 1)));
    const uint c = uint((v * u_grid_cells + cell.y) * u_grid_cells + cell.x);
    for (uint k = cell_start[c]; k < cell_start[c + 1u]; ++k) {
      const uint item = cell_items[k];
      const vec4 rect = regions[2u * item];
      const vec2 depths = regions[2u * item + 1u].xy;
      if (any(lessThan(l.xy, rect.xy - u_margin.x)) ||
          any(greaterThan(l.xy, rect.zw + u_margin.x)) || l.z < depths.x - u_margin.y ||
          l.z > depths.y + u_margin.y) {
        continue;
      }
      for (int j = lo; j <= hi; ++j) flags[item * uint(u_slices) + uint(j)] = 1u;
    }
  }
}
