#version 450 core
// Irregular z-buffer, last step (Johnson et al. 2005, §4): a sample is shadowed iff the
// nearest blocker depth on its light ray is below its own, Znear < Zp. Writes the R8
// visibility image resolve reads (1 lit, 0 shadowed); pixels without a sample are lit here
// and classified by resolve.
layout(local_size_x = 8, local_size_y = 8) in;
#include "izb_common.glsl"

layout(r8, binding = 0) writeonly uniform image2D u_visibility;

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (pixel.x >= u_size.x || pixel.y >= u_size.y) return;
  uint i = sample_index();
  Sample s = samples[i];
  float lit = 1.0;
  if (s.cell != kEmpty && uintBitsToFloat(znear[i]) < sample_depth(vec3(s.ox, s.oy, s.oz))) {
    lit = 0.0;
  }
  imageStore(u_visibility, pixel, vec4(lit));
}
