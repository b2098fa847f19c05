#version 450 core
// Primary visibility shared by every method: world position and eye-facing geometric normal.
in vec3 v_world;
flat in vec3 v_normal;
flat in vec3 v_albedo;

uniform vec3 u_eye;

layout(location = 0) out vec4 o_position;
layout(location = 1) out vec4 o_normal;
layout(location = 2) out vec4 o_albedo;

void main() {
  vec3 n = v_normal;
  if (dot(n, u_eye - v_world) < 0.0) n = -n;
  o_position = vec4(v_world, 1.0);
  o_normal = vec4(n, 0.0);
  o_albedo = vec4(v_albedo, 1.0);
}
