#version 450 core
// Shadow-volume fragments. Plain: no outputs (the stencil ops do the work). COUNT: add one
// per fragment to a per-pixel counter; COUNT_EARLY_DEPTH counts only fragments that pass the
// depth test (early tests), the others count every rasterized fragment.
#ifdef COUNT
#ifdef COUNT_EARLY_DEPTH
layout(early_fragment_tests) in;
#endif
layout(binding = 0, r32ui) uniform coherent uimage2D u_counts;
#endif
void main() {
#ifdef COUNT
  imageAtomicAdd(u_counts, ivec2(gl_FragCoord.xy), 1u);
#endif
}
