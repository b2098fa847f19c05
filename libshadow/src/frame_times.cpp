// SPDX-License-Identifier: GPL-3.0-or-later
#include "shadow/frame_times.hpp"

#include <algorithm>

namespace shadow {

namespace {

std::vector<double> sorted(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values;
}

}  // namespace

double FrameTimes::median() const {
  if (frame_ms.empty()) return 0.0;
  const std::vector<double> v = sorted(frame_ms);
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double FrameTimes::p90() const {
  if (frame_ms.empty()) return 0.0;
  const std::vector<double> v = sorted(frame_ms);
  const size_t n = v.size();
  return v[std::min(n - 1, static_cast<size_t>(0.9 * static_cast<double>(n)))];
}

}  // namespace shadow
