// SPDX-License-Identifier: GPL-3.0-or-later
// The costs of CC's V > R heuristic on this machine (Lloyd et al. 2004 §3.2.1: v per volume
// vertex, r per rasterized pixel, "determined by rendering a typical set of shadow volumes"),
// measured once and stored, so that every later run clamps with the same numbers from its
// first frame on (and the intervals do not change with the timing noise of one run).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace shadow::cc {

struct VolumeCosts {
  double vertex_ms = 0.0;  // v, per volume vertex
  double pixel_ms = 0.0;   // r, per rasterized volume fragment
};

// Where they are kept: $SHADOWKIT_CC_COSTS (a file; set but empty: nowhere), else
// $XDG_CACHE_HOME/shadowkit/cc-costs.json, else $HOME/.cache/shadowkit/cc-costs.json;
// empty when none of these is set.
std::filesystem::path volume_costs_path();

// The costs stored for `renderer` (the GL_RENDERER string), if the file holds valid ones.
// A missing or unreadable file is no error: the caller measures.
std::optional<VolumeCosts> load_volume_costs(const std::string& renderer);

// Stores the costs for `renderer`, keeping other renderers' entries; written to a temporary
// and renamed, so that concurrent runs never see half a file. Best effort: false when the
// file cannot be written (the costs then live for this run only).
bool store_volume_costs(const std::string& renderer, const VolumeCosts& costs);

}  // namespace shadow::cc
