#version 450 core
// The shadowed pixels of a frame shaded lit first (FrameContext::shade_lit_first): drawn over
// the frame under the stencil test that passes where the volumes left a count, it shades each
// pixel whose surface faces the light as shade() shades it in shadow (the ambient term alone,
// mask shadowed, no light). The pixels that face away already are so, and the background has
// no surface.
#include "common.glsl"
uniform vec3 u_eye;  // shade.glsl's, unused here
#include "shade.glsl"

layout(binding = 0) uniform sampler2D u_albedo;  // rgb albedo; a: kLitFirstFacing below

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_mask;
layout(location = 2) out float o_visibility;

void main() {
  vec4 surface = texelFetch(u_albedo, ivec2(gl_FragCoord.xy), 0);
  if (surface.a < kLitFirstFacing) discard;
  o_color = vec4(clamp(ambient(surface.rgb), 0.0, 1.0), 1.0);
  o_mask = kMaskShadowed;
  o_visibility = 0.0;
}
