// SPDX-License-Identifier: GPL-3.0-or-later
#include "view_flags.hpp"

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

#include "geom/ground.hpp"
#include "geom/io.hpp"

namespace tools {
namespace {

std::string_view trimmed(std::string_view text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// One finite decimal number, nothing else ("1e999", "nan", "inf", "1x", "0x1" are not).
std::optional<double> parse_finite(std::string_view text) {
  text = trimmed(text);
  // from_chars takes no '+'; a single one is still a number ("+-1" is not).
  if (text.size() > 1 && text.front() == '+' && text[1] != '-') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() ||
      !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

// "X,Y,Z": exactly three finite numbers separated by commas.
std::optional<glm::dvec3> parse_point(std::string_view text) {
  glm::dvec3 point(0.0);
  for (int i = 0; i < 3; ++i) {
    const size_t comma = text.find(',');
    if ((i < 2) != (comma != std::string_view::npos)) return std::nullopt;
    const std::optional<double> value = parse_finite(text.substr(0, comma));
    if (!value) return std::nullopt;
    point[i] = *value;
    text.remove_prefix(i < 2 ? comma + 1 : text.size());
  }
  return point;
}

// Parses `text` (when given) into `out`; the error names the flag.
geom::Status parse_flag(const char* flag, const std::optional<std::string>& text,
                        std::optional<glm::dvec3>& out) {
  if (!text) return {};
  out = parse_point(*text);
  if (out) return {};
  return geom::Error{.code = geom::ErrorCode::kUsage,
                     .message = std::string(flag) +
                                ": expected X,Y,Z (three finite numbers, e.g. 0,-1,0.5), got '" +
                                *text + "'"};
}

std::optional<geom::LightKind> light_kind(const std::string& name) {
  if (name == "point") return geom::LightKind::kPoint;
  if (name == "spot") return geom::LightKind::kSpot;
  if (name == "directional") return geom::LightKind::kDirectional;
  return std::nullopt;
}

}  // namespace

void add_view_flags(CLI::App& app, ViewFlags& flags) {
  app.add_option("--camera", flags.camera, "Camera name or index (default: the first)");
  app.add_option("--light", flags.light, "Light name or index (default: the first)");
  app.add_flag("--ground", flags.ground,
               "Add a floor under the scene's bounds (a thin box 'ground') to receive its "
               "shadow; the default camera and light frame it too");
  app.add_option("--camera-pos", flags.camera_pos,
                 "Place the camera at X,Y,Z (alone: it looks at the scene's centre; keeps the "
                 "camera's field of view and near plane)")
      ->type_name("X,Y,Z");
  app.add_option("--look-at", flags.look_at,
                 "Aim the camera at X,Y,Z (alone: from the camera's own position), +Y up")
      ->type_name("X,Y,Z");
  app.add_option("--light-pos", flags.light_pos, "Place the point or spot light at X,Y,Z")
      ->type_name("X,Y,Z");
  app.add_option("--light-dir", flags.light_dir,
                 "Where the spot or directional light shines, X,Y,Z (e.g. 0,-1,0: straight "
                 "down; default: the light's own, or toward the scene's centre)")
      ->type_name("X,Y,Z");
  app.add_option("--light-kind", flags.light_kind,
                 "Light kind: point, spot or directional (default: the chosen light's)")
      ->type_name("KIND");
  app.add_option("--casters", flags.casters,
                 "Which meshes cast: all (valid closed blockers by their silhouettes, the others "
                 "as triangle soups), valid (the others only receive), soup (every mesh as a "
                 "soup: what the general path costs)")
      ->check(CLI::IsMember({"all", "valid", "soup"}))
      ->capture_default_str();
}

geom::Result<shadow::FrameOptions> frame_options(const ViewFlags& flags, int width, int height) {
  shadow::FrameOptions options{
      .width = width, .height = height, .camera = flags.camera, .light = flags.light};
  for (geom::Status parsed :
       {parse_flag("--camera-pos", flags.camera_pos, options.camera_position),
        parse_flag("--look-at", flags.look_at, options.look_at),
        parse_flag("--light-pos", flags.light_pos, options.light_position),
        parse_flag("--light-dir", flags.light_dir, options.light_direction)}) {
    if (!parsed) return parsed.error();
  }
  if (options.light_direction && *options.light_direction == glm::dvec3(0.0)) {
    return geom::Error{.code = geom::ErrorCode::kUsage,
                       .message = "--light-dir: '" + *flags.light_dir +
                                  "' has no length, so no direction to shine in"};
  }
  if (!flags.light_kind.empty()) {
    options.light_kind = light_kind(flags.light_kind);
    if (!options.light_kind) {
      return geom::Error{.code = geom::ErrorCode::kUsage,
                         .message = "--light-kind: expected point, spot or directional, got '" +
                                    flags.light_kind + "'"};
    }
  }
  return options;
}

void apply_scene_flags(const ViewFlags& flags, geom::Scene& scene) {
  if (flags.ground) geom::add_ground(scene);
}

geom::Result<geom::PreparedScene> load_render_scene(const std::string& path) {
  const geom::LoadOptions decoded{.images = geom::ImageData::kDecoded};
  if (geom::is_prepared_file(path)) return geom::read_prepared(path, decoded);
  geom::Result<geom::Scene> scene = geom::load(path, decoded);
  if (!scene) return scene.error();
  return geom::PreparedScene{.scene = std::move(scene.value())};
}

shadow::Casters casters(const ViewFlags& flags) {
  if (flags.casters == "valid") return shadow::Casters::kValid;
  if (flags.casters == "soup") return shadow::Casters::kSoup;
  return shadow::Casters::kAll;
}

}  // namespace tools
