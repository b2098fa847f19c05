// SPDX-License-Identifier: GPL-3.0-or-later
// How a validation report looks to a person (table) and to a machine (JSON). Shared by
// check, repair and demo so the three always agree.
#pragma once

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "geom/validate.hpp"

namespace tools {

// The "meshes" entry of `check --json`: every count and verdict of the ValidationReport under
// a key that scripts may rely on, plus "signed_volume" and "meaning".
nlohmann::json report_json(const geom::ValidationReport& report);

// Multi-line readable report of one mesh, indented by `indent` spaces: counts, a few
// sample locations per problem, the verdict and what it means for shadows.
void print_report(std::FILE* out, const geom::ValidationReport& report, int indent = 2);

// "valid blocker" or "NOT a blocker: 3 boundary loops, inward" - one short phrase.
std::string verdict_text(const geom::ValidationReport& report);

// True when stderr is a terminal, the only case in which progress is drawn.
bool progress_enabled();

}  // namespace tools
