// SPDX-License-Identifier: GPL-3.0-or-later
// What a crash looks like from outside in this build: under AddressSanitizer a segmentation
// fault is caught by its handler, which reports it and, with abort_on_error=1 (the project's
// ASAN_OPTIONS, scripts/common.sh), ends the process by SIGABRT instead.
#pragma once

#include <csignal>

namespace testing_support {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

// The signal that ends a process that raised SIGSEGV, with its name.
inline int segv_as_seen() {
  return kAddressSanitizer ? SIGABRT : SIGSEGV;
}
inline const char* segv_name_as_seen() {
  return kAddressSanitizer ? "SIGABRT" : "SIGSEGV";
}

}  // namespace testing_support
