#version 450 core
// Primary visibility shared by every method that reads the surface: world position and
// eye-facing geometric normal (what the mask's facing test reads), with the shading normal and
// base colour beside them.
#include "shading_normal.glsl"
#include "surface.glsl"

layout(location = 0) out vec4 o_position;
layout(location = 1) out vec4 o_normal;
layout(location = 2) out vec4 o_albedo;

void main() {
  Surface s = visible_surface();
  o_position = vec4(s.position, 1.0);
  o_normal = vec4(s.normal, encode_shading_normal(s.shading_normal));
  o_albedo = vec4(s.albedo, 1.0);
}
