// SPDX-License-Identifier: GPL-3.0-or-later
// Whole frames timed as a user's frame loop pays for them: wall clock from the first call of
// a frame to the sync that ends it, several frames in one process after a warm-up.
#pragma once

#include <vector>

namespace shadow {

struct FrameLoop {
  int frames = 30;  // timed frames
  // Untimed frames first: llvmpipe compiles a shader at its first draw, and a method builds
  // what it keeps across frames on its first.
  int warmup = 2;
};

struct FrameTimes {
  std::vector<double> frame_ms;  // wall-clock milliseconds per timed frame, in order

  // The statistics the peer programs (../shared/peers) print, computed alike so the numbers
  // compare: the median (the mean of the middle two for an even count) and the p90 (the
  // sorted frame at index floor(0.9 n)). Both 0 without frames.
  double median() const;
  double p90() const;
};

}  // namespace shadow
