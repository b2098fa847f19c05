// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes.hpp"

#include <cmath>
#include <numbers>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

namespace samples {

uint64_t Random::next() {
  uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double Random::uniform(double lo, double hi) {
  // 53 random bits give every double in [0, 1) that is a multiple of 2^-53.
  const double unit = static_cast<double>(next() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * unit;
}

namespace {

void add_quad(geom::Mesh& mesh, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
}

// Rings of `sides` vertices each, `ring_count` rings closed into a loop: a torus topology.
void add_ring_loop(geom::Mesh& mesh, uint32_t first, size_t ring_count, int sides) {
  for (size_t i = 0; i < ring_count; ++i) {
    const uint32_t r0 = first + static_cast<uint32_t>(i * sides);
    const uint32_t r1 = first + static_cast<uint32_t>(((i + 1) % ring_count) * sides);
    for (int j = 0; j < sides; ++j) {
      const uint32_t j1 = static_cast<uint32_t>((j + 1) % sides);
      add_quad(mesh, r0 + j, r0 + j1, r1 + j1, r1 + j);
    }
  }
}

}  // namespace

geom::Mesh make_box(const glm::dvec3& center, const glm::dvec3& half, const glm::dmat3& rotation) {
  geom::Mesh mesh;
  // Vertex i + 2j + 4k sits at corner (i, j, k) of the unit cube; the six quads below are
  // counter-clockwise seen from outside for any right-handed frame.
  for (int k = 0; k < 2; ++k) {
    for (int j = 0; j < 2; ++j) {
      for (int i = 0; i < 2; ++i) {
        const glm::dvec3 local((i ? 1 : -1) * half.x, (j ? 1 : -1) * half.y, (k ? 1 : -1) * half.z);
        mesh.positions.push_back(center + rotation * local);
      }
    }
  }
  add_quad(mesh, 0, 4, 6, 2);
  add_quad(mesh, 1, 3, 7, 5);
  add_quad(mesh, 0, 1, 5, 4);
  add_quad(mesh, 2, 6, 7, 3);
  add_quad(mesh, 0, 2, 3, 1);
  add_quad(mesh, 4, 5, 7, 6);
  orient_outward(mesh);
  return mesh;
}

geom::Mesh make_bar(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& side,
                    double half_side, double half_depth) {
  const glm::dvec3 d = glm::normalize(b - a);
  const glm::dvec3 u = glm::normalize(side - glm::dot(side, d) * d);
  const glm::dvec3 v = glm::cross(d, u);
  const glm::dmat3 rotation(u, v, d);
  return make_box((a + b) * 0.5, glm::dvec3(half_side, half_depth, glm::length(b - a) * 0.5),
                  rotation);
}

geom::Mesh make_frustum(double r0, double r1, double length, int sides) {
  geom::Mesh mesh;
  for (int ring = 0; ring < 2; ++ring) {
    const double r = ring ? r1 : r0;
    for (int j = 0; j < sides; ++j) {
      const double a = 2.0 * std::numbers::pi * j / sides;
      mesh.positions.emplace_back(r * std::cos(a), r * std::sin(a), ring ? length : 0.0);
    }
  }
  const uint32_t bottom = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.emplace_back(0.0, 0.0, 0.0);
  mesh.positions.emplace_back(0.0, 0.0, length);
  const uint32_t top = bottom + 1;
  const uint32_t n = static_cast<uint32_t>(sides);
  for (uint32_t j = 0; j < n; ++j) {
    const uint32_t j1 = (j + 1) % n;
    add_quad(mesh, j, j1, n + j1, n + j);
    mesh.indices.insert(mesh.indices.end(), {bottom, j1, j});
    mesh.indices.insert(mesh.indices.end(), {top, n + j, n + j1});
  }
  orient_outward(mesh);
  return mesh;
}

geom::Mesh make_sphere(int slices, int stacks,
                       const std::function<double(const glm::dvec3&)>& radius) {
  geom::Mesh mesh;
  const glm::dvec3 north(0.0, 1.0, 0.0);
  mesh.positions.push_back(north * radius(north));
  for (int i = 1; i < stacks; ++i) {
    const double theta = std::numbers::pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / slices;
      const glm::dvec3 w(std::sin(theta) * std::cos(phi), std::cos(theta),
                         std::sin(theta) * std::sin(phi));
      mesh.positions.push_back(w * radius(w));
    }
  }
  const glm::dvec3 south(0.0, -1.0, 0.0);
  const uint32_t last = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.push_back(south * radius(south));
  const uint32_t n = static_cast<uint32_t>(slices);
  auto ring = [n](int i, uint32_t j) { return 1 + static_cast<uint32_t>(i - 1) * n + j % n; };
  for (uint32_t j = 0; j < n; ++j) {
    mesh.indices.insert(mesh.indices.end(), {0, ring(1, j + 1), ring(1, j)});
    for (int i = 1; i + 1 < stacks; ++i)
      add_quad(mesh, ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j));
    mesh.indices.insert(mesh.indices.end(), {last, ring(stacks - 1, j), ring(stacks - 1, j + 1)});
  }
  orient_outward(mesh);
  return mesh;
}

geom::Mesh make_sphere(int slices, int stacks, double radius) {
  return make_sphere(slices, stacks, [radius](const glm::dvec3&) { return radius; });
}

geom::Mesh make_tube(const std::vector<glm::dvec3>& centre, double radius, int sides) {
  const size_t n = centre.size();
  std::vector<glm::dvec3> tangent(n), normal(n);
  for (size_t i = 0; i < n; ++i) {
    tangent[i] = glm::normalize(centre[(i + 1) % n] - centre[(i + n - 1) % n]);
  }
  // Parallel transport by projection, then spread the closing twist over the loop.
  glm::dvec3 seed = std::abs(tangent[0].y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  normal[0] = glm::normalize(seed - glm::dot(seed, tangent[0]) * tangent[0]);
  for (size_t i = 1; i < n; ++i) {
    const glm::dvec3 p = normal[i - 1] - glm::dot(normal[i - 1], tangent[i]) * tangent[i];
    normal[i] = glm::normalize(p);
  }
  glm::dvec3 end = normal[n - 1] - glm::dot(normal[n - 1], tangent[0]) * tangent[0];
  end = glm::normalize(end);
  const double twist =
      std::atan2(glm::dot(glm::cross(end, normal[0]), tangent[0]), glm::dot(end, normal[0]));
  geom::Mesh mesh;
  for (size_t i = 0; i < n; ++i) {
    const double correction = twist * static_cast<double>(i) / static_cast<double>(n);
    const glm::dvec3 nn = rotation_around(tangent[i], correction) * normal[i];
    const glm::dvec3 bb = glm::cross(tangent[i], nn);
    for (int j = 0; j < sides; ++j) {
      const double a = 2.0 * std::numbers::pi * j / sides;
      mesh.positions.push_back(centre[i] + radius * (std::cos(a) * nn + std::sin(a) * bb));
    }
  }
  add_ring_loop(mesh, 0, n, sides);
  orient_outward(mesh);
  return mesh;
}

geom::Mesh make_torus(double major, double minor, int segments, int sides) {
  geom::Mesh mesh;
  for (int i = 0; i < segments; ++i) {
    const double u = 2.0 * std::numbers::pi * i / segments;
    const glm::dvec3 radial(std::cos(u), 0.0, std::sin(u));
    for (int j = 0; j < sides; ++j) {
      const double v = 2.0 * std::numbers::pi * j / sides;
      mesh.positions.push_back(radial * (major + minor * std::cos(v)) +
                               glm::dvec3(0.0, minor * std::sin(v), 0.0));
    }
  }
  add_ring_loop(mesh, 0, static_cast<size_t>(segments), sides);
  orient_outward(mesh);
  return mesh;
}

void append(geom::Mesh& mesh, const geom::Mesh& part, const glm::dmat4& transform) {
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
  for (const glm::dvec3& p : part.positions) {
    mesh.positions.push_back(glm::dvec3(transform * glm::dvec4(p, 1.0)));
  }
  for (uint32_t index : part.indices) mesh.indices.push_back(base + index);
}

double signed_volume(const geom::Mesh& mesh) {
  double volume = 0.0;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::dvec3& a = mesh.positions[mesh.indices[t]];
    const glm::dvec3& b = mesh.positions[mesh.indices[t + 1]];
    const glm::dvec3& c = mesh.positions[mesh.indices[t + 2]];
    volume += glm::dot(a, glm::cross(b, c));
  }
  return volume / 6.0;
}

void orient_outward(geom::Mesh& mesh) {
  if (signed_volume(mesh) >= 0.0) return;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
  }
}

