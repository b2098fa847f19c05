// SPDX-License-Identifier: GPL-3.0-or-later
// A cursor over a '\0'-terminated text buffer for the OBJ, PLY (ascii), OFF and STL (ascii)
// readers. Numbers go through std::from_chars (locale-free and much faster than strtod).
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace geom::io {

class TextScanner {
 public:
  explicit TextScanner(std::string_view data)
      : begin_(data.data()), p_(data.data()), end_(data.data() + data.size()) {}

  const char* pos() const { return p_; }
  void set_pos(const char* p) { p_ = p; }
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  bool at_end() const { return p_ >= end_; }

  // Skips blanks within the line (space, tab, CR, and other control characters but '\n').
  void skip_blanks() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\v' || *p_ == '\f'))
      ++p_;
  }
  // Skips all whitespace including newlines.
  void skip_space() {
    while (p_ < end_ &&
           (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\n' || *p_ == '\v' || *p_ == '\f'))
      ++p_;
  }
  // Skips whitespace and '#' comments running to the end of their line.
  void skip_space_and_comments() {
    for (;;) {
      skip_space();
      if (p_ < end_ && *p_ == '#') {
        skip_line();
      } else {
        return;
      }
    }
  }
  // Moves past the next '\n' (or to the end).
  void skip_line() {
    const void* nl = p_ < end_ ? std::memchr(p_, '\n', static_cast<size_t>(end_ - p_)) : nullptr;
    p_ = nl ? static_cast<const char*>(nl) + 1 : end_;
  }
  bool at_line_end() const { return p_ >= end_ || *p_ == '\n' || *p_ == '#'; }

  // The next run of non-blank characters on this line (empty at the line's end).
  std::string_view token() {
    skip_blanks();
    const char* s = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    return {s, static_cast<size_t>(p_ - s)};
  }

  bool parse_double(double& value) {
    if (p_ < end_ && *p_ == '+') ++p_;  // from_chars rejects a leading '+'
    auto [ptr, ec] = std::from_chars(p_, end_, value);
    if (ec == std::errc::result_out_of_range) {
      // from_chars leaves `value` alone on overflow and on underflow alike; strtod tells
      // them apart (HUGE_VAL, later refused as non-finite, or a denormal/zero that is fine).
      char buf[128];
      const size_t n = std::min<size_t>(static_cast<size_t>(ptr - p_), sizeof buf - 1);
      std::memcpy(buf, p_, n);
      buf[n] = '\0';
      value = std::strtod(buf, nullptr);
    } else if (ec != std::errc()) {
      return false;
    }
    if (ptr < end_ && !is_delim(*ptr)) return false;
    p_ = ptr;
    return true;
  }
  template <class Int>
  bool parse_int(Int& value) {
    if (p_ < end_ && *p_ == '+') ++p_;
    auto [ptr, ec] = std::from_chars(p_, end_, value);
    if (ec != std::errc()) return false;
    p_ = ptr;
    return true;
  }

  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  }
  static bool is_delim(char c) { return is_space(c) || c == '#' || c == '\0'; }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
};

}  // namespace geom::io
