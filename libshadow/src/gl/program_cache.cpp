// SPDX-License-Identifier: GPL-3.0-or-later
#include "gl/program_cache.hpp"

#include <utility>

namespace shadow::gl {

geom::Result<const Program*> ProgramCache::get(std::initializer_list<Stage> stages,
                                               const std::vector<std::string>& defines) {
  std::string key;
  for (const Stage& stage : stages) key += std::string(stage.file) + "+";
  for (const std::string& d : defines) key += "|" + d;
  auto it = programs_.find(key);
  if (it != programs_.end()) return &it->second;
  geom::Result<Program> program = build_program(stages, defines);
  if (!program) return program.error();
  auto [inserted, ok] = programs_.emplace(key, std::move(program.value()));
  return &inserted->second;
}

}  // namespace shadow::gl
