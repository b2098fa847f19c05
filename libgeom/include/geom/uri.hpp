// SPDX-License-Identifier: GPL-3.0-or-later
// The files a scene may open besides itself. A glTF URI is a reference relative to the
// scene's own folder and to nothing else: whatever a file from a stranger names, reading
// it opens only regular files inside that folder.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "geom/error.hpp"

namespace geom {

// Whether `uri` is a "data:" URI (embedded bytes, nothing to open).
bool is_data_uri(std::string_view uri);

// The lexical half of resolve_uri, which touches no file: the decoded, normalized path of
// `uri` relative to the scene's folder, or the Error for a scheme, an absolute path, an
// escape by "..", an encoded NUL, a malformed escape or an empty URI.
Result<std::filesystem::path> uri_relative_path(const std::filesystem::path& scene_file,
                                                std::string_view uri, const std::string& what);

// The regular file inside `scene_file`'s folder that `uri` (percent-encoded, relative)
// names, as a canonical path. Refused with an Error naming `scene_file` and `what` (e.g.
// "buffer 0"): an empty URI, a scheme ("http:", "file:"), an absolute path, a path that
// leaves the folder by "..", by a symlink or by an encoded NUL, a missing file, and
// anything but a regular file (FIFOs, devices, folders). The checks that need no file
// system come first, so a refused path outside the folder says nothing of what is there.
Result<std::filesystem::path> resolve_uri(const std::filesystem::path& scene_file,
                                          std::string_view uri, const std::string& what);

}  // namespace geom
