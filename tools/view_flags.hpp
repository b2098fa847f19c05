// SPDX-License-Identifier: GPL-3.0-or-later
// The scene and view flags that every rendering command shares (--camera, --light, --ground,
// --camera-pos, --look-at, --light-pos, --light-dir, --light-kind, --casters): declared once,
// turned into shadow::FrameOptions and scene changes once.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "geom/error.hpp"
#include "geom/prepared.hpp"
#include "geom/scene.hpp"
#include "shadow/frame.hpp"
#include "shadow/renderer.hpp"

namespace tools {

struct ViewFlags {
  std::string camera;  // a camera's name or index
  std::string light;   // a light's name or index
  bool ground = false;
  std::optional<std::string> camera_pos;  // "X,Y,Z"; nullopt: not given
  std::optional<std::string> look_at;
  std::optional<std::string> light_pos;
  std::optional<std::string> light_dir;
  std::string light_kind;       // point, spot, directional; empty: the chosen light's
  std::string casters = "all";  // all, valid or soup (shadow::Casters)
};

void add_view_flags(CLI::App& app, ViewFlags& flags);

// The frame options the flags ask for, at `width` x `height`. Needs no scene, so bad flags
// fail before any file is read; the error (kUsage) is one line naming the flag, e.g.
// "--light-dir: expected X,Y,Z (three finite numbers), got '1,2'". make_frame checks the
// combinations.
geom::Result<shadow::FrameOptions> frame_options(const ViewFlags& flags, int width, int height);

// What the flags change in the scene itself: --ground adds geom::add_ground's floor. Call it
// before make_frame, so that a framing camera and light, and a camera given only a position,
// frame the scene with its ground.
void apply_scene_flags(const ViewFlags& flags, geom::Scene& scene);

// The scene a rendering command reads: a prepared .glb (shadowkit prep) with prep's
// verdicts, so that nothing is validated again, or any other scene file, prepared in memory
// by the renderer (no verdicts).
geom::Result<geom::PreparedScene> load_render_scene(const std::string& path);

// Which meshes cast, and how (--casters), for shadow::Renderer::create.
shadow::Casters casters(const ViewFlags& flags);

}  // namespace tools
