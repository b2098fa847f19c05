// SPDX-License-Identifier: GPL-3.0-or-later
// Per-pass GPU time: GL_TIME_ELAPSED queries (they cannot nest), read after the frame. On a
// software rasterizer (llvmpipe) the queries were measured to book one pass's work to a later
// one (a 14M-fragment volume pass read 0.03 ms, the following full-screen pass 87 ms), since
// it bins and rasterizes lazily; there each pass is bracketed by glFinish and timed by the
// wall clock, which on a CPU rasterizer is the device time. Those glFinish calls are what a
// timed frame must not pay, so a frame loop turns the timer off (set_enabled(false)): then
// begin and end do nothing and collect has nothing to return.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "gl/gl.hpp"

namespace shadow::gl {

class PassTimer {
 public:
  PassTimer();  // needs a current context
  void set_enabled(bool enabled) { enabled_ = enabled; }
  void begin(const std::string& name);
  void end();
  // Blocks until every query has a result; returns (pass, ms) in begin order, summing
  // passes that share a name.
  std::vector<std::pair<std::string, double>> collect();

 private:
  std::vector<std::pair<std::string, Query>> queries_;
  bool enabled_ = true;
  bool primed_ = false;
  bool software_ = false;
  std::vector<std::pair<std::string, std::chrono::steady_clock::time_point>> wall_;
  std::vector<std::pair<std::string, double>> wall_ms_;
};

}  // namespace shadow::gl
