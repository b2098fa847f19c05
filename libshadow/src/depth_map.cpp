// SPDX-License-Identifier: GPL-3.0-or-later
#include "depth_map.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "eye_depth.hpp"

namespace shadow {

void begin_light_depth_pass(GLuint framebuffer, int size, float bias_slope, float bias_units) {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glViewport(0, 0, size, size);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_CULL_FACE);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  // Slope-scaled bias: the offset grows with the depth slope of each shadow-map triangle.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(bias_slope, bias_units);
}

void end_light_depth_pass() {
  glDisable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_DEPTH_CLAMP);
}

void DepthMap::create(int size, bool linear, Coverage coverage, Faces faces, bool raw) {
  coverage_ = coverage;
  faces_ = faces;
  const int n = std::clamp(size, 16, 16384);
  const GLenum filter = linear ? GL_LINEAR : GL_NEAREST;
  for (GLenum target : {GL_TEXTURE_2D, GL_TEXTURE_CUBE_MAP}) {
    gl::Texture texture = gl::Texture::create(target);
    glTextureStorage2D(texture.id(), 1, GL_DEPTH_COMPONENT32F, n, n);
    glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER, filter);
    glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, filter);
    glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture.id(), GL_TEXTURE_COMPARE_MODE,
                        raw ? GL_NONE : GL_COMPARE_REF_TO_TEXTURE);
    glTextureParameteri(texture.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    (target == GL_TEXTURE_2D ? map_ : cube_) = std::move(texture);
  }
  size_ = n;
  framebuffer_ = gl::Framebuffer::create();
  glNamedFramebufferDrawBuffer(framebuffer_.id(), GL_NONE);
  glNamedFramebufferReadBuffer(framebuffer_.id(), GL_NONE);
}

namespace {

// Whether the light lies outside every closed blocker (a directional light always does), a
// hair outside each piece's box: then a blocker's faces turned away from the light lie behind
// its faces turned toward it, and the nearest depth is the same without them.
bool outside_every_blocker(const GpuScene& scene, const geom::Light& light) {
  if (light.kind == geom::LightKind::kDirectional) return true;
  for (const GpuScene::Blocker& blocker : scene.blockers) {
    for (const GpuScene::Blocker::Piece& piece : blocker.pieces) {
      const glm::dvec3 pad = 1e-6 * (piece.box.max - piece.box.min) + glm::dvec3(1e-12);
      if (glm::all(glm::greaterThanEqual(light.position, piece.box.min - pad)) &&
          glm::all(glm::lessThanEqual(light.position, piece.box.max + pad))) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

void DepthMap::draw_casters(const GpuScene& scene, const geom::Light& light, float bias_slope,
                            float bias_units) const {
  // The light's views keep the world's handedness (glm::lookAt and perspective/ortho), so
  // the outward faces facing the light are counter-clockwise in every one.
  glFrontFace(GL_CCW);
  if (faces_ == Faces::kAll) {
    // Only the GL rule's texels: a grown back face reaches depths its grown front faces
    // need not (shadow_map_conservative.geom extrapolates each triangle's plane).
    if (coverage_ == Coverage::kCentres && outside_every_blocker(scene, light)) {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
      scene.draw_closed_casters();
      glDisable(GL_CULL_FACE);
      scene.draw_soup_casters();
    } else {
      scene.draw_casters();
    }
    return;
  }
  glEnable(GL_CULL_FACE);
  glCullFace(GL_FRONT);
  scene.draw_closed_casters();
  glDisable(GL_CULL_FACE);
  // A soup's sheet is its own back face: where the light enters it, it leaves it. Pushed
  // back by a few depth slopes, the sheet's midpoint lies behind the texels around a point
  // on the sheet, so that the point compares lit against all four of them.
  glPolygonOffset(bias_slope + kSoupBackSlope, bias_units + kSoupBackUnits);
  scene.draw_soup_casters();
  glPolygonOffset(bias_slope, bias_units);
}

geom::Result<ResolveInputs> DepthMap::draw(FrameContext& ctx, float bias_slope, float bias_units,
                                           const char* pass) {
  const bool geometry = coverage_ != Coverage::kCentres;
  const std::vector<std::string> defines = coverage_ == Coverage::kWhole
                                               ? std::vector<std::string>{"INNER"}
                                               : std::vector<std::string>{};
  auto program = geometry ? ctx.programs.get({{GL_VERTEX_SHADER, "shadow_map.vert"},
                                              {GL_GEOMETRY_SHADER, "shadow_map_conservative.geom"},
                                              {GL_FRAGMENT_SHADER, "shadow_map.frag"}},
                                             defines)
                          : ctx.programs.get({{GL_VERTEX_SHADER, "shadow_map.vert"},
                                              {GL_FRAGMENT_SHADER, "shadow_map.frag"}});
  if (!program) return program.error();
  if (geometry) gl::set_uniform(**program, "u_half_texel", 1.0f / static_cast<float>(size_));
  const GpuScene& scene = ctx.scene;
  const LightViews views = shadow_map_views(ctx.frame.light, scene.bounds, scene.blocker_bounds);
  glUseProgram((*program)->id());
  const eye_depth::ClipDepthScope light_view = eye_depth::light_view();
  begin_light_depth_pass(framebuffer_.id(), size_, bias_slope, bias_units);
  // Grown triangles reach before the near plane: their depth is clamped per fragment rather
  // than clipped (shadow_map_conservative.geom).
  if (geometry) glEnable(GL_DEPTH_CLAMP);
  glClearDepth(1.0);

  ResolveInputs inputs;
  ctx.timer.begin(pass);
  for (size_t face = 0; face < views.clip_from_world.size(); ++face) {
    if (views.cube) {
      glNamedFramebufferTextureLayer(framebuffer_.id(), GL_DEPTH_ATTACHMENT, cube_.id(), 0,
                                     static_cast<GLint>(face));
    } else {
      glNamedFramebufferTexture(framebuffer_.id(), GL_DEPTH_ATTACHMENT, map_.id(), 0);
    }
    glClear(GL_DEPTH_BUFFER_BIT);
    gl::set_uniform(**program, "u_light_clip_from_world", glm::mat4(views.clip_from_world[face]));
    draw_casters(scene, ctx.frame.light, bias_slope, bias_units);
  }
  ctx.timer.end();
  end_light_depth_pass();
  if (views.cube) {
    inputs.visibility = Visibility::kShadowCube;
    inputs.texture = cube_.id();
    inputs.cube_near = static_cast<float>(views.znear);
    inputs.cube_far = static_cast<float>(views.zfar);
  } else {
    inputs.visibility = Visibility::kShadowMap2D;
    inputs.texture = map_.id();
    inputs.shadow_from_world = glm::mat4(texture_from_clip() * views.clip_from_world[0]);
  }
  return inputs;
}

}  // namespace shadow
