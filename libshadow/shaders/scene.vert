#version 450 core
// Every camera-space draw (G-buffer and shadow volumes) uses this shader, so that shadow-volume
// caps land on exactly the depths the G-buffer stored (invariant + identical arithmetic).
// Volumes bind positions only; the other attributes then read as zero and go unused.
layout(location = 0) in vec4 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_albedo;
layout(location = 3) in vec3 a_shading_normal;
layout(location = 4) in vec2 a_uv;
layout(location = 5) in vec2 a_cutout;

uniform mat4 u_clip_from_world;

invariant gl_Position;
out vec3 v_world;
flat out vec3 v_normal;
flat out vec3 v_albedo;
out vec3 v_shading_normal;
out vec2 v_uv;
flat out vec2 v_cutout;

void main() {
  gl_Position = u_clip_from_world * a_position;
  v_world = a_position.xyz;
  v_normal = a_normal;
  v_albedo = a_albedo;
  v_shading_normal = a_shading_normal;
  v_uv = a_uv;
  v_cutout = a_cutout;
}
