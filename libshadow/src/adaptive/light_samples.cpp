// SPDX-License-Identifier: GPL-3.0-or-later
#include "light_samples.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include "tile_tree.hpp"

namespace shadow::adaptive {
namespace {

LightSample project(const glm::dvec3& p, const LightViews& views, const geom::Light& light) {
  LightSample sample;
  const int face = views.cube ? cube_face(p - light.position) : 0;
  const glm::dvec4 clip = views.clip_from_world[face] * glm::dvec4(p, 1.0);
  if (clip.w <= 0.0) return sample;
  const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
  sample.u = ndc.x * 0.5 + 0.5;
  sample.v = ndc.y * 0.5 + 0.5;
  sample.window_depth = ndc.z * 0.5 + 0.5;
  const bool inside = sample.u >= 0.0 && sample.u <= 1.0 && sample.v >= 0.0 && sample.v <= 1.0;
  // A cube's faces cover every direction; only rounding puts a point past a face's edge.
  if (!inside && !views.cube) return sample;
  sample.u = std::clamp(sample.u, 0.0, 1.0);
  sample.v = std::clamp(sample.v, 0.0, 1.0);
  sample.face = face;
  return sample;
}

// The light-image step to the nearer of a pixel's two neighbours along one axis (same face
// only); zero when neither is usable.
glm::dvec2 step_to_neighbour(const std::vector<LightSample>& samples, size_t at, size_t before,
                             size_t after, bool has_before, bool has_after) {
  const LightSample& s = samples[at];
  glm::dvec2 best(0.0);
  double best_length = INFINITY;
  for (const auto& [ok, index] : {std::pair{has_before, before}, std::pair{has_after, after}}) {
    if (!ok || samples[index].face != s.face) continue;
    const glm::dvec2 d(samples[index].u - s.u, samples[index].v - s.v);
    const double length = glm::length(d);
    if (length < best_length) best = d, best_length = length;
  }
  return best;
}

int level_for_footprint(double footprint, double texels_per_pixel) {
  if (!(footprint > 0.0)) return 0;
  return level_for_texels(texels_per_pixel / footprint);
}

}  // namespace

std::vector<LightSample> project_samples(const SurfaceBuffer& surface, const LightViews& views,
                                         const geom::Light& light, double texels_per_pixel) {
  const int w = surface.width, h = surface.height;
  std::vector<LightSample> samples(static_cast<size_t>(w) * h);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, samples.size()), [&](const auto& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) {
      if (surface.covered[i]) samples[i] = project(glm::dvec3(surface.position[i]), views, light);
    }
  });
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (samples[i].face < 0) continue;
      const glm::dvec2 dx = step_to_neighbour(samples, i, i - 1, i + 1, x > 0, x + 1 < w);
      const glm::dvec2 dy = step_to_neighbour(samples, i, i - w, i + w, y > 0, y + 1 < h);
      // The footprint's area, or the one axis's length where the other has no neighbour.
      const double area = std::abs(dx.x * dy.y - dx.y * dy.x);
      const double footprint =
          area > 0.0 ? std::sqrt(area) : std::max(glm::length(dx), glm::length(dy));
      samples[i].wanted_level = level_for_footprint(footprint, texels_per_pixel);
    }
  }
  return samples;
}

}  // namespace shadow::adaptive
