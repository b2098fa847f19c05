// SPDX-License-Identifier: GPL-3.0-or-later
// Compiled programs by (stages, defines), kept for the renderer's lifetime: every pass asks
// for its program each frame, and only the first ask compiles.
#pragma once

#include <initializer_list>
#include <map>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "gl/program.hpp"

namespace shadow::gl {

class ProgramCache {
 public:
  geom::Result<const Program*> get(std::initializer_list<Stage> stages,
                                   const std::vector<std::string>& defines = {});

 private:
  std::map<std::string, Program> programs_;
};

}  // namespace shadow::gl