glm::dmat3 rotation_to(const glm::dvec3& axis) {
  const glm::dvec3 d = glm::normalize(axis);
  const glm::dvec3 hint = std::abs(d.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 u = glm::normalize(glm::cross(hint, d));
  const glm::dvec3 v = glm::cross(d, u);
  return glm::dmat3(u, v, d);
}

glm::dmat3 rotation_around(const glm::dvec3& axis, double angle) {
  return glm::dmat3(glm::rotate(glm::dmat4(1.0), angle, axis));
}

glm::dmat4 frame_between(const glm::dvec3& a, const glm::dvec3& b, double sx, double sy) {
  const glm::dmat3 r = rotation_to(b - a);
  glm::dmat4 m(r);
  m[3] = glm::dvec4(a, 1.0);
  return glm::scale(m, glm::dvec3(sx, sy, glm::length(b - a)));
}

uint32_t add_mesh(geom::Scene& scene, geom::Mesh mesh) {
  scene.meshes.push_back(std::move(mesh));
  return static_cast<uint32_t>(scene.meshes.size() - 1);
}

void add_instance(geom::Scene& scene, uint32_t mesh, const std::string& name,
                  const glm::dmat4& world_from_object) {
  scene.instances.push_back({.name = name, .mesh = mesh, .world_from_object = world_from_object});
}

void add_floor(geom::Scene& scene, double half_x, double half_z, double thickness) {
  geom::Mesh floor =
      make_box(glm::dvec3(0.0, -thickness * 0.5, 0.0), glm::dvec3(half_x, thickness * 0.5, half_z));
  floor.name = "floor";
  add_instance(scene, add_mesh(scene, std::move(floor)), "floor");
}

geom::Light make_light(geom::LightKind kind, const glm::dvec3& position, const glm::dvec3& target,
                       double cone) {
  geom::Light light;
  light.kind = kind;
  light.name = kind == geom::LightKind::kPoint  ? "point"
               : kind == geom::LightKind::kSpot ? "spot"
                                                : "sun";
  light.position = position;
  light.direction = glm::normalize(target - position);
  light.intensity = kind == geom::LightKind::kDirectional ? 3.0 : 100.0;
  light.outer_cone = cone;
  light.inner_cone = 0.8 * cone;
  return light;
}

geom::Camera make_camera(const std::string& name, const glm::dvec3& eye, const glm::dvec3& target,
                         double yfov) {
  geom::Camera camera;
  camera.name = name;
  camera.world_from_camera = glm::inverse(glm::lookAt(eye, target, glm::dvec3(0.0, 1.0, 0.0)));
  camera.yfov = yfov;
  camera.znear = 0.05;
  return camera;
}

glm::dvec3 behind_from_light(const geom::Light& light, const glm::dvec3& blocker, double distance) {
  const glm::dvec3 away = light.kind == geom::LightKind::kDirectional
                              ? light.direction
                              : glm::normalize(blocker - light.position);
  return blocker + away * distance;
}

}  // namespace samples
