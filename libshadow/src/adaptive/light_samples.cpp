// SPDX-License-Identifier: GPL-3.0-or-later
#include "light_samples.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include "tile_tree.hpp"

namespace shadow::adaptive {
namespace {

// Slack of the facing and cone tests: a pixel counts as facing the light unless it faces
// away by more than this cosine (the shader's test is exact at 0, in single precision).
constexpr double kFacingSlack = 1e-3;

bool faces_light(const glm::dvec3& p, const glm::dvec3& n, const geom::Light& light) {
  if (light.kind == geom::LightKind::kDirectional) {
    return glm::dot(n, -glm::normalize(light.direction)) > -kFacingSlack;
  }
  const glm::dvec3 to_light = light.position - p;
  const double distance = glm::length(to_light);
  if (!(distance > 0.0)) return true;
  if (glm::dot(n, to_light / distance) <= -kFacingSlack) return false;
  if (light.kind != geom::LightKind::kSpot) return true;
  const double c = glm::dot(-to_light / distance, glm::normalize(light.direction));
  return c > std::cos(light.outer_cone) - kFacingSlack;
}

// The normal offset in texels of the tile looked up (at grazing incidence): half a texel
// moves a sample out of the texel its surface's edge covers at the centre; measured over
// the samples and corpus at 1280x1024, 1 texel shifts the boundaries on the receivers by as
// much and leaves more pixels wrong than it fixes.
constexpr double kNormalOffsetTexels = 0.5;

// Where p lands in one view: (u, v, window depth), or nothing behind the view.
std::optional<glm::dvec3> image_point(const glm::dmat4& clip_from_world, const glm::dvec3& p) {
  const glm::dvec4 clip = clip_from_world * glm::dvec4(p, 1.0);
  if (clip.w <= 0.0) return std::nullopt;
  const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
  return ndc * 0.5 + 0.5;
}

// The normal offset of a sample at p (LightSample::root_offset): the image step of moving p
// along n by kNormalOffsetTexels root texels' width (measured across the light's direction
// at p) times the sine of the incidence, from finite differences of the view's projection.
glm::vec3 root_offset(const glm::dvec3& p, const glm::dvec3& n, const glm::dmat4& clip_from_world,
                      const geom::Light& light, const glm::dvec3& at) {
  glm::dvec3 to_light = light.kind == geom::LightKind::kDirectional
                            ? -glm::normalize(light.direction)
                            : light.position - p;
  const double distance = glm::length(to_light);
  if (!(distance > 0.0)) return glm::vec3(0.0f);
  to_light /= distance;
  // A unit step across the light's direction, and a small one in world units.
  const glm::dvec3 helper = std::abs(to_light.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 across = glm::normalize(glm::cross(to_light, helper));
  const double h =
      1e-4 * std::max(glm::length(p), light.kind == geom::LightKind::kDirectional ? 1.0 : distance);
  const std::optional<glm::dvec3> side = image_point(clip_from_world, p + across * h);
  const std::optional<glm::dvec3> off = image_point(clip_from_world, p + n * h);
  if (!side || !off) return glm::vec3(0.0f);
  const double root_texels_per_h = glm::length(glm::dvec2(*side - at)) * kTileSize;
  if (!(root_texels_per_h > 0.0)) return glm::vec3(0.0f);
  const double cosine = std::clamp(glm::dot(n, to_light), 0.0, 1.0);
  const double sine = std::sqrt(1.0 - cosine * cosine);
  // (*off - at) is the step for h along n; one root texel is h / root_texels_per_h.
  return glm::vec3((*off - at) * (kNormalOffsetTexels * sine / root_texels_per_h));
}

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
      if (!surface.covered[i]) continue;
      const glm::dvec3 p(surface.position[i]);
      samples[i] = project(p, views, light);
      const glm::dvec3 n(surface.normal[i]);
      samples[i].faces_light = faces_light(p, n, light);
      if (samples[i].face >= 0 && samples[i].faces_light) {
        const glm::dvec3 at(samples[i].u, samples[i].v, samples[i].window_depth);
        samples[i].root_offset =
            root_offset(p, n, views.clip_from_world[samples[i].face], light, at);
      }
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
