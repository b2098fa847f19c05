// SPDX-License-Identifier: GPL-3.0-or-later
// Whole files in and out, the one way every command reads its inputs and writes its
// outputs: an input is a regular file (never a FIFO or a device that could block the
// read) of bounded size; outputs appear whole or not at all, and a set of outputs that
// belongs together appears together.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "geom/error.hpp"

namespace geom {

// The bytes of the regular file `path`. Refused (kIo): a missing file, a FIFO, a device, a
// folder (opened without blocking and checked on the open descriptor, so a file swapped
// for a FIFO after a check cannot hang the read); (kRange) a file of more than `max_bytes`.
Result<std::string> read_whole_file(const std::filesystem::path& path,
                                    uint64_t max_bytes = std::numeric_limits<uint64_t>::max());

// Whether `a` and `b` name the same file, through any spelling or link (b need not exist).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// Outputs written to unique temporaries beside their targets, renamed into place only by
// commit() and only when every one was written: a failure leaves none of them (and no
// temporary) behind. Temporaries not committed are removed on destruction.
class StagedFiles {
 public:
  StagedFiles() = default;
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();

  // Writes `bytes` to a fresh temporary for `target`.
  Status add(const std::filesystem::path& target, std::string_view bytes);
  // A fresh temporary name beside `target`, for writers that must open the file
  // themselves; the caller writes it, and commit() renames it like the others.
  std::filesystem::path reserve(const std::filesystem::path& target);
  // Renames every temporary over its target. On a failure the targets renamed so far are
  // removed again and the rest discarded.
  Status commit();

 private:
  struct Staged {
    std::filesystem::path temporary, target;
  };
  void discard();
  std::vector<Staged> staged_;
};

// One output through StagedFiles.
Status write_whole_file(const std::filesystem::path& path, std::string_view bytes);

}  // namespace geom
