// SPDX-License-Identifier: GPL-3.0-or-later
// Shadow maps: depth from the light, compared per pixel.
// Based on: L. Williams, "Casting curved shadows on curved surfaces", SIGGRAPH 1978; the
// survey in ../shared/papers/shadow-map-survey.txt, §3 (slope-scaled depth bias, percentage-
// closer filtering after Reeves et al. 1987). Spot lights: one perspective map over the cone;
// directional lights: one orthographic map fitted to the scene; point lights: a cube map
// (six 90-degree faces). Only blockers are drawn into the map, so that the methods agree on
// which meshes cast shadows.
#include <algorithm>
#include <cmath>
#include <memory>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "frame_context.hpp"
#include "shadow/method.hpp"

namespace shadow {
namespace {

// Texture-space (0..1) from clip space.
const glm::dmat4 kTextureFromClip =
    glm::translate(glm::dmat4(1.0), glm::dvec3(0.5)) * glm::scale(glm::dmat4(1.0), glm::dvec3(0.5));

glm::dvec3 any_perpendicular_up(const glm::dvec3& d) {
  return std::abs(d.y) < 0.99 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(1.0, 0.0, 0.0);
}

std::array<glm::dvec3, 8> corners(const geom::Bounds& b) {
  std::array<glm::dvec3, 8> out;
  for (int i = 0; i < 8; ++i) {
    out[i] =
        glm::dvec3(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z);
  }
  return out;
}

// Near and far distances that hold every blocker and receiver seen from a point light.
void near_far(const geom::Light& light, const geom::Bounds& scene, const geom::Bounds& blockers,
              double& znear, double& zfar) {
  zfar = 0.0;
  for (const glm::dvec3& c : corners(scene)) zfar = std::max(zfar, glm::length(c - light.position));
  zfar = std::max(zfar * 1.01, 1e-3);
  const glm::dvec3 nearest = glm::clamp(light.position, blockers.min, blockers.max);
  const double d = blockers.empty() ? zfar * 0.5 : glm::length(nearest - light.position);
  znear = std::max(zfar * 1e-4, d * 0.9);
}

class ShadowMap final : public Method {
 public:
  explicit ShadowMap(const MethodOptions& options) : options_(options) {}

  geom::Status prepare(const GpuScene&) override {
    const int n = std::clamp(options_.shadow_map_size, 16, 16384);
    const GLenum filter = options_.pcf ? GL_LINEAR : GL_NEAREST;
    for (GLenum target : {GL_TEXTURE_2D, GL_TEXTURE_CUBE_MAP}) {
      gl::Texture texture = gl::Texture::create(target);
      glTextureStorage2D(texture.id(), 1, GL_DEPTH_COMPONENT32F, n, n);
      glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER, filter);
      glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, filter);
      glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
      glTextureParameteri(texture.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
      glTextureParameteri(texture.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
      (target == GL_TEXTURE_2D ? map_ : cube_) = std::move(texture);
    }
    size_ = n;
    framebuffer_ = gl::Framebuffer::create();
    glNamedFramebufferDrawBuffer(framebuffer_.id(), GL_NONE);
    glNamedFramebufferReadBuffer(framebuffer_.id(), GL_NONE);
    return {};
  }

  geom::Status render(FrameContext& ctx, Stats& stats) override {
    auto program = ctx.programs.get(
        {{GL_VERTEX_SHADER, "shadow_map.vert"}, {GL_FRAGMENT_SHADER, "shadow_map.frag"}});
    if (!program) return program.error();
    const geom::Light& light = ctx.frame.light;
    const GpuScene& scene = ctx.scene;
    glUseProgram((*program)->id());
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
    glViewport(0, 0, size_, size_);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_CULL_FACE);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    // Slope-scaled bias: the offset grows with the depth slope of each shadow-map triangle.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(options_.bias_slope, options_.bias_units);
    glClearDepth(1.0);

