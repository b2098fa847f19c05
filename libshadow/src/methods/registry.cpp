// SPDX-License-Identifier: GPL-3.0-or-later
// The one table of shadow methods. A new method is one file in this folder defining a
// factory, plus one row here (and its source line in libshadow/CMakeLists.txt).
#include <string>

#include "shadow/method.hpp"

namespace shadow {

std::unique_ptr<Method> make_shadow_map(const MethodOptions& options);
std::unique_ptr<Method> make_stencil_volume_zpass(const MethodOptions& options);
std::unique_ptr<Method> make_stencil_volume_zfail(const MethodOptions& options);
std::unique_ptr<Method> make_ray_traced_reference(const MethodOptions& options);
std::unique_ptr<Method> make_hybrid(const MethodOptions& options);
std::unique_ptr<Method> make_cc_hybrid(const MethodOptions& options);
std::unique_ptr<Method> make_irregular_zbuffer(const MethodOptions& options);
std::unique_ptr<Method> make_cc_volume(const MethodOptions& options);
std::unique_ptr<Method> make_adaptive_shadow_map(const MethodOptions& options);
std::unique_ptr<Method> make_deep_shadow_map(const MethodOptions& options);

std::span<const MethodEntry> methods() {
  static const MethodEntry kMethods[] = {
      {"sm", "shadow map (2D for spot/directional, cube for point lights), slope-scaled bias, PCF",
       make_shadow_map, true},
      {"sv-zpass", "stencil shadow volumes, z-pass (wrong when the eye is inside a volume)",
       make_stencil_volume_zpass},
      {"sv-zfail", "stencil shadow volumes, robust z-fail with caps and an infinite far plane",
       make_stencil_volume_zfail},
      {"hybrid",
       "Chan-Durand hybrid: coarse shadow map, z-fail volumes only at shadow-silhouette pixels",
       make_hybrid, true},
      {"cc", "CC shadow volumes (Lloyd et al.): culled and clamped z-fail volumes, k-d sub-objects",
       make_cc_volume},
      {"cc-hybrid", "the hybrid drawing CC's culled and clamped volumes at silhouette pixels",
       make_cc_hybrid, true},
      {"izb",
       "irregular z-buffer (Johnson et al.): light-view grid of the eye's samples, exact tests",
       make_irregular_zbuffer},
      {"asm",
       "adaptive shadow map (Fernando et al.): quadtree of depth tiles refined where the eye "
       "needs it, LRU cache within --asm-memory",
       make_adaptive_shadow_map},
      {"dsm",
       "deep shadow map (Lokovic-Veach): per texel a compressed visibility function of depth "
       "through semi-transparent casters, filtered lookups",
       make_deep_shadow_map},
      {"rt", "ray-traced reference (Embree shadow rays from the G-buffer's surface points)",
       make_ray_traced_reference},
  };
  return kMethods;
}

std::string creation_key(const MethodOptions& o) {
  std::string key;
  for (const double value : {double(o.shadow_map_size),
                             double(o.pcf),
                             double(o.bias_slope),
                             double(o.bias_units),
                             double(o.hybrid_conservative),
                             double(o.hybrid_gaps),
                             double(static_cast<int>(o.hybrid_mask)),
                             double(static_cast<int>(o.izb_backend)),
                             double(o.izb_logical),
                             double(o.izb_physical),
                             double(o.cc_light_culling),
                             double(static_cast<int>(o.cc_clamping)),
                             double(o.cc_slices),
                             double(o.cc_leaf_triangles),
                             double(o.cc_refined_bounds),
                             double(o.cc_zfail),
                             o.asm_memory_mb,
                             double(o.asm_refine_steps),
                             o.asm_texels_per_pixel,
                             o.asm_boundary_texels,
                             double(o.dsm_size),
                             double(o.dsm_samples),
                             double(o.dsm_error)}) {
    key += std::to_string(value) + "/";
  }
  return key;
}

const MethodEntry* find_method(std::string_view name) {
  for (const MethodEntry& entry : methods()) {
    if (name == entry.name) return &entry;
  }
  return nullptr;
}

std::string method_names() {
  std::string out;
  for (const MethodEntry& entry : methods()) {
    if (!out.empty()) out += ", ";
    out += entry.name;
  }
  return out;
}

}  // namespace shadow
