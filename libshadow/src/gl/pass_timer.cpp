// SPDX-License-Identifier: GPL-3.0-or-later
#include "gl/pass_timer.hpp"

#include <algorithm>

namespace shadow::gl {

PassTimer::PassTimer() {
  const std::string name = renderer_name();
  software_ = name.find("llvmpipe") != std::string::npos ||
              name.find("softpipe") != std::string::npos ||
              name.find("swrast") != std::string::npos;
}

void PassTimer::begin(const std::string& name) {
  if (!enabled_) return;
  if (software_) {
    glFinish();
    wall_.emplace_back(name, std::chrono::steady_clock::now());
    return;
  }
  if (!primed_) {
    // llvmpipe answered the first GL_TIME_ELAPSED query of a context with a clock value
    // (measured: 2.9e6 ms for a 160x120 pass); one empty query absorbs that kind of bug.
    Query prime = Query::create(GL_TIME_ELAPSED);
    glBeginQuery(GL_TIME_ELAPSED, prime.id());
    glEndQuery(GL_TIME_ELAPSED);
    GLuint64 ignored = 0;
    glGetQueryObjectui64v(prime.id(), GL_QUERY_RESULT, &ignored);
    primed_ = true;
  }
  queries_.emplace_back(name, Query::create(GL_TIME_ELAPSED));
  glBeginQuery(GL_TIME_ELAPSED, queries_.back().second.id());
}

void PassTimer::end() {
  if (!enabled_) return;
  if (software_) {
    glFinish();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                                wall_.back().second)
                          .count();
    wall_ms_.emplace_back(wall_.back().first, ms);
    return;
  }
  glEndQuery(GL_TIME_ELAPSED);
}

std::vector<std::pair<std::string, double>> PassTimer::collect() {
  std::vector<std::pair<std::string, double>> out;
  auto add = [&](const std::string& name, double ms) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& p) { return p.first == name; });
    if (it == out.end()) {
      out.emplace_back(name, ms);
    } else {
      it->second += ms;
    }
  };
  for (const auto& [name, ms] : wall_ms_) add(name, ms);
  wall_.clear();
  wall_ms_.clear();
  for (auto& [name, query] : queries_) {
    GLuint64 ns = 0;
    glGetQueryObjectui64v(query.id(), GL_QUERY_RESULT, &ns);
    add(name, static_cast<double>(ns) * 1e-6);
  }
  queries_.clear();
  return out;
}

}  // namespace shadow::gl
