// SPDX-License-Identifier: GPL-3.0-or-later
#include "sys/isolated.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(__SANITIZE_ADDRESS__)
#define SHADOWKIT_SANITIZER_RUNTIME 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SHADOWKIT_SANITIZER_RUNTIME 1
#endif
#endif
#ifdef SHADOWKIT_SANITIZER_RUNTIME
#include <sanitizer/common_interface_defs.h>
#endif

namespace geom::sys {
namespace {

bool write_all(int fd, const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

// The step page of the isolated work this process runs (shared with its parent), or null.
constexpr size_t kStepBytes = 64;
char* g_step_page = nullptr;

// A page both processes see: the child's step marks survive its crash.
struct SharedPage {
  char* data = nullptr;
  SharedPage() {
    void* p =
        ::mmap(nullptr, kStepBytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (p != MAP_FAILED) {
      data = static_cast<char*>(p);
      data[0] = '\0';
    }
  }
  ~SharedPage() {
    if (data) ::munmap(data, kStepBytes);
  }
  SharedPage(const SharedPage&) = delete;
  SharedPage& operator=(const SharedPage&) = delete;
};

}  // namespace

void mark_step(std::string_view name) {
  if (!g_step_page) return;
  const size_t n = std::min(name.size(), kStepBytes - 1);
  std::memcpy(g_step_page, name.data(), n);
  g_step_page[n] = '\0';
  // Fault injection: nothing in CGAL crashes on demand, so the handling of a crash inside a
  // step is tested end to end by naming the step here (isolated work only).
  const char* crash_at = std::getenv("SHADOWKIT_CRASH_AT_STEP");
  if (crash_at && name == crash_at) std::raise(SIGSEGV);
}

std::string describe(const IsolatedOutcome& outcome, double seconds) {
  using End = IsolatedOutcome::End;
  switch (outcome.end) {
    case End::kReturned:
      return "finished";
    case End::kNoResult:
      return "gave no result";
    case End::kCrashed: {
      const char* name = sigabbrev_np(outcome.signal);
      return "crashed (signal " + std::to_string(outcome.signal) +
             (name ? std::string(", SIG") + name : std::string()) + ")";
    }
    case End::kTimedOut: {
      char text[64];
      std::snprintf(text, sizeof text, "ran past its %.0f s limit", seconds);
      return text;
    }
    case End::kCannotRun:
      break;
  }
  return "could not be started (no fork)";
}

std::optional<std::vector<uint8_t>> run_isolated(
    const std::function<std::optional<std::vector<uint8_t>>()>& work, double seconds) {
  return run_isolated_traced(work, seconds).bytes;
}

IsolatedOutcome run_isolated_traced(
    const std::function<std::optional<std::vector<uint8_t>>()>& work, double seconds) {
  IsolatedOutcome outcome;
  SharedPage page;
  int fds[2];
  if (!page.data || ::pipe(fds) != 0) return outcome;
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return outcome;
  }
  if (child == 0) {
    g_step_page = page.data;
#ifdef SHADOWKIT_SANITIZER_RUNTIME
    // A crash here is what the child is for: the parent reports it as the step's failure.
    // A fuzzer's death callback (inherited through fork) would file it as its own crash.
    __sanitizer_set_death_callback(nullptr);
#endif
    ::close(fds[0]);
    std::optional<std::vector<uint8_t>> out;
    try {
      out = work();
    } catch (...) {
      out.reset();
    }
    const bool sent = out && write_all(fds[1], out->data(), out->size());
    ::_exit(sent ? 0 : 1);  // no destructors, no flushing of the parent's buffers
  }
  ::close(fds[1]);
  std::vector<uint8_t> bytes;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  bool finished = false, timed_out = false;
  uint8_t chunk[1 << 16];
  while (!finished) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{.fd = fds[0], .events = POLLIN, .revents = 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<int64_t>(left.count(), 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      finished = n == 0;  // end of file: the child closed its end (exited)
      break;
    }
    bytes.insert(bytes.end(), chunk, chunk + n);
  }
  ::close(fds[0]);
  if (!finished || timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  outcome.last_step.assign(page.data, ::strnlen(page.data, kStepBytes));
  if (timed_out) {
    outcome.end = IsolatedOutcome::End::kTimedOut;
  } else if (WIFSIGNALED(status)) {
    outcome.end = IsolatedOutcome::End::kCrashed;
    outcome.signal = WTERMSIG(status);
  } else if (!finished || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    outcome.end = IsolatedOutcome::End::kNoResult;
  } else {
    outcome.end = IsolatedOutcome::End::kReturned;
    outcome.bytes = std::move(bytes);
  }
  return outcome;
}

}  // namespace geom::sys
