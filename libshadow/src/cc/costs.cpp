// SPDX-License-Identifier: GPL-3.0-or-later
// CC's V > R costs, stored per GL renderer.
#include "cc/costs.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include <nlohmann/json.hpp>

namespace shadow::cc {
namespace {

nlohmann::json read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json::object();
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return j.is_object() ? j : nlohmann::json::object();
}

bool positive(const nlohmann::json& v) {
  return v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() > 0.0;
}

}  // namespace

std::filesystem::path volume_costs_path() {
  if (const char* file = std::getenv("SHADOWKIT_CC_COSTS")) return file;
  if (const char* cache = std::getenv("XDG_CACHE_HOME"); cache && *cache)
    return std::filesystem::path(cache) / "shadowkit" / "cc-costs.json";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "shadowkit" / "cc-costs.json";
  return {};
}

std::optional<VolumeCosts> load_volume_costs(const std::string& renderer) {
  const std::filesystem::path path = volume_costs_path();
  if (path.empty()) return std::nullopt;
  const nlohmann::json all = read_file(path);
  const auto it = all.find(renderer);
  if (it == all.end() || !it->is_object()) return std::nullopt;
  const nlohmann::json& entry = *it;
  if (!positive(entry.value("vertex_cost_ns", nlohmann::json())) ||
      !positive(entry.value("raster_cost_ns", nlohmann::json()))) {
    return std::nullopt;
  }
  return VolumeCosts{.vertex_ms = entry["vertex_cost_ns"].get<double>() * 1e-6,
                     .pixel_ms = entry["raster_cost_ns"].get<double>() * 1e-6};
}

bool store_volume_costs(const std::string& renderer, const VolumeCosts& costs) {
  const std::filesystem::path path = volume_costs_path();
  if (path.empty() || !(costs.vertex_ms > 0.0) || !(costs.pixel_ms > 0.0)) return false;
  std::error_code error;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), error);
  nlohmann::json all = read_file(path);
  all[renderer] = {{"vertex_cost_ns", costs.vertex_ms * 1e6},
                   {"raster_cost_ns", costs.pixel_ms * 1e6}};
  std::filesystem::path temporary = path;
  temporary += ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temporary);
    if (!out) return false;
    out << all.dump(2) << "\n";
    if (!out) return false;
  }
  std::filesystem::rename(temporary, path, error);
  if (!error) return true;
  std::filesystem::remove(temporary, error);
  return false;
}

}  // namespace shadow::cc
