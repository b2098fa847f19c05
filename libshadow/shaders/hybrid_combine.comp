#version 450 core
// Chan-Durand hybrid, step 4: visibility per pixel, silhouette pixels from the stencil
// count, the others from the shadow map. VIZ: instead, paint the paper's Figure 6 over the
// shaded image: shadow map shadowed red, lit blue; shadow volumes shadowed black, lit green.
#include "hybrid_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0, r8ui) readonly uniform uimage2D u_classes;
#ifdef VIZ
// After the resolve, whichever mask variant ran: the final mask says what the volumes decided.
layout(binding = 1, r8) readonly uniform image2D u_mask;
layout(binding = 2, rgba8) uniform image2D u_color;
#else
layout(binding = 1, r32i) readonly uniform iimage2D u_stencil;
layout(binding = 2, r8) writeonly uniform image2D u_visibility;
#endif

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(pixel, u_size))) return;
  uint cls = imageLoad(u_classes, pixel).x;
#ifdef VIZ
  bool stencil_shadowed = imageLoad(u_mask, pixel).x < 0.75;  // 128/255 shadowed, 1 lit
  vec4 color;
  if (cls == kClassShadowed) {
    color = vec4(0.85, 0.12, 0.10, 1.0);
  } else if (cls == kClassLit) {
    color = vec4(0.15, 0.30, 0.90, 1.0);
  } else if (cls == kClassSilhouette) {
    color = stencil_shadowed ? vec4(0.0, 0.0, 0.0, 1.0) : vec4(0.10, 0.90, 0.20, 1.0);
  } else {
    color = imageLoad(u_color, pixel) * 0.5;
  }
  imageStore(u_color, pixel, color);
#else
  bool stencil_shadowed = imageLoad(u_stencil, pixel).x != 0;
  float lit = cls == kClassShadowed || (cls == kClassSilhouette && stencil_shadowed) ? 0.0 : 1.0;
  imageStore(u_visibility, pixel, vec4(lit));
#endif
}
