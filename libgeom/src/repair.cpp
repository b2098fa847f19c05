// SPDX-License-Identifier: GPL-3.0-or-later
// STUB: replaced by repair (helper C).
#include "geom/repair.hpp"
namespace geom {
RepairResult repair(const Mesh& mesh, const RepairOptions&) { RepairResult r; r.mesh = mesh; r.reason = "not implemented"; return r; }
}
