// SPDX-License-Identifier: GPL-3.0-or-later
// Skipping a test whose prerequisite is missing (a GL context, the corpus, node): a skip on
// a developer's machine, a failure in CI (CI=true), where everything a test needs must be
// there and a skip would let the run pass without testing it.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

namespace testing_support {

inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::strcmp(ci, "true") == 0;
}

}  // namespace testing_support

// SHADOWKIT_SKIP("why" << detail): skips the test, or fails it in CI. Returns from the
// calling function, like GTEST_SKIP.
#define SHADOWKIT_SKIP(message)                                   \
  do {                                                            \
    if (::testing_support::in_ci()) {                             \
      GTEST_FAIL() << "cannot skip in CI (CI=true): " << message; \
    }                                                             \
    GTEST_SKIP() << message;                                      \
  } while (0)
