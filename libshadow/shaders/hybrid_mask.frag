#version 450 core
// The hybrid's computation mask for the rasterized variant (hybrid.cpp, --hybrid-mask
// stencil): drawn twice over the frame, marking stencil bit 7 at every pixel the shadow map
// decides (u_select 0) and bit 6 at those it calls shadowed (u_select 1), so that the volumes
// update the low bits only at silhouette pixels. DEPTH_BOUNDS: the paper's mask, also
// moving the marked pixels' depth to 0 outside the depth bounds [epsilon, 1], so that the
// hardware drops their fragments before the stencil test (EXT_depth_bounds_test).
#include "hybrid_common.glsl"

layout(binding = 0) uniform usampler2D u_classes;
uniform int u_select;

void main() {
  uint cls = texelFetch(u_classes, ivec2(gl_FragCoord.xy), 0).x;
  if (cls == kClassSilhouette || (u_select == 1 && cls != kClassShadowed)) discard;
#ifdef DEPTH_BOUNDS
  gl_FragDepth = 0.0;
#endif
}
