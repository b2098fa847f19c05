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
  cleared_.fill(false);
  drawn_.reset();
  framebuffer_ = gl::Framebuffer::create();
  glNamedFramebufferDrawBuffer(framebuffer_.id(), GL_NONE);
  glNamedFramebufferReadBuffer(framebuffer_.id(), GL_NONE);
}

namespace {

// Whether the box lies wholly outside one plane of the view's clip volume (GL's [-w, w]),
// widened by `margin` of its half-size (a conservative map's grown triangles reach half a
// texel beyond their own).
bool outside_view(const geom::Bounds& box, const glm::dmat4& clip_from_world, double margin) {
  int outside[6] = {0, 0, 0, 0, 0, 0};
  for (const glm::dvec3& corner : corners(box)) {
    const glm::dvec4 c = clip_from_world * glm::dvec4(corner, 1.0);
    const double w = c.w * (1.0 + margin);
    const double planes[6] = {w + c.x, w - c.x, w + c.y, w - c.y, c.w + c.z, c.w - c.z};
    for (int k = 0; k < 6; ++k) outside[k] += planes[k] < 0.0 ? 1 : 0;
  }
  return std::any_of(std::begin(outside), std::end(outside), [](int n) { return n == 8; });
}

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

DepthMap::Runs DepthMap::runs_in_view(const GpuScene& scene,
                                      const glm::dmat4& clip_from_world) const {
  Runs runs;
  const double margin = coverage_ == Coverage::kCentres ? 1e-6 : 4.0 / size_;
  for (const GpuScene::CasterChunk& chunk : scene.caster_chunks) {
    if (outside_view(chunk.bounds, clip_from_world, margin)) continue;
    std::vector<GLint>& first = chunk.closed ? runs.closed_first : runs.soup_first;
    std::vector<GLsizei>& count = chunk.closed ? runs.closed_count : runs.soup_count;
    if (!first.empty() && first.back() + count.back() == chunk.first) {
      count.back() += chunk.count;  // adjacent chunks draw as one run
    } else {
      first.push_back(chunk.first);
      count.push_back(chunk.count);
    }
  }
  return runs;
}

void DepthMap::draw_casters(const GpuScene& scene, const Runs& runs, bool cull_back,
                            float bias_slope, float bias_units) const {
  // The light's views keep the world's handedness (glm::lookAt and perspective/ortho), so
  // the outward faces facing the light are counter-clockwise in every one.
  glFrontFace(GL_CCW);
  if (faces_ == Faces::kAll) {
    if (cull_back) {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
    }
    scene.draw_caster_runs(runs.closed_first, runs.closed_count);
    glDisable(GL_CULL_FACE);
    scene.draw_caster_runs(runs.soup_first, runs.soup_count);
    return;
  }
  glEnable(GL_CULL_FACE);
  glCullFace(GL_FRONT);
  scene.draw_caster_runs(runs.closed_first, runs.closed_count);
  glDisable(GL_CULL_FACE);
  // A soup's sheet is its own back face: where the light enters it, it leaves it. Pushed
  // back by a few depth slopes, the sheet's midpoint lies behind the texels around a point
  // on the sheet, so that the point compares lit against all four of them.
  glPolygonOffset(bias_slope + kSoupBackSlope, bias_units + kSoupBackUnits);
  scene.draw_caster_runs(runs.soup_first, runs.soup_count);
  glPolygonOffset(bias_slope, bias_units);
}

geom::Status DepthMap::draw_views(FrameContext& ctx, const LightViews& views, float bias_slope,
                                  float bias_units) {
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
  glUseProgram((*program)->id());
  const eye_depth::ClipDepthScope light_view = eye_depth::light_view();
  begin_light_depth_pass(framebuffer_.id(), size_, bias_slope, bias_units);
  // Grown triangles reach before the near plane: their depth is clamped per fragment rather
  // than clipped (shadow_map_conservative.geom).
  if (geometry) glEnable(GL_DEPTH_CLAMP);
  glClearDepth(1.0);
  // Only the GL rule's texels: a grown back face reaches depths its grown front faces need
  // not (shadow_map_conservative.geom extrapolates each triangle's plane).
  const bool cull_back = faces_ == Faces::kAll && coverage_ == Coverage::kCentres &&
                         outside_every_blocker(scene, ctx.frame.light);
  for (size_t face = 0; face < views.clip_from_world.size(); ++face) {
    if (views.cube) {
      glNamedFramebufferTextureLayer(framebuffer_.id(), GL_DEPTH_ATTACHMENT, cube_.id(), 0,
                                     static_cast<GLint>(face));
    } else {
      glNamedFramebufferTexture(framebuffer_.id(), GL_DEPTH_ATTACHMENT, map_.id(), 0);
    }
    // Each face draws the casters in its view. A face with none holds the clear alone,
    // which it still holds from a frame before when that one drew nothing there either.
    const Runs runs = runs_in_view(scene, views.clip_from_world[face]);
    const bool empty = runs.closed_first.empty() && runs.soup_first.empty();
    const size_t slot = views.cube ? 1 + face : 0;
    if (empty && cleared_[slot]) continue;
    glClear(GL_DEPTH_BUFFER_BIT);
    cleared_[slot] = empty;
    if (empty) continue;
    gl::set_uniform(**program, "u_light_clip_from_world", glm::mat4(views.clip_from_world[face]));
    draw_casters(scene, runs, cull_back, bias_slope, bias_units);
  }
  end_light_depth_pass();
  return {};
}

geom::Result<ResolveInputs> DepthMap::draw(FrameContext& ctx, float bias_slope, float bias_units,
                                           const char* pass) {
  const GpuScene& scene = ctx.scene;
  const LightViews views = shadow_map_views(ctx.frame.light, scene.bounds, scene.blocker_bounds);
  // The casters never move: the map drawn for this light and bias serves again.
  const bool kept = drawn_ && same_shadow_light(drawn_->light, ctx.frame.light) &&
                    drawn_->bias_slope == bias_slope && drawn_->bias_units == bias_units;
  if (!kept) drawn_.reset();
  ctx.timer.begin(pass);
  const geom::Status drawn = kept ? geom::Status{} : draw_views(ctx, views, bias_slope, bias_units);
  ctx.timer.end();
  if (!drawn) return drawn.error();
  drawn_ = Drawn{.light = ctx.frame.light, .bias_slope = bias_slope, .bias_units = bias_units};
  ResolveInputs inputs;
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
