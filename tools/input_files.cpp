// SPDX-License-Identifier: GPL-3.0-or-later
#include "input_files.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string_view>
#include <system_error>

#include "geom/io.hpp"

namespace tools {
namespace {

bool is_mesh_file(const std::filesystem::path& path) {
  static constexpr std::array<std::string_view, 6> kExtensions = {".gltf", ".glb", ".obj",
                                                                  ".ply",  ".off", ".stl"};
  const std::string ext = geom::extension_of(path);
  return std::find(kExtensions.begin(), kExtensions.end(), ext) != kExtensions.end();
}

}  // namespace

bool expand_inputs(const std::vector<std::string>& inputs, std::vector<std::string>& files) {
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(input, ec)) {
      files.push_back(input);  // a missing file is reported by the loader, with its name
      continue;
    }
    std::vector<std::string> found;
    for (auto it = std::filesystem::recursive_directory_iterator(input, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_regular_file(ec) && is_mesh_file(it->path())) found.push_back(it->path().string());
    }
    if (ec) {
      std::fprintf(stderr, "shadowkit: %s: cannot read directory: %s\n", input.c_str(),
                   ec.message().c_str());
      return false;
    }
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return true;
}

}  // namespace tools
