// SPDX-License-Identifier: GPL-3.0-or-later
// A deep shadow map (Lokovic and Veach 2000; the survey's §4): per light view (1, or 6 cube
// faces) a square of texels, each holding the compressed visibility function of its samples
// (visibility_function.hpp), flat arrays ready for the shading pass's SSBOs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "deep/visibility_function.hpp"
#include "light_view.hpp"
#include "shadow/ray_traced.hpp"

namespace shadow::deep {

struct DeepMapOptions {
  int size = 768;       // texels per side of each view
  int samples = 10;     // samples per texel side: samples^2 light rays per texel
  float error = 0.01f;  // the compression's bound on the transmittance
};

// One light view as the lookup needs it.
struct Face {
  glm::dmat4 clip_from_world{1.0};
  // Depth (world units along the view's axis, growing away from the light) = dot(plane,
  // (p, 1)): for a perspective view its clip w, for an orthographic one its clip z rescaled.
  glm::dvec4 depth_plane{0.0};
  // A texel's width in world units is texel_scale * depth (perspective) or texel_scale.
  double texel_scale = 0.0;
};

struct DeepMap {
  int size = 0;
  int samples = 0;
  bool perspective = false;
  std::vector<Face> faces;
  // Per face, per texel (x + size * y, y = 0 at the view's bottom, NDC y = -1): the offset
  // and count of its function's vertices in `vertices`; count 0 where no sample hit anything.
  std::vector<glm::uvec2> texels;
  std::vector<Vertex> vertices;
  uint64_t sample_layers = 0;  // surfaces the samples' rays passed, over all samples
  uint64_t functions = 0;      // texels with a function (count > 0)
  uint32_t max_vertices = 0;   // the most vertices of one function

  // Bytes of the compressed map (texel table and vertices, 8 bytes each), and of the samples'
  // own step functions uncompressed (one (depth, transmittance) float pair per surface each
  // sample's ray passed): the paper's comparison.
  size_t memory_bytes() const { return 8 * (texels.size() + vertices.size()); }
  size_t uncompressed_bytes() const { return 8 * sample_layers; }
};

// The view's depth plane (see Face) from its clip_from_world.
glm::dvec4 depth_plane(const glm::dmat4& clip_from_world);

// Casts samples^2 regular rays per texel (at the centres of a samples x samples grid) from
// each view's near plane to its far plane through `tracer`, turns each ray's surfaces into a
// step function of transmittance (each surface keeping 1 - opacity of the light), averages a
// texel's samples and compresses the average within options.error. Runs in parallel (TBB).
DeepMap build_deep_map(const LayerTracer& tracer, const LightViews& views,
                       const DeepMapOptions& options);

}  // namespace shadow::deep
