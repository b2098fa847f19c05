#version 450 core
// Shading and mask classification from the G-buffer (shade.glsl), one full-screen pass.
#include "common.glsl"
#include "shadow_lookup.glsl"
#include "shading_normal.glsl"

layout(binding = 0) uniform sampler2D u_position;
layout(binding = 1) uniform sampler2D u_normal;
layout(binding = 2) uniform sampler2D u_albedo;
uniform vec3 u_eye;
uniform vec4 u_background;

#include "shade.glsl"

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_mask;
layout(location = 2) out float o_visibility;

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  vec4 position = texelFetch(u_position, pixel, 0);
  if (position.w == 0.0) {
    o_color = u_background;
    o_mask = kMaskBackground;
    o_visibility = 0.0;
    return;
  }
  // The geometric normal decides the mask (facing away or not), the shading normal the colour.
  vec4 normals = texelFetch(u_normal, pixel, 0);
  vec3 albedo = texelFetch(u_albedo, pixel, 0).rgb;
  shade(position.xyz, normals.xyz, decode_shading_normal(normals.w, normals.xyz), albedo, o_color,
        o_mask, o_visibility);
}
