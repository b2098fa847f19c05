// SPDX-License-Identifier: GPL-3.0-or-later
// A shadow method: one small interface, one file per method in src/methods/, one table.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "geom/error.hpp"
#include "geom/kd_split.hpp"
#include "shadow/stats.hpp"

namespace shadow {

// Renderer internals a method works on (src/gpu_scene.hpp, src/frame_context.hpp): the
// uploaded scene with its blockers, and one frame's G-buffer, matrices and pass timer.
class GpuScene;
class FrameContext;

enum class Viz {
  kNone,
  kOverdraw,    // heat map of shadow-volume fragments per pixel (Chan-Durand Fig. 10a)
  kVolumes,     // the shadow volumes drawn translucent over the shaded image
  kSilhouette,  // hybrid: the pixel classes of Chan-Durand Fig. 6 (silhouette pixels, Fig. 10b)
  kSamples,     // izb: the samples' density in the light view(s) (Johnson et al. Fig. 6)
  kTiles,       // asm: the level of the shadow-map tile each pixel looked up, tile edges dark
  kVisibility,  // the visibility image in grey (dsm's deep shadow map lookups, rt's
                // transmittance; any method's)
};

// Where the irregular z-buffer (izb) runs: GL compute shaders or the CPU (TBB).
enum class IzbBackend { kGl, kCpu };

// How the hybrid confines the shadow volumes to silhouette pixels (hybrid.cpp).
enum class HybridMask {
  kAuto,     // kStencil (measured faster on llvmpipe; the paper's depth bounds on GPUs)
  kCompute,  // compute passes test the volume triangles at the silhouette pixels only
  kStencil,  // the GL rasterizer with a stencil mask (+ the depth-bounds test if present)
};

enum class CcClamping { kContinuous, kDiscrete, kBoth };

// Options every method receives; a method reads the ones that concern it.
struct MethodOptions {
  int shadow_map_size = 2048;   // texels per side (per cube face for point lights)
  bool pcf = false;             // 3x3 percentage-closer filtering (the mask thresholds at 0.5)
  float bias_slope = 2.0f;      // sm: glPolygonOffset factor (the hybrid needs no bias)
  float bias_units = 4.0f;      // sm: glPolygonOffset units
  bool count_fragments = true;  // run the untimed counting passes for sv_fragments & co.
  Viz viz = Viz::kNone;
  // hybrid: classify with a second, conservatively rasterized map too, so that blockers
  // thinner than a texel make silhouette pixels (more of them; see hybrid_classify.comp)
  bool hybrid_conservative = true;
  // hybrid (with hybrid_conservative): also "shadowed" only from texels blockers cover
  // wholly, so that light gaps thinner than a texel make silhouette pixels too. Exact to
  // 0.1% on every sample view, but every texel on a triangle edge is left to the volumes:
  // many more silhouette pixels (cage 7.6% -> 25%, corridor 1.1% -> 64% at 1024x768).
  bool hybrid_gaps = false;
  // hybrid: where the volumes' stencil update is confined to silhouette pixels
  HybridMask hybrid_mask = HybridMask::kAuto;
  // irregular z-buffer (izb)
  IzbBackend izb_backend = IzbBackend::kCpu;  // measured faster on llvmpipe (2 cores)
  int izb_logical = 0;   // logical grid cells per side per light view; 0: from the frame size
  int izb_physical = 0;  // physical grid (list heads) per side; 0: half the logical grid
  // CC shadow volumes (cc)
  // Also cull casters hidden from the light (PSC by light-view occlusion queries, with the
  // stencil variant, Lloyd et al. §3.1). Off by default: those queries sample the light's
  // view and may miss a sub-texel gap, so a shadow can differ from sv-zfail's; the culling
  // that stays on (spot cone, eye-view PSR) samples at the image's own pixels.
  bool cc_light_culling = false;
  // Clamping of the clamped volumes: continuous (§3.2.1, receivers' boxes), discrete (§3.2.2
  // and §3.2.3: slicing planes through the eye, conservative), or both (discrete within the
  // continuous intervals). cc_slices: the number of slices (1..64).
  CcClamping cc_clamping = CcClamping::kContinuous;
  int cc_slices = 8;
  // Triangles per k-d sub-object (the casters CC culls and clamps one by one).
  int cc_leaf_triangles = static_cast<int>(geom::kDefaultLeafTriangles);
  // Bounds finer than the paper's (false: its rectangles, depths and ends alone): a receiver
  // counts for no volume of its own convex blocker, nor for a small caster's volume when it
  // lies in front of every light-facing plane of that caster; planar receivers are tiled per
  // plane, count only where the plane can be both seen and lit, and lose what convex blockers
  // cover; and volumes may also end on a face of the box of the receivers they hold.
  bool cc_refined_bounds = true;
  // Draw every volume with z-fail (cc). False: the volumes of blockers that neither the eye
  // nor its near plane can lie in are counted z-pass, without the caps z-pass never crosses
  // (their near caps on the casters' lit faces, their far caps at infinity).
  bool cc_zfail = false;
  // Adaptive shadow maps (asm)
  // The tile cache's cap in MiB of 32-bit depth texels; 0: the memory of sm's map at
  // shadow_map_size for the light (16 MiB at 2048, six times that for a point light's cube).
  double asm_memory_mb = 0.0;
  // Refinement rounds per frame (each renders at most one level deeper where pixels ask for
  // it); 0: until no pixel asks for more or the cap is reached. Small values show the
  // paper's progressive refinement over the frames of a static view.
  int asm_refine_steps = 0;
  // Texels a tile must have across a pixel's footprint before the pixel stops asking for a
  // finer one. The paper's rule is 1 (texels no larger than pixels), which leaves a shadow
  // boundary up to half a texel from where rt puts it: measured on the sample views at
  // 160x120, 4 differs from rt in 40-60% fewer pixels than 1, within the same memory.
  double asm_texels_per_pixel = 4.0;
  // Texels per side that a shadow boundary gets at least, whatever the pixels' footprints
  // (0: footprints alone, as in the paper). Pixels see detail finer than themselves (a
  // truss lattice's gaps at the mask's pixel centres): measured at 160x120 on the corridor
  // under a point light, footprints alone differed from rt in twice sm 2048's pixels.
  double asm_boundary_texels = 2048.0;
  // Deep shadow maps (dsm)
  // Texels per side of each light view (its own: each texel costs dsm_samples^2 rays on the
  // CPU, so sm's 2048 would take minutes). A texel blurs the shadow edges it holds: measured
  // on the foliage scene at 320x240, RMS visibility error against rt 0.022 at 512, 0.020 at
  // 640, 0.018 at 768 (10x10 samples).
  int dsm_size = 768;
  // Samples per texel side: dsm_samples^2 light rays per texel, averaged. A texel's average
  // steps by 1 / samples^2 and the compression merges only steps of at most 2 * dsm_error,
  // so fewer samples keep every step: measured on the foliage scene at dsm_error 0.01, 8x8
  // samples gave 54 vertices per function (79% of the samples' memory), 10x10 17 (14%),
  // 12x12 4-6 (4%).
  int dsm_samples = 10;
  float dsm_error = 0.01f;
};

// The options a method is created with, as text: methods built with equal keys are
// interchangeable (the Renderer caches them by it). Everything but viz and count_fragments,
// which every frame reads afresh; a new field of MethodOptions belongs here too.
std::string creation_key(const MethodOptions& options);

// Dispatch happens once per frame, so a virtual interface costs nothing measurable, and keeps
// each method one small file behind the registry.
class Method {
 public:
  virtual ~Method() = default;
  // Once per scene, before any frame: build what the method keeps (programs, buffers).
  // Errors: a shader that does not compile on this driver, a missing GL feature.
  virtual geom::Status prepare(const GpuScene& scene) = 0;
  // One frame. The renderer has drawn the G-buffer (depth, stencil cleared to 0; the surface
  // targets too when reads_surface()); the method decides visibility and calls ctx.resolve(...)
  // exactly once, which writes the shaded image and the mask. It adds its passes' timings and
  // counters to `stats`.
  virtual geom::Status render(FrameContext& ctx, Stats& stats) = 0;
  // Whether render() reads the G-buffer's surface (position, normal, albedo), not only its
  // depth and stencil. A method that does not gets the lean frame, the scene shaded forward
  // with the same mask (FrameContext::forward, lit_first).
  virtual bool reads_surface() const { return true; }
  // Whether render() counts shadow volumes in the stencil against the G-buffer's depth. Its
  // frame draws every surface on both sides: at a closed blocker's silhouette the lit face
  // and its volume's side meet at one depth (volumes/passes.hpp), and where the back face
  // there rounds nearer, the eye sees it and the mask calls it facing away. The other frames
  // cull the back faces that no eye outside a valid blocker sees (GpuScene::draw_all).
  virtual bool counts_volumes() const { return false; }
};

// One row of the method table (src/methods/registry.cpp). The CLI's --method, its help,
// the tests and the benchmarks iterate methods().
struct MethodEntry {
  const char* name;     // "sm", "sv-zpass", "sv-zfail", "rt", ...
  const char* summary;  // one line
  std::unique_ptr<Method> (*create)(const MethodOptions& options);
  bool reads_shadow_map = false;  // its result depends on MethodOptions::shadow_map_size
};

std::span<const MethodEntry> methods();

// The entry called `name`, or nullptr.
const MethodEntry* find_method(std::string_view name);

// "sm, sv-zpass, sv-zfail, rt": for help texts and unknown-name errors.
std::string method_names();

}  // namespace shadow
