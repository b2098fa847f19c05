// SPDX-License-Identifier: GPL-3.0-or-later
// Light-space projection of boxes for CC shadow volumes (Lloyd et al. 2004 §3.2.1, §3.4).
#include "geom/light_space.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace geom {
namespace {

constexpr double kMaxSpotTan = 57.28996163075943;    // tan(89 degrees)
constexpr double kMaxPointTan = 1.7320508075688772;  // tan(60 degrees)

// Right-handed (u, v, axis) with axis = the given direction; u is chosen away from the
// axis's largest component so that it never degenerates.
void make_frame(glm::dvec3 axis, LightView& view) {
  const double len = glm::length(axis);
  axis = len > 0.0 && std::isfinite(len) ? axis / len : glm::dvec3(0.0, 0.0, -1.0);
  const glm::dvec3 helper =
      std::abs(axis.y) < 0.9 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(1.0, 0.0, 0.0);
  view.axis = axis;
  view.u = glm::normalize(glm::cross(axis, helper));
  view.v = glm::cross(view.u, axis);
}

float down(double x) {
  const float f = static_cast<float>(x);
  return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity())
                                    : f;
}
float up(double x) {
  const float f = static_cast<float>(x);
  return static_cast<double>(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

Rect square(double t) {
  return {down(-t), down(-t), up(t), up(t)};
}

glm::dvec3 corner(const Bounds& b, int i) {
  return {i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z};
}

}  // namespace

LightDepth LightView::depth() const {
  LightDepth d;
  d.axis = axis;
  d.offset = projection == LightProjection::kPerspective ? -glm::dot(axis, origin) : 0.0;
  return d;
}

glm::dvec3 LightView::project(const glm::dvec3& world) const {
  if (projection == LightProjection::kOrthographic) {
    return {glm::dot(u, world), glm::dot(v, world), glm::dot(axis, world)};
  }
  const glm::dvec3 d = world - origin;
  const double z = glm::dot(axis, d);
  return {glm::dot(u, d) / z, glm::dot(v, d) / z, z};
}

LightView make_light_view(const Light& light, const Bounds& region) {
  LightView view;
  view.origin = light.position;
  switch (light.kind) {
    case LightKind::kDirectional: {
      view.projection = LightProjection::kOrthographic;
      make_frame(light.direction, view);
      if (region.empty()) {
        view.window = {};
        break;
      }
      double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
      for (int i = 0; i < 8; ++i) {
        const glm::dvec3 p = view.project(corner(region, i));
        for (int k = 0; k < 2; ++k) {
          lo[k] = std::min(lo[k], p[k]);
          hi[k] = std::max(hi[k], p[k]);
        }
      }
      view.window = {down(lo[0]), down(lo[1]), up(hi[0]), up(hi[1])};
      break;
    }
    case LightKind::kSpot:
      view.projection = LightProjection::kPerspective;
      make_frame(light.direction, view);
      view.window =
          square(std::min(std::tan(std::clamp(light.outer_cone, 0.0, 1.5707)), kMaxSpotTan));
      break;
    case LightKind::kPoint: {
      view.projection = LightProjection::kPerspective;
      const glm::dvec3 to_centre =
          region.empty() ? glm::dvec3(0.0) : region.center() - light.position;
      make_frame(to_centre, view);
      double t = kMaxPointTan;
      if (!region.empty() && glm::length(to_centre) > 0.0) {
        double widest = 0.0;
        bool all_front = true;
        for (int i = 0; i < 8 && all_front; ++i) {
          const glm::dvec3 p = view.project(corner(region, i));
          if (!(p.z > 0.0)) {
            all_front = false;
          } else {
            widest = std::max({widest, std::abs(p.x), std::abs(p.y)});
          }
        }
        if (all_front) t = std::min(widest, kMaxPointTan);
      }
      view.window = square(t);
      break;
    }
  }
  return view;
}

std::array<LightView, 6> cube_face_views(const Light& light) {
  std::array<LightView, 6> views;
  for (int f = 0; f < 6; ++f) {
    glm::dvec3 axis(0.0);
    axis[f / 2] = f % 2 == 0 ? 1.0 : -1.0;
    views[f].projection = LightProjection::kPerspective;
    views[f].origin = light.position;
    make_frame(axis, views[f]);
    views[f].window = square(1.0);
  }
  return views;
}

LightSpaceBox project_points(const LightView& view, std::span<const glm::dvec3> points) {
  LightSpaceBox out;
  if (points.empty()) {
    const float cx = 0.5f * (view.window.min_x + view.window.max_x);
    const float cy = 0.5f * (view.window.min_y + view.window.max_y);
    out.rect = {cx, cy, cx, cy};
    return out;
  }
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  bool front = true;
  for (const glm::dvec3& point : points) {
    const glm::dvec3 p = view.project(point);
    if (view.projection == LightProjection::kPerspective && !(p.z > 0.0)) front = false;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  out.zmin = lo[2];
  out.zmax = hi[2];
  out.in_front = front;
  if (!front) {
    out.rect = view.window;
    return out;
  }
  // With every point in front, the perspective map sends the points' convex hull to the
  // hull of their images: the rectangle of the images bounds the whole hull.
  out.rect = {down(lo[0]), down(lo[1]), up(hi[0]), up(hi[1])};
  out.inside = out.rect.min_x >= view.window.min_x && out.rect.max_x <= view.window.max_x &&
               out.rect.min_y >= view.window.min_y && out.rect.max_y <= view.window.max_y;
  return out;
}

LightSpaceBox project_bounds(const LightView& view, const Bounds& box) {
  if (box.empty()) return project_points(view, {});
  std::array<glm::dvec3, 8> corners;
  for (int i = 0; i < 8; ++i) corners[i] = corner(box, i);
  return project_points(view, corners);
}

}  // namespace geom
