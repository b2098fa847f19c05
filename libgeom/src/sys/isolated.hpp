// SPDX-License-Identifier: GPL-3.0-or-later
// Work that may crash or hang run in a child process (fork): a fault or the time limit costs
// only that attempt, never the caller. For third-party code known to fail that way on some
// inputs (CGAL 5.5's experimental autorefinement and its corefinement segfault on some
// meshes), and for the whole half-edge repair as a last guard.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace geom::sys {

// How isolated work ended, and the last step it marked (mark_step) before that.
struct IsolatedOutcome {
  enum class End {
    kReturned,   // `bytes` holds what the work returned
    kNoResult,   // the work returned nullopt or threw
    kCrashed,    // ended by `signal`
    kTimedOut,   // killed at the limit
    kCannotRun,  // no pipe, no fork
  };
  End end = End::kCannotRun;
  std::optional<std::vector<uint8_t>> bytes;
  int signal = 0;
  std::string last_step;  // empty when the work marked none
};

// Runs `work` in a forked child and returns how it ended. The child shares nothing back but
// its bytes and its step marks; it must not use threads the parent started (TBB) nor write
// to the parent's streams.
IsolatedOutcome run_isolated_traced(
    const std::function<std::optional<std::vector<uint8_t>>()>& work, double seconds);

// The bytes of run_isolated_traced when the work returned them, else nullopt.
std::optional<std::vector<uint8_t>> run_isolated(
    const std::function<std::optional<std::vector<uint8_t>>()>& work, double seconds);

// Inside isolated work: records `name` (its first 63 bytes) as the step the work is in,
// which the parent reads when the child crashes or times out. Elsewhere it does nothing.
// For tests: with SHADOWKIT_CRASH_AT_STEP=<name> in the environment, isolated work
// crashes (SIGSEGV) when it marks that step.
void mark_step(std::string_view name);

// "crashed (signal 11, SIGSEGV)", "ran past its 30 s limit", ... for a message.
std::string describe(const IsolatedOutcome& outcome, double seconds);

}  // namespace geom::sys
