// SPDX-License-Identifier: GPL-3.0-or-later
// Small parsing and file helpers shared by the subcommands (render, bench, ...).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tools {

// "1024x768" (or "1024X768") into width and height; false for anything else, trailing
// characters included. Does not range-check: shadow::make_frame does.
bool parse_size(const std::string& text, int& width, int& height);

// "a,b,c" into its non-empty, trimmed items, in order ("a,,b" gives {"a", "b"}).
std::vector<std::string> split_list(std::string_view text);

// A whole decimal integer ("512"), or nullopt ("512px", "", "1e3", out of int range).
std::optional<int> parse_int(std::string_view text);

// Writes `text` to a temporary beside `path`, then renames it over `path`: never a partial
// file. On failure returns false with the reason in `why`.
bool write_text(const std::string& path, const std::string& text, std::string& why);

// An output a command was asked for: the option that names it and the path.
struct OutputPath {
  std::string option;  // "-o", "--mask", ...
  std::string path;    // empty: not asked for
};

// Why these outputs cannot be written: one names the input (through any spelling or
// link), or two name the same file; nullopt when they are fine. Commands never overwrite
// their input.
std::optional<std::string> refuse_outputs(const std::string& input,
                                          const std::vector<OutputPath>& outputs);

}  // namespace tools
