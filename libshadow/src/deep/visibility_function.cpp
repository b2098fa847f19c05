// SPDX-License-Identifier: GPL-3.0-or-later
#include "deep/visibility_function.hpp"

#include <algorithm>
#include <limits>

namespace shadow::deep {
namespace {

// Where the compressed function must pass at one depth: within `error` of the average just
// before and just after it, [before - error, after + error] for the steps at that depth.
struct Constraint {
  float depth;
  float lo;
  float hi;
};

// The steps grouped by depth into constraints; a group whose drop exceeds 2 * error is
// two constraints at its depth (before and after), which forces a jump.
std::vector<Constraint> constraints(std::span<const Step> steps, float error) {
  std::vector<Constraint> out;
  float value = 1.0f;
  for (size_t i = 0; i < steps.size();) {
    const float depth = steps[i].depth;
    const float before = value;
    for (; i < steps.size() && steps[i].depth == depth; ++i) value -= steps[i].drop;
    value = std::max(value, 0.0f);
    if (before - value <= 2.0f * error) {
      out.push_back({depth, before - error, value + error});
    } else {
      out.push_back({depth, before - error, before + error});
      out.push_back({depth, value - error, value + error});
    }
  }
  return out;
}

// The greedy corridor over the constraints: a segment from `origin` keeps the range of
// slopes [lo, hi] that pass every constraint since; when the next one closes it, the
// segment ends at the last constraint's depth with the middle slope.
class Corridor {
 public:
  explicit Corridor(Vertex origin) : origin_(origin), last_depth_(origin.depth) {
    out_.push_back(origin);
  }

  void add(const Constraint& c) {
    const float dz = c.depth - origin_.depth;
    if (dz <= 0.0f) {  // at the origin's depth: a jump when the origin misses it
      if (origin_.transmittance >= c.lo && origin_.transmittance <= c.hi) return;
      if (last_depth_ > origin_.depth) close();
      restart({c.depth, std::clamp(origin_.transmittance, c.lo, c.hi)});
      return;
    }
    const float lo = std::max(lo_, (c.lo - origin_.transmittance) / dz);
    const float hi = std::min(hi_, (c.hi - origin_.transmittance) / dz);
    if (lo <= hi) {
      lo_ = lo, hi_ = hi, last_depth_ = c.depth;
      return;
    }
    close();
    add(c);
  }

  std::vector<Vertex> finish() {
    if (last_depth_ > origin_.depth) close();
    return std::move(out_);
  }

 private:
  // Ends the segment at the last constraint that fit; the next starts there.
  void close() {
    const float slope = 0.5f * (lo_ + hi_);
    restart({last_depth_, origin_.transmittance + slope * (last_depth_ - origin_.depth)});
  }

  void restart(Vertex origin) {
    origin_ = origin;
    out_.push_back(origin);
    last_depth_ = origin.depth;
    lo_ = -std::numeric_limits<float>::infinity();
    hi_ = std::numeric_limits<float>::infinity();
  }

  Vertex origin_;
  float last_depth_;
  float lo_ = -std::numeric_limits<float>::infinity();
  float hi_ = std::numeric_limits<float>::infinity();
  std::vector<Vertex> out_;
};

}  // namespace

std::vector<Vertex> compress_steps(std::span<Step> steps, float error) {
  if (steps.empty()) return {};
  std::sort(steps.begin(), steps.end(),
            [](const Step& a, const Step& b) { return a.depth < b.depth; });
  const std::vector<Constraint> all = constraints(steps, error);
  // The function is 1 before the first depth: start there as near 1 as the first allows.
  Corridor corridor({all[0].depth, std::clamp(1.0f, all[0].lo, all[0].hi)});
  for (size_t i = 1; i < all.size(); ++i) corridor.add(all[i]);
  return corridor.finish();
}

float evaluate(std::span<const Vertex> function, float depth) {
  if (function.empty()) return 1.0f;
  if (depth < function[0].depth) return function[0].transmittance;
  for (size_t i = 1; i < function.size(); ++i) {
    const Vertex& b = function[i];
    if (depth < b.depth) {
      const Vertex& a = function[i - 1];
      const float f = (depth - a.depth) / (b.depth - a.depth);
      return a.transmittance + f * (b.transmittance - a.transmittance);
    }
  }
  return function.back().transmittance;
}

}  // namespace shadow::deep
