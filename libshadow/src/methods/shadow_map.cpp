// SPDX-License-Identifier: GPL-3.0-or-later
// Shadow maps: depth from the light, compared per pixel.
// Based on: L. Williams, "Casting curved shadows on curved surfaces", SIGGRAPH 1978; the
// survey in ../shared/papers/shadow-map-survey.txt, §3 (slope-scaled depth bias, percentage-
// closer filtering after Reeves et al. 1987). Spot lights: one perspective map over the cone;
// directional lights: one orthographic map fitted to the scene; point lights: a cube map
// (six 90-degree faces), or one perspective map where the blockers fit in 90 degrees, all
// from light_view.hpp. Only blockers are drawn into the map, so
// that the methods agree on which meshes cast shadows.
#include <memory>

#include "depth_map.hpp"
#include "frame_context.hpp"
#include "shadow/method.hpp"

namespace shadow {
namespace {

class ShadowMap final : public Method {
 public:
  explicit ShadowMap(const MethodOptions& options) : options_(options) {}

  geom::Status prepare(const GpuScene&) override {
    map_.create(options_.shadow_map_size, options_.pcf);
    return {};
  }

  bool reads_surface() const override { return false; }  // the map is tested as it shades

  geom::Status render(FrameContext& ctx, Stats& stats) override {
    geom::Result<ResolveInputs> inputs =
        map_.draw(ctx, options_.bias_slope, options_.bias_units, "shadow_map");
    if (!inputs) return inputs.error();
    inputs->pcf = options_.pcf;
    stats.extra.emplace_back("shadow_map_size", map_.size());
    // 6: a point light's cube; 1: one view (a point light's too where its blockers fit one).
    stats.extra.emplace_back("shadow_map_views",
                             inputs->visibility == Visibility::kShadowCube ? 6 : 1);
    return ctx.resolve(*inputs);
  }

 private:
  MethodOptions options_;
  DepthMap map_;
};

}  // namespace

std::unique_ptr<Method> make_shadow_map(const MethodOptions& options) {
  return std::make_unique<ShadowMap>(options);
}

}  // namespace shadow
