#version 450 core
// Shadow-volume fragments. Plain: no outputs (the stencil ops do the work). COUNT: add one
// per fragment to a per-pixel counter; COUNT_EARLY_DEPTH counts only fragments that pass the
// depth test (early tests), the others count every rasterized fragment.
// The 32-bit count for when the stencil could wrap (volumes/buffers.hpp, count_volumes_wide):
// WIDE_COUNT adds u_front for a front face and -u_front for a back face, after the early depth
// (and stencil) tests; WIDE_MARK, drawn over the frame, passes only where that count is not 0,
// for the stencil to mark.
#if defined(COUNT_EARLY_DEPTH) || defined(WIDE_COUNT)
layout(early_fragment_tests) in;
#endif
#if defined(COUNT) || defined(WIDE_COUNT) || defined(WIDE_MARK)
layout(binding = 0, r32ui) uniform coherent uimage2D u_counts;
#endif
#ifdef WIDE_COUNT
uniform int u_front;
#endif
void main() {
#ifdef COUNT
  imageAtomicAdd(u_counts, ivec2(gl_FragCoord.xy), 1u);
#endif
#ifdef WIDE_COUNT
  // Two's complement: the unsigned sum wraps to the signed count.
  imageAtomicAdd(u_counts, ivec2(gl_FragCoord.xy), uint(gl_FrontFacing ? u_front : -u_front));
#endif
#ifdef WIDE_MARK
  if (imageLoad(u_counts, ivec2(gl_FragCoord.xy)).x == 0u) discard;
#endif
}
