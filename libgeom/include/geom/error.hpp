// SPDX-License-Identifier: GPL-3.0-or-later
// Data errors: what bad input produces. Programmer errors are SHADOWKIT_ASSERT instead.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>
#include <variant>

// Broken preconditions of our own code; never used for untrusted data.
#define SHADOWKIT_ASSERT(cond) assert(cond)

namespace geom {

enum class ErrorCode {
  kIo,           // file missing, unreadable, or unwritable
  kFormat,       // syntax error, truncated data, unknown format
  kRange,        // index out of range, counts that do not add up
  kEmpty,        // no faces (or no vertices) where a mesh was expected
  kUnsupported,  // valid file using a feature we do not read
  kInvalidMesh,  // a precondition on the mesh (e.g. not a closed manifold)
  kUsage,        // bad option value
};

// One problem with one input. `file` names the input, `location` points inside it
// (line, byte offset, face or vertex index with a position) and may be empty.
struct Error {
  ErrorCode code = ErrorCode::kFormat;
  std::string message;
  std::string file;
  std::string location;

  // "FILE: LOCATION: MESSAGE" on one line, the form the CLI prints.
  std::string to_string() const {
    std::string s = file.empty() ? std::string() : file + ": ";
    if (!location.empty()) s += location + ": ";
    return s + message;
  }
};

// A value or the Error that prevented it (std::expected is C++23).
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}
  Result(Error error) : state_(std::move(error)) {}

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(state_); }
  const T& value() const& { return std::get<0>(state_); }
  T&& value() && { return std::get<0>(std::move(state_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

// Success or an Error, for operations without a value.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)) {}
  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return *error_; }

 private:
  std::optional<Error> error_;
};

}  // namespace geom
