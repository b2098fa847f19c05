#version 450 core
// Primary visibility shared by every method: world position and eye-facing geometric normal
// (what the mask's facing test reads), with the shading normal and base colour beside them.
#include "shading_normal.glsl"

in vec3 v_world;
flat in vec3 v_normal;
flat in vec3 v_albedo;
in vec3 v_shading_normal;
in vec2 v_uv;

uniform vec3 u_eye;
layout(binding = 0) uniform sampler2D u_base_color;  // sRGB texture, or 1x1 white

layout(location = 0) out vec4 o_position;
layout(location = 1) out vec4 o_normal;
layout(location = 2) out vec4 o_albedo;

void main() {
  vec3 n = v_normal;
  // A back face is shaded as its front turned round, whether or not its material is
  // doubleSided: every surface here receives shadows, so none is culled.
  bool back = dot(n, u_eye - v_world) < 0.0;
  if (back) n = -n;
  o_position = vec4(v_world, 1.0);
  o_normal = vec4(n, encode_shading_normal(back ? -v_shading_normal : v_shading_normal));
  o_albedo = vec4(v_albedo * texture(u_base_color, v_uv).rgb, 1.0);
}
