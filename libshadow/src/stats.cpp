// SPDX-License-Identifier: GPL-3.0-or-later
#include "shadow/stats.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

namespace shadow {

std::string to_json(const Stats& stats, int indent) {
  nlohmann::ordered_json j;
  j["method"] = stats.method;
  j["width"] = stats.width;
  j["height"] = stats.height;
  nlohmann::ordered_json gpu = nlohmann::ordered_json::object();
  for (const auto& [name, ms] : stats.gpu_ms) gpu[name] = ms;
  gpu["total"] = stats.gpu_total_ms();
  j["gpu_ms"] = gpu;
  nlohmann::ordered_json cpu = nlohmann::ordered_json::object();
  for (const auto& [name, ms] : stats.cpu_ms) cpu[name] = ms;
  j["cpu_ms"] = cpu;
  j["sv_fragments"] = stats.sv_fragments;
  j["overdraw"] = stats.overdraw();
  j["fill_pixels"] = stats.fill_pixels;
  j["covered_pixels"] = stats.covered_pixels;
  j["stencil_updates"] = stats.stencil_updates;
  j["volume_triangles"] = stats.volume_triangles;
  j["counts"] = {{"background", stats.counts.background},
                 {"facing_away", stats.counts.facing_away},
                 {"shadowed", stats.counts.shadowed},
                 {"lit", stats.counts.lit}};
  if (!stats.light_views.empty()) {
    nlohmann::ordered_json views = nlohmann::ordered_json::array();
    for (const auto& table : stats.light_views) {
      nlohmann::ordered_json view = nlohmann::ordered_json::object();
      for (const auto& [name, value] : table) view[name] = value;
      views.push_back(view);
    }
    j["light_views"] = views;
  }
  if (!stats.casters.empty()) {
    nlohmann::ordered_json casters = nlohmann::ordered_json::array();
    for (const CasterPath& c : stats.casters) {
      casters.push_back({{"name", c.name},
                         {"path", c.path},
                         {"why", c.why},
                         {"silhouette_faces", c.silhouette_faces},
                         {"soup_faces", c.soup_faces}});
    }
    j["casters"] = casters;
  }
  for (const auto& [name, value] : stats.extra) j[name] = value;
  return j.dump(indent);
}

std::string summary(const Stats& stats) {
  char line[256];
  std::string out;
  std::snprintf(line, sizeof line, "%s  %dx%d  GPU %.2f ms", stats.method.c_str(), stats.width,
                stats.height, stats.gpu_total_ms());
  out += line;
  for (const auto& [name, ms] : stats.cpu_ms) {
    std::snprintf(line, sizeof line, ", CPU %s %.2f ms", name.c_str(), ms);
    out += line;
  }
  out += "\n  passes:";
  for (const auto& [name, ms] : stats.gpu_ms) {
    std::snprintf(line, sizeof line, " %s %.2f ms;", name.c_str(), ms);
    out += line;
  }
  out += "\n";
  if (stats.sv_fragments > 0 || stats.volume_triangles > 0) {
    std::snprintf(line, sizeof line,
                  "  volumes: %llu triangles, %llu fragments (fill), overdraw %.2f, %llu pixels "
                  "covered, %llu stencil updates\n",
                  static_cast<unsigned long long>(stats.volume_triangles),
                  static_cast<unsigned long long>(stats.sv_fragments), stats.overdraw(),
                  static_cast<unsigned long long>(stats.covered_pixels),
                  static_cast<unsigned long long>(stats.stencil_updates));
    out += line;
  }
  if (!stats.casters.empty()) {
    size_t silhouette = 0, soup = 0, mixed = 0;
    uint64_t silhouette_faces = 0, soup_faces = 0;
    for (const CasterPath& c : stats.casters) {
      silhouette += c.path == "silhouette" ? 1 : 0;
      soup += c.path == "soup" ? 1 : 0;
      mixed += c.path == "mixed" ? 1 : 0;
      silhouette_faces += c.silhouette_faces;
      soup_faces += c.soup_faces;
    }
    std::snprintf(line, sizeof line,
                  "  casters: %zu on the silhouette path, %zu as triangle soups, %zu mixed, %zu "
                  "receiving only; faces: %llu by silhouettes, %llu as soups\n",
                  silhouette, soup, mixed, stats.casters.size() - silhouette - soup - mixed,
                  static_cast<unsigned long long>(silhouette_faces),
                  static_cast<unsigned long long>(soup_faces));
    out += line;
  }
  const double pixels = static_cast<double>(stats.width) * stats.height;
  auto pct = [&](uint64_t n) { return pixels > 0 ? 100.0 * static_cast<double>(n) / pixels : 0.0; };
  std::snprintf(line, sizeof line,
                "  mask: background %.1f%%, facing away %.1f%%, shadowed %.1f%%, lit %.1f%%\n",
                pct(stats.counts.background), pct(stats.counts.facing_away),
                pct(stats.counts.shadowed), pct(stats.counts.lit));
  out += line;
  for (const auto& [name, value] : stats.extra) {
    std::snprintf(line, sizeof line, "  %s: %g\n", name.c_str(), value);
    out += line;
  }
  for (size_t v = 0; v < stats.light_views.size(); ++v) {
    std::snprintf(line, sizeof line, "  light view %zu:", v);
    out += line;
    for (const auto& [name, value] : stats.light_views[v]) {
      std::snprintf(line, sizeof line, " %s %g;", name.c_str(), value);
      out += line;
    }
    out += "\n";
  }
  return out;
}

}  // namespace shadow
