// SPDX-License-Identifier: GPL-3.0-or-later
// URI resolution confined to the scene's folder (geom/uri.hpp).
#include "geom/uri.hpp"

#include <cctype>
#include <optional>
#include <system_error>

namespace geom {
namespace {

Error refuse(ErrorCode code, const std::string& scene_file, const std::string& what,
             std::string_view uri, const std::string& why) {
  std::string shown(uri.substr(0, 80));
  if (uri.size() > 80) shown += "...";
  for (char& c : shown) {
    if (static_cast<unsigned char>(c) < 0x20) c = '?';  // keep the message on one line
  }
  return Error{code, "URI '" + shown + "' " + why, scene_file, what};
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// RFC 3986 percent-decoding; nullopt for a malformed escape.
std::optional<std::string> percent_decode(std::string_view uri) {
  std::string out;
  out.reserve(uri.size());
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      out += uri[i];
      continue;
    }
    if (i + 2 >= uri.size()) return std::nullopt;
    const int hi = hex_digit(uri[i + 1]), lo = hex_digit(uri[i + 2]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return out;
}

// "scheme:" at the start (RFC 3986 3.1); also catches Windows drive letters ("C:").
bool has_scheme(std::string_view uri) {
  const size_t colon = uri.find(':');
  if (colon == std::string_view::npos || colon == 0) return false;
  if (!std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
  for (size_t i = 1; i < colon; ++i) {
    const unsigned char c = static_cast<unsigned char>(uri[i]);
    if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return false;
  }
  return true;
}

bool starts_with_dir(const std::filesystem::path& path, const std::filesystem::path& dir) {
  auto p = path.begin();
  for (auto d = dir.begin(); d != dir.end(); ++d, ++p) {
    if (d->empty()) continue;  // a trailing separator
    if (p == path.end() || *p != *d) return false;
  }
  return true;
}

}  // namespace

bool is_data_uri(std::string_view uri) {
  return uri.size() >= 5 && (uri.substr(0, 5) == "data:" || uri.substr(0, 5) == "DATA:");
}

Result<std::filesystem::path> uri_relative_path(const std::filesystem::path& scene_file,
                                                std::string_view uri, const std::string& what) {
  namespace fs = std::filesystem;
  const std::string file = scene_file.string();
  if (uri.empty()) return refuse(ErrorCode::kFormat, file, what, uri, "is empty");
  if (has_scheme(uri)) {
    return refuse(ErrorCode::kUnsupported, file, what, uri,
                  "has a scheme: only files in the scene's folder are read");
  }
  const std::optional<std::string> decoded = percent_decode(uri);
  if (!decoded) return refuse(ErrorCode::kFormat, file, what, uri, "has a malformed %-escape");
  if (decoded->find('\0') != std::string::npos) {
    return refuse(ErrorCode::kFormat, file, what, uri, "holds an encoded NUL");
  }
  if (decoded->front() == '/' || decoded->front() == '\\') {
    return refuse(ErrorCode::kIo, file, what, uri,
                  "is an absolute path: only files in the scene's folder are read");
  }
  const fs::path relative = fs::path(*decoded).lexically_normal();
  if (relative.empty() || *relative.begin() == "..") {
    return refuse(ErrorCode::kIo, file, what, uri,
                  "leaves the scene's folder: only files in it are read");
  }
  return relative;
}

Result<std::filesystem::path> resolve_uri(const std::filesystem::path& scene_file,
                                          std::string_view uri, const std::string& what) {
  namespace fs = std::filesystem;
  const std::string file = scene_file.string();
  Result<fs::path> relative = uri_relative_path(scene_file, uri, what);
  if (!relative) return relative.error();
  std::error_code ec;
  const fs::path parent = scene_file.has_parent_path() ? scene_file.parent_path() : fs::path(".");
  const fs::path folder = fs::canonical(parent, ec);
  if (ec) return refuse(ErrorCode::kIo, file, what, uri, "cannot be resolved: no scene folder");
  const fs::path candidate = folder / *relative;
  if (!fs::exists(candidate, ec)) {
    return refuse(ErrorCode::kIo, file, what, uri, "names no file in the scene's folder");
  }
  const fs::path resolved = fs::canonical(candidate, ec);
  if (ec || !starts_with_dir(resolved, folder)) {
    return refuse(ErrorCode::kIo, file, what, uri,
                  "leaves the scene's folder through a symlink: only files in it are read");
  }
  if (!fs::is_regular_file(resolved, ec)) {
    return refuse(ErrorCode::kIo, file, what, uri, "is not a regular file");
  }
  return resolved;
}

}  // namespace geom
