// SPDX-License-Identifier: GPL-3.0-or-later
// The nesting bound every JSON text passes before a parser sees it (io_internal.hpp).
#include "io/io_internal.hpp"

namespace geom::io {

Status check_json_depth(std::string_view json, const std::string& file, size_t limit) {
  size_t depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character, whatever it is
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) {
        return make_error(ErrorCode::kFormat, file, "byte " + std::to_string(i),
                          "JSON nested deeper than " + std::to_string(limit) + " levels");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return {};
}

}  // namespace geom::io
