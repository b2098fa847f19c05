// SPDX-License-Identifier: GPL-3.0-or-later
#include "deep/deep_map.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace shadow::deep {
namespace {

// Row r of a column-major matrix.
glm::dvec4 row(const glm::dmat4& m, int r) {
  return {m[0][r], m[1][r], m[2][r], m[3][r]};
}

bool is_perspective(const glm::dmat4& clip_from_world) {
  return glm::length(glm::dvec3(row(clip_from_world, 3))) > 1e-9;
}

// One row of texels of one face, built by one task: its functions back to back.
struct TexelRow {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> counts;
  uint64_t sample_layers = 0;
};

// The rays of one face: world points on the near and far planes of NDC (x, y).
struct FaceRays {
  glm::dmat4 world_from_clip;
  glm::dvec4 plane;

  void ray(double x, double y, glm::vec3& origin, glm::vec3& direction, float& far) const {
    const glm::dvec4 a = world_from_clip * glm::dvec4(x, y, -1.0, 1.0);
    const glm::dvec4 b = world_from_clip * glm::dvec4(x, y, 1.0, 1.0);
    const glm::dvec3 near_point = glm::dvec3(a) / a.w;
    const glm::dvec3 along = glm::dvec3(b) / b.w - near_point;
    const double length = glm::length(along);
    origin = glm::vec3(geom::to_float(near_point));
    direction = glm::vec3(geom::to_float(along / length));
    far = static_cast<float>(length);
  }
};

// Sample k of n in the unit texel: x stratified in n columns, y the golden-ratio sequence.
// A plane's samples then spread evenly in depth from almost any direction, so that the
// average's steps line up and compress (measured with 16x16 samples against a regular
// 16x16 grid: 2-27 vertices per tilted opaque plane against 5-58 at dsm_error 0.01; a
// regular grid seen along its rows piles its samples onto a few depths).
glm::dvec2 sample_position(int k, int n) {
  constexpr double kGolden = 0.6180339887498949;
  const double y = 0.5 + k * kGolden;
  return {(k + 0.5) / n, y - std::floor(y)};
}

TexelRow build_row(const LayerTracer& tracer, const FaceRays& rays, int y,
                   const DeepMapOptions& options) {
  TexelRow out;
  out.counts.resize(static_cast<size_t>(options.size));
  const int s = options.samples;
  const float weight = 1.0f / static_cast<float>(s * s);
  std::vector<RayLayer> layers;
  std::vector<Step> steps;
  for (int x = 0; x < options.size; ++x) {
    steps.clear();
    for (int k = 0; k < s * s; ++k) {
      {
        const glm::dvec2 at = sample_position(k, s * s);
        const double nx = 2.0 * (x + at.x) / options.size - 1.0;
        const double ny = 2.0 * (y + at.y) / options.size - 1.0;
        glm::vec3 origin, direction;
        float far = 0.0f;
        rays.ray(nx, ny, origin, direction, far);
        tracer.layers(origin, direction, far, layers);
        out.sample_layers += layers.size();
        float transmittance = 1.0f;
        for (const RayLayer& layer : layers) {
          const glm::dvec3 p =
              glm::dvec3(origin) + static_cast<double>(layer.t) * glm::dvec3(direction);
          const float drop = transmittance * layer.opacity;
          steps.push_back({static_cast<float>(glm::dot(glm::dvec3(rays.plane), p) + rays.plane.w),
                           drop * weight});
          transmittance -= drop;
        }
      }
    }
    const std::vector<Vertex> function = compress_steps(steps, options.error);
    out.counts[static_cast<size_t>(x)] = static_cast<uint32_t>(function.size());
    out.vertices.insert(out.vertices.end(), function.begin(), function.end());
  }
  return out;
}

// The rows' functions into the map's flat arrays, in face and row order.
void append_rows(std::vector<TexelRow>& rows, DeepMap& map) {
  for (TexelRow& r : rows) {
    map.sample_layers += r.sample_layers;
    size_t offset = map.vertices.size();
    for (uint32_t count : r.counts) {
      map.texels.emplace_back(static_cast<uint32_t>(offset), count);
      offset += count;
      map.functions += count > 0;
      map.max_vertices = std::max(map.max_vertices, count);
    }
    map.vertices.insert(map.vertices.end(), r.vertices.begin(), r.vertices.end());
    r = {};
  }
}

}  // namespace

glm::dvec4 depth_plane(const glm::dmat4& clip_from_world) {
  if (is_perspective(clip_from_world)) return row(clip_from_world, 3);  // w = view depth
  const glm::dvec4 z = row(clip_from_world, 2);
  return z / glm::length(glm::dvec3(z));
}

DeepMap build_deep_map(const LayerTracer& tracer, const LightViews& views,
                       const DeepMapOptions& options) {
  DeepMap map{.size = options.size, .samples = options.samples};
  map.perspective = !views.clip_from_world.empty() && is_perspective(views.clip_from_world[0]);
  for (const glm::dmat4& clip_from_world : views.clip_from_world) {
    const double p00 = glm::length(glm::dvec3(row(clip_from_world, 0)));
    map.faces.push_back({.clip_from_world = clip_from_world,
                         .depth_plane = depth_plane(clip_from_world),
                         .texel_scale = 2.0 / (options.size * p00)});
  }
  const int face_count = static_cast<int>(map.faces.size());
  std::vector<TexelRow> rows(static_cast<size_t>(face_count) * options.size);
  tbb::parallel_for(tbb::blocked_range<int>(0, face_count * options.size),
                    [&](const tbb::blocked_range<int>& range) {
                      for (int r = range.begin(); r != range.end(); ++r) {
                        const Face& face = map.faces[static_cast<size_t>(r / options.size)];
                        const FaceRays rays{glm::inverse(face.clip_from_world), face.depth_plane};
                        rows[static_cast<size_t>(r)] =
                            build_row(tracer, rays, r % options.size, options);
                      }
                    });
  append_rows(rows, map);
  return map;
}

}  // namespace shadow::deep