    ResolveInputs inputs{.pcf = options_.pcf};
    ctx.timer.begin("shadow_map");
    if (light.kind == geom::LightKind::kPoint) {
      double znear = 0.0, zfar = 0.0;
      near_far(light, scene.bounds, scene.blocker_bounds, znear, zfar);
      const glm::dmat4 projection = glm::perspective(glm::radians(90.0), 1.0, znear, zfar);
      // The GL cube-map face order and orientation (+X, -X, +Y, -Y, +Z, -Z).
      static const glm::dvec3 kAxes[6][2] = {{{1, 0, 0}, {0, -1, 0}}, {{-1, 0, 0}, {0, -1, 0}},
                                             {{0, 1, 0}, {0, 0, 1}},  {{0, -1, 0}, {0, 0, -1}},
                                             {{0, 0, 1}, {0, -1, 0}}, {{0, 0, -1}, {0, -1, 0}}};
      for (int face = 0; face < 6; ++face) {
        glNamedFramebufferTextureLayer(framebuffer_.id(), GL_DEPTH_ATTACHMENT, cube_.id(), 0, face);
        glClear(GL_DEPTH_BUFFER_BIT);
        const glm::dmat4 view =
            glm::lookAt(light.position, light.position + kAxes[face][0], kAxes[face][1]);
        gl::set_uniform(**program, "u_light_clip_from_world", glm::mat4(projection * view));
        scene.draw_blockers();
      }
      inputs.visibility = Visibility::kShadowCube;
      inputs.texture = cube_.id();
      inputs.cube_near = static_cast<float>(znear);
      inputs.cube_far = static_cast<float>(zfar);
    } else {
      glm::dmat4 clip_from_world(1.0);
      const glm::dvec3 dir = glm::normalize(light.direction);
      if (light.kind == geom::LightKind::kSpot) {
        double znear = 0.0, zfar = 0.0;
        near_far(light, scene.bounds, scene.blocker_bounds, znear, zfar);
        const double fov = std::min(2.0 * light.outer_cone * 1.02 + 1e-3, glm::radians(170.0));
        clip_from_world =
            glm::perspective(fov, 1.0, znear, zfar) *
            glm::lookAt(light.position, light.position + dir, any_perpendicular_up(dir));
      } else {
        // Directional: an orthographic box around the scene in light space.
        const glm::dvec3 centre = scene.bounds.center();
        const double radius =
            std::max(0.5 * glm::length(scene.bounds.max - scene.bounds.min), 1e-3);
        const glm::dmat4 view =
            glm::lookAt(centre - dir * radius * 2.0, centre, any_perpendicular_up(dir));
        geom::Bounds box;
        for (const glm::dvec3& c : corners(scene.bounds))
          box.extend(glm::dvec3(view * glm::dvec4(c, 1.0)));
        const double pad = radius * 1e-3;
        clip_from_world = glm::ortho(box.min.x - pad, box.max.x + pad, box.min.y - pad,
                                     box.max.y + pad, -box.max.z - pad, -box.min.z + pad) *
                          view;
      }
      glNamedFramebufferTexture(framebuffer_.id(), GL_DEPTH_ATTACHMENT, map_.id(), 0);
      glClear(GL_DEPTH_BUFFER_BIT);
      gl::set_uniform(**program, "u_light_clip_from_world", glm::mat4(clip_from_world));
      scene.draw_blockers();
      inputs.visibility = Visibility::kShadowMap2D;
      inputs.texture = map_.id();
      inputs.shadow_from_world = glm::mat4(kTextureFromClip * clip_from_world);
    }
    ctx.timer.end();
    glDisable(GL_POLYGON_OFFSET_FILL);
    stats.extra.emplace_back("shadow_map_size", size_);
    return ctx.resolve(inputs);
  }

 private:
  MethodOptions options_;
  int size_ = 0;
  gl::Texture map_;
  gl::Texture cube_;
  gl::Framebuffer framebuffer_;
};

}  // namespace

std::unique_ptr<Method> make_shadow_map(const MethodOptions& options) {
  return std::make_unique<ShadowMap>(options);
}

}  // namespace shadow
