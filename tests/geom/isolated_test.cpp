// SPDX-License-Identifier: GPL-3.0-or-later
// sys::run_isolated: the bytes of work that ends well, nothing of work that fails, crashes
// or hangs, and the caller carries on.
#include <gtest/gtest.h>

#include <csignal>
#include <thread>

#include "support/sanitizer.hpp"
#include "sys/isolated.hpp"

namespace {

using geom::sys::run_isolated;
using Bytes = std::vector<uint8_t>;

TEST(Isolated, ReturnsTheBytesOfWorkThatEndsWell) {
  Bytes big(1 << 20);  // more than a pipe holds at once
  for (size_t i = 0; i < big.size(); ++i) big[i] = static_cast<uint8_t>(i * 7);
  const std::optional<Bytes> out = run_isolated([&]() -> std::optional<Bytes> { return big; }, 30);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(*out, big);
  const std::optional<Bytes> empty =
      run_isolated([]() -> std::optional<Bytes> { return Bytes{}; }, 30);
  ASSERT_TRUE(empty.has_value());
  EXPECT_TRUE(empty->empty());
}

TEST(Isolated, WorkThatFailsOrThrowsGivesNothing) {
  EXPECT_FALSE(run_isolated([]() -> std::optional<Bytes> { return std::nullopt; }, 30));
  EXPECT_FALSE(run_isolated([]() -> std::optional<Bytes> { throw std::runtime_error("no"); }, 30));
}

TEST(Isolated, ACrashCostsOnlyTheAttempt) {
  EXPECT_FALSE(run_isolated(
      []() -> std::optional<Bytes> {
        std::raise(SIGSEGV);
        return Bytes{1};
      },
      30));
  // The caller goes on, and the next attempt works.
  EXPECT_TRUE(run_isolated([]() -> std::optional<Bytes> { return Bytes{1}; }, 30));
}

TEST(Isolated, WorkPastTheLimitIsKilled) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(run_isolated(
      []() -> std::optional<Bytes> {
        std::this_thread::sleep_for(std::chrono::seconds(60));
        return Bytes{1};
      },
      0.5));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}

TEST(Isolated, TheTraceNamesHowAndWhereTheWorkEnded) {
  using End = geom::sys::IsolatedOutcome::End;
  const auto crashed = geom::sys::run_isolated_traced(
      []() -> std::optional<Bytes> {
        geom::sys::mark_step("first");
        geom::sys::mark_step("the step that crashes");
        std::raise(SIGSEGV);
        return Bytes{1};
      },
      30);
  EXPECT_EQ(crashed.end, End::kCrashed);
  EXPECT_EQ(crashed.signal, testing_support::segv_as_seen());
  EXPECT_EQ(crashed.last_step, "the step that crashes");
  EXPECT_FALSE(crashed.bytes.has_value());
  EXPECT_NE(geom::sys::describe(crashed, 30).find(testing_support::segv_name_as_seen()),
            std::string::npos);

  const auto late = geom::sys::run_isolated_traced(
      []() -> std::optional<Bytes> {
        geom::sys::mark_step("sleeping");
        std::this_thread::sleep_for(std::chrono::seconds(60));
        return Bytes{1};
      },
      0.5);
  EXPECT_EQ(late.end, End::kTimedOut);
  EXPECT_EQ(late.last_step, "sleeping");

  const auto fine =
      geom::sys::run_isolated_traced([]() -> std::optional<Bytes> { return Bytes{7}; }, 30);
  EXPECT_EQ(fine.end, End::kReturned);
  EXPECT_EQ(fine.bytes, Bytes{7});
  EXPECT_TRUE(fine.last_step.empty());
  // Outside isolated work a mark does nothing.
  geom::sys::mark_step("parent");
}

}  // namespace
