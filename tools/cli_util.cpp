// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_util.hpp"

#include <charconv>
#include <cstdio>

#include "geom/files.hpp"

namespace tools {

bool parse_size(const std::string& text, int& width, int& height) {
  char x = 0;
  char extra = 0;
  return std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &extra) == 3 &&
         (x == 'x' || x == 'X');
}

std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> items;
  while (!text.empty()) {
    const size_t comma = text.find(',');
    std::string_view item = text.substr(0, comma);
    const size_t first = item.find_first_not_of(" \t");
    if (first != std::string_view::npos) {
      item = item.substr(first, item.find_last_not_of(" \t") - first + 1);
      items.emplace_back(item);
    }
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
  }
  return items;
}

std::optional<int> parse_int(std::string_view text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

bool write_text(const std::string& path, const std::string& text, std::string& why) {
  const geom::Status written = geom::write_whole_file(path, text);
  if (!written) why = written.error().message;
  return written.ok();
}

std::optional<std::string> refuse_outputs(const std::string& input,
                                          const std::vector<OutputPath>& outputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].path.empty()) continue;
    if (geom::same_file(input, outputs[i].path)) {
      return input + ": refusing to write " + outputs[i].option +
             " over the input (choose another path)";
    }
    for (size_t k = 0; k < i; ++k) {
      if (!outputs[k].path.empty() && geom::same_file(outputs[k].path, outputs[i].path)) {
        return outputs[i].path + ": " + outputs[k].option + " and " + outputs[i].option +
               " name the same file";
      }
    }
  }
  return std::nullopt;
}

}  // namespace tools
