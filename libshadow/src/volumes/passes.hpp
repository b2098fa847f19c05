// SPDX-License-Identifier: GPL-3.0-or-later
// Every fixed-function state of the stencil-volume methods' passes, one row per pass, and the
// one function that applies a row. A reviewer checks the Everitt-Kilgard recipe here in one
// screen: the G-buffer that writes the depth the volumes test against, the volume passes
// (z-pass, z-fail, the hybrid's masked z-fail), the 32-bit recount for when the stencil could
// wrap, the untimed fragment counts, and the shading that reads the stencil. A method draws
// a pass as apply(row) and then its draw calls.
#pragma once

#include <limits>

#include "eye_depth.hpp"
#include "gl/gl.hpp"

namespace shadow {

// glStencilOpSeparate's three ops for one face.
struct StencilOps {
  GLenum stencil_fail = GL_KEEP;
  GLenum depth_fail = GL_KEEP;
  GLenum depth_pass = GL_KEEP;
};

struct PassState {
  const char* name = "";
  bool color_write = false;
  bool depth_test = false;
  GLenum depth_func = eye_depth::kNearer;
  bool depth_write = false;
  // No near or far clipping, depths clamped (see kVolumeDepthClamp below).
  bool depth_clamp = false;
  bool stencil_test = false;
  GLenum stencil_func = GL_ALWAYS;
  GLint stencil_ref = 0;
  GLuint stencil_read_mask = 0xFF;   // glStencilFunc's mask
  GLuint stencil_write_mask = 0xFF;  // glStencilMask
  StencilOps front;                  // counter-clockwise in window space
  StencilOps back;
  float offset_factor = 0.0f;  // glPolygonOffset; both 0: off
  float offset_units = 0.0f;
  // EXT_depth_bounds_test over [kDepthBoundsMin, 1]: only rows a driver with the extension
  // draws (the hybrid's computation mask).
  bool depth_bounds = false;
  bool blend = false;  // source alpha over the image
};

// Sets every state of `pass`, and face culling off (two-sided stencil needs both faces
// rasterized; the G-buffer draws both sides of every face).
void apply(const PassState& pass);

// Everitt and Kilgard (2002) name depth clamping as the alternative to the infinite far
// plane, and every row that draws volumes has it: a cap at infinity whose directions are
// nearly coplanar (a face whose plane nearly holds a point light subtends almost a
// hemisphere) is clipped into pieces whose depth rounds past the far plane, and those pieces
// were lost: measured 1,484 wrong pixels of 19,200 on a cubes view with the light 0.003 off
// a face. Near the eye nothing changes for z-fail, which counts only depths behind the
// surface; z-pass also counts faces between the eye and its near plane.
inline constexpr bool kVolumeDepthClamp = true;

// Where a side quad leaves a lit face at its silhouette edge, the quad and the face meet at
// nearly equal depths, and interpolation error can put the quad a hair in front of the face:
// the exit is then missed and a lit pixel reads as shadowed (measured: 20-50 such pixels of
// 19200 on the sample scenes' close views). Pushing every volume face slightly away would
// fix that, and keep caps that coincide with the surface failing the nearer test; the volume
// rows carry that offset, and it is 0 (off), as it has been since the first renderer.
inline constexpr float kVolumeOffsetFactor = 0.0f;
inline constexpr float kVolumeOffsetUnits = 0.0f;

// The hybrid's depth bounds: the paper's [epsilon, 1] with masked pixels moved to depth 0.
// The eye's depth is reversed (eye_depth.hpp): 0 is infinity, and every visible surface lies
// above the smallest positive float (a fixed 1e-3 would drop surfaces 1,000 near planes away).
inline constexpr double kDepthBoundsMin = std::numeric_limits<float>::min();

// The hybrid's stencil bits: bit 7 marks the pixels the shadow map decides, bit 6 those it
// shadows, and the volumes count in the low six bits.
inline constexpr GLuint kMapDecidedBit = 0x80;
inline constexpr GLuint kMapShadowedBit = 0x40;
inline constexpr GLuint kMaskedCountBits = 0x3F;

// A row with one state changed, for the variants below.
constexpr PassState with_depth_write(PassState pass) {
  pass.depth_write = true;
  return pass;
}
constexpr PassState with_depth_bounds(PassState pass) {
  pass.depth_bounds = true;
  return pass;
}
constexpr PassState reading_stencil(PassState pass, GLuint read_mask) {
  pass.stencil_read_mask = read_mask;
  return pass;
}
// The shading row of a forward frame: the nearest fragments (the last drawn of equals)
// shaded, their depth written.
constexpr PassState nearest_depth(PassState pass) {
  pass.depth_test = true;
  pass.depth_func = eye_depth::kNearerOrEqual;
  pass.depth_write = true;
  return pass;
}

// clang-format off

// Primary visibility for every method, and the depth the volume passes test against; the
// renderer clears depth and stencil (to 0) under this row.
inline constexpr PassState kGBuffer = {
    .name = "gbuffer", .color_write = true, .depth_test = true,
    .depth_func = eye_depth::kNearer, .depth_write = true};
// A frame that shades forward (Method::reads_surface false) only clears depth and stencil
// there: its shading writes the depth.
inline constexpr PassState kForwardClear = {
    .name = "gbuffer", .depth_test = true, .depth_func = eye_depth::kNearer,
    .depth_write = true};

// Z-pass: count volume faces IN FRONT of the visible surface; front faces enter (+1), back
// faces leave (-1). Wrong where the near plane cuts a volume (the eye inside a shadow).
inline constexpr PassState kZPassVolumes = {
    .name = "stencil_volumes", .depth_test = true, .depth_func = eye_depth::kNearer,
    .depth_clamp = kVolumeDepthClamp, .stencil_test = true, .stencil_func = GL_ALWAYS,
    .front = {GL_KEEP, GL_KEEP, GL_INCR_WRAP},  // depth pass: +1
    .back = {GL_KEEP, GL_KEEP, GL_DECR_WRAP},   // depth pass: -1
    .offset_factor = kVolumeOffsetFactor, .offset_units = kVolumeOffsetUnits};

// Z-fail (Everitt-Kilgard): count volume faces BEHIND the visible surface, back faces +1 and
// front faces -1, which needs closed volumes (front and back caps) and a far plane that
// never clips them: the camera projection has its far plane at infinity (frame.hpp), and
// w = 0 vertices land on it, at depth 0. Caps that coincide with the visible surface fail
// the nearer test, so a lit face counts its own cap behind it (+1 - 1 = 0).
inline constexpr PassState kZFailVolumes = {
    .name = "stencil_volumes", .depth_test = true, .depth_func = eye_depth::kNearer,
    .depth_clamp = kVolumeDepthClamp, .stencil_test = true, .stencil_func = GL_ALWAYS,
    .front = {GL_KEEP, GL_DECR_WRAP, GL_KEEP},  // depth fail: -1
    .back = {GL_KEEP, GL_INCR_WRAP, GL_KEEP},   // depth fail: +1
    .offset_factor = kVolumeOffsetFactor, .offset_units = kVolumeOffsetUnits};

// The hybrid's computation mask (hybrid_mask.frag), a full-screen pass per bit: bit 7 where
// the shadow map decides, bit 6 where it shadows. With EXT_depth_bounds_test the masked
// pixels' depth also moves out of bounds, hence the variant that writes depth.
inline constexpr PassState kComputationMask[2] = {
    {.name = "computation_mask", .depth_test = true, .depth_func = GL_ALWAYS,
     .stencil_test = true, .stencil_func = GL_ALWAYS, .stencil_ref = 0xC0,
     .stencil_write_mask = kMapDecidedBit,
     .front = {GL_KEEP, GL_KEEP, GL_REPLACE}, .back = {GL_KEEP, GL_KEEP, GL_REPLACE}},
    {.name = "computation_mask", .depth_test = true, .depth_func = GL_ALWAYS,
     .stencil_test = true, .stencil_func = GL_ALWAYS, .stencil_ref = 0xC0,
     .stencil_write_mask = kMapShadowedBit,
     .front = {GL_KEEP, GL_KEEP, GL_REPLACE}, .back = {GL_KEEP, GL_KEEP, GL_REPLACE}},
};
inline constexpr PassState kComputationMaskWithDepth[2] = {
    with_depth_write(kComputationMask[0]), with_depth_write(kComputationMask[1])};

// The hybrid's volumes: z-fail where the map does not decide (bit 7 clear), counting in the
// low six bits; with the extension also inside the depth bounds (the paper's mask).
inline constexpr PassState kMaskedZFailVolumes = {
    .name = "stencil_volumes", .depth_test = true, .depth_func = eye_depth::kNearer,
    .depth_clamp = kVolumeDepthClamp, .stencil_test = true, .stencil_func = GL_EQUAL,
    .stencil_read_mask = kMapDecidedBit, .stencil_write_mask = kMaskedCountBits,
    .front = kZFailVolumes.front, .back = kZFailVolumes.back};
inline constexpr PassState kMaskedZFailVolumesDepthBounds =
    with_depth_bounds(kMaskedZFailVolumes);

// The 32-bit recount for when the stencil could wrap (count_volumes_wide): the volumes add
// +-1 with image atomics where z-fail's depth test fails or z-pass's passes (no stencil
// writes; the hybrid's under its computation mask), then a full-screen pass sets the
// counting bits of the stencil wherever the count is not 0, so the shading reads the same
// classes.
struct WidePasses {
  PassState zfail, zpass, mark;
};
inline constexpr WidePasses kWidePasses = {
    .zfail = {.name = "wide_count", .depth_test = true, .depth_func = eye_depth::kFartherOrEqual,
              .depth_clamp = kVolumeDepthClamp},
    .zpass = {.name = "wide_count", .depth_test = true, .depth_func = eye_depth::kNearer,
              .depth_clamp = kVolumeDepthClamp},
    .mark = {.name = "wide_mark", .stencil_test = true, .stencil_func = GL_ALWAYS,
             .stencil_ref = 0xFF, .front = {GL_KEEP, GL_KEEP, GL_REPLACE},
             .back = {GL_KEEP, GL_KEEP, GL_REPLACE}},
};
inline constexpr WidePasses kMaskedWidePasses = {
    .zfail = {.name = "wide_count", .depth_test = true, .depth_func = eye_depth::kFartherOrEqual,
              .depth_clamp = kVolumeDepthClamp, .stencil_test = true, .stencil_func = GL_EQUAL,
              .stencil_read_mask = kMapDecidedBit, .stencil_write_mask = kMaskedCountBits},
    .zpass = {},  // the hybrid counts z-fail only
    .mark = {.name = "wide_mark", .stencil_test = true, .stencil_func = GL_ALWAYS,
             .stencil_ref = 0xFF, .stencil_write_mask = kMaskedCountBits,
             .front = {GL_KEEP, GL_KEEP, GL_REPLACE}, .back = {GL_KEEP, GL_KEEP, GL_REPLACE}},
};
inline constexpr WidePasses kMaskedWidePassesDepthBounds = {
    .zfail = with_depth_bounds(kMaskedWidePasses.zfail),
    .zpass = {},
    .mark = with_depth_bounds(kMaskedWidePasses.mark)};

// Untimed fragment counts (count_volume_fragments): every fragment, then those in front of
// the visible surface; the stencil is left alone.
inline constexpr PassState kCountFragments = {
    .name = "count_fragments", .depth_clamp = kVolumeDepthClamp};
inline constexpr PassState kCountFragmentsInFront = {
    .name = "count_fragments", .depth_test = true, .depth_func = eye_depth::kNearer,
    .depth_clamp = kVolumeDepthClamp};

// The shading (FrameContext::resolve) without and with the stencil: stencil 0 lit, else
// shadowed. The hybrid's reads every bit but bit 7, its computation mask.
inline constexpr PassState kShade = {.name = "shade", .color_write = true};
inline constexpr PassState kStencilShade[2] = {
    {.name = "shade", .color_write = true, .stencil_test = true, .stencil_func = GL_EQUAL},
    {.name = "shade", .color_write = true, .stencil_test = true, .stencil_func = GL_NOTEQUAL},
};
inline constexpr PassState kMaskedStencilShade[2] = {
    reading_stencil(kStencilShade[0], 0xFF & ~kMapDecidedBit),
    reading_stencil(kStencilShade[1], 0xFF & ~kMapDecidedBit)};
// The forward frame's shading draws the scene, not a full-screen triangle: kShade at the
// nearest depth (nearest_depth). Where volumes are counted, it is shaded lit first and the
// stencil's shadowed row is shaded again full-screen (lit_first_shadowed.frag).

// --viz volumes: the volumes blended over the image, hidden by the scene.
inline constexpr PassState kVolumeOverlay = {
    .name = "volume_overlay", .color_write = true, .depth_test = true,
    .depth_func = eye_depth::kNearer, .depth_clamp = kVolumeDepthClamp, .blend = true};

// clang-format on

}  // namespace shadow
