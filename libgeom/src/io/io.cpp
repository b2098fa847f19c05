// SPDX-License-Identifier: GPL-3.0-or-later
// STUB: replaced by the readers (helper A).
#include "geom/io.hpp"
namespace geom {
std::string extension_of(const std::filesystem::path& path) { return path.extension().string(); }
Result<Scene> load(const std::filesystem::path& path) { return Error{ErrorCode::kUnsupported, "not implemented", path.string(), ""}; }
Status save_mesh(const Mesh&, const std::filesystem::path& path) { return Error{ErrorCode::kUnsupported, "not implemented", path.string(), ""}; }
}
