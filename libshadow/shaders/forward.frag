#version 450 core
// Forward shading: each visible scene fragment (the nearest) shaded as the
// full-screen resolve would shade it from the G-buffer, with the base colour rounded to the
// G-buffer's 8 bits: the same mask, and the same image to within the rounding of the
// G-buffer's 22-bit shading normal, which this pass does not emulate (its code and decode cost
// a software rasterizer more than the rest of the shading), without the G-buffer's three
// targets and its full-screen pass. LIT_FIRST: the frame is shaded lit before its volumes are
// counted (FrameContext::shade_lit_first), and the albedo and the facing go to a fourth target
// for lit_first_shadowed.frag.
#include "common.glsl"
#include "shadow_lookup.glsl"
#include "shading_normal.glsl"
#include "surface.glsl"
#include "shade.glsl"

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_mask;
layout(location = 2) out float o_visibility;
#ifdef LIT_FIRST
layout(location = 3) out vec4 o_albedo;
#endif

void main() {
  Surface s = visible_surface();
  vec3 albedo = round(clamp(s.albedo, 0.0, 1.0) * 255.0) / 255.0;  // as RGBA8 stores it
  shade(s.position, s.normal, unit_shading_normal(s.shading_normal, s.normal), albedo, o_color,
        o_mask, o_visibility);
#ifdef LIT_FIRST
  o_albedo = vec4(albedo, o_visibility > 0.0 ? 1.0 : 0.5);
#endif
}
