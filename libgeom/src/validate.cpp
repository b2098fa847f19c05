// SPDX-License-Identifier: GPL-3.0-or-later
// STUB: replaced by validation (helper B).
#include "geom/validate.hpp"
namespace geom {
const char* problem_name(Problem) { return "?"; }
ValidationReport validate(const Mesh& mesh, const ValidateOptions&) { ValidationReport r; r.name = mesh.name; return r; }
bool is_closed_manifold(const Mesh&) { return false; }
std::string shadow_meaning(const ValidationReport&) { return ""; }
}
