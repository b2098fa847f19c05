// SPDX-License-Identifier: GPL-3.0-or-later
// Whole-file input and staged output (geom/files.hpp).
#include "geom/files.hpp"

#include <atomic>
#include <random>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace geom {
namespace {

Error file_error(ErrorCode code, const std::filesystem::path& path, std::string message) {
  return Error{code, std::move(message), path.string(), ""};
}

// Closes the descriptor on every path out.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

bool write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return true;
}

}  // namespace

Result<std::string> read_whole_file(const std::filesystem::path& path, uint64_t max_bytes) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever.
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) {
    std::error_code ec;
    return file_error(
        ErrorCode::kIo, path,
        std::filesystem::exists(path, ec) ? "cannot open for reading" : "no such file");
  }
  struct stat st {};
  if (::fstat(file.fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    return file_error(ErrorCode::kIo, path, "not a regular file");
  }
  if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    return file_error(ErrorCode::kRange, path,
                      "holds " + std::to_string(st.st_size) + " bytes, more than the " +
                          std::to_string(max_bytes) + " expected");
  }
  // Read to the end rather than trusting st_size: a file may grow while it is read; the
  // bound still holds.
  std::string data;
  data.reserve(static_cast<size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(file.fd, buffer, sizeof buffer);
    if (n < 0) return file_error(ErrorCode::kIo, path, "read error");
    if (n == 0) break;
    if (data.size() + static_cast<size_t>(n) > max_bytes) {
      return file_error(ErrorCode::kRange, path,
                        "more than the " + std::to_string(max_bytes) + " bytes expected");
    }
    data.append(buffer, static_cast<size_t>(n));
  }
  return data;
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::exists(b, ec) && std::filesystem::equivalent(a, b, ec)) return true;
  const std::filesystem::path ca = std::filesystem::weakly_canonical(a, ec);
  if (ec) return false;
  const std::filesystem::path cb = std::filesystem::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

StagedFiles::~StagedFiles() {
  discard();
}

std::filesystem::path StagedFiles::reserve(const std::filesystem::path& target) {
  // Unique across processes (pid), threads and calls (counter), and runs that reuse a pid
  // (random): two writers of the same target never share a temporary.
  static std::atomic<uint64_t> counter{0};
  static const uint64_t salt = std::random_device{}();
  std::filesystem::path temporary = target;
  temporary += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
               std::to_string(salt % 1000000);
  staged_.push_back({temporary, target});
  return temporary;
}

Status StagedFiles::add(const std::filesystem::path& target, std::string_view bytes) {
  const std::filesystem::path temporary = reserve(target);
  // O_EXCL: never write through a file (or a link) that is already there.
  Descriptor out{::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644)};
  if (out.fd < 0) {
    discard();
    return file_error(ErrorCode::kIo, target, "cannot create the file");
  }
  const bool written = write_all(out.fd, bytes);
  const bool closed = ::close(std::exchange(out.fd, -1)) == 0;
  if (!written || !closed) {
    discard();
    return file_error(ErrorCode::kIo, target, "cannot write the file (disk full?)");
  }
  return {};
}

Status StagedFiles::commit() {
  std::error_code ec;
  for (size_t i = 0; i < staged_.size(); ++i) {
    std::filesystem::rename(staged_[i].temporary, staged_[i].target, ec);
    if (ec) {
      const std::filesystem::path failed = staged_[i].target;
      for (size_t k = 0; k < i; ++k) std::filesystem::remove(staged_[k].target, ec);
      staged_.erase(staged_.begin(), staged_.begin() + static_cast<std::ptrdiff_t>(i));
      discard();
      return file_error(ErrorCode::kIo, failed, "cannot rename the written file into place");
    }
  }
  staged_.clear();
  return {};
}

void StagedFiles::discard() {
  std::error_code ec;
  for (const Staged& s : staged_) std::filesystem::remove(s.temporary, ec);
  staged_.clear();
}

Status write_whole_file(const std::filesystem::path& path, std::string_view bytes) {
  StagedFiles out;
  if (Status added = out.add(path, bytes); !added) return added;
  return out.commit();
}

}  // namespace geom
