// SPDX-License-Identifier: GPL-3.0-or-later
// Work that may crash or hang run in a child process (fork): a fault or the time limit costs
// only that attempt, never the caller. For third-party code known to fail that way on some
// inputs (CGAL 5.5's experimental autorefinement segfaults on some meshes).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace geom::sys {

// Runs `work` in a forked child and returns the bytes it produced, or nullopt when it
// returned nullopt, crashed, or ran past `seconds` (then it is killed). The child shares
// nothing back but those bytes; it must not use threads the parent started (TBB) nor
// write to the parent's streams. Without fork (or when it fails): nullopt.
std::optional<std::vector<uint8_t>> run_isolated(
    const std::function<std::optional<std::vector<uint8_t>>()>& work, double seconds);

}  // namespace geom::sys
