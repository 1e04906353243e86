#include "bridges/can/counter.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace plans::can {
namespace {

constexpr CounterCheck kOk{CounterStatus::ok, 0};
constexpr CounterCheck kRepeated{CounterStatus::repeated, 0};
constexpr CounterCheck skipped(int n) { return {CounterStatus::skipped, static_cast<std::uint8_t>(n)}; }

TEST(CounterChecker, FirstFrameIsOkWhateverItsCounter) {
  for (int first = 0; first < 16; ++first) {
    CounterChecker checker;
    EXPECT_EQ(checker.check(0x300, static_cast<std::uint8_t>(first)), kOk) << first;
  }
}

TEST(CounterChecker, IncrementsWrapModulo16) {
  CounterChecker checker;
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(checker.check(0x301, static_cast<std::uint8_t>((7 + i) % 16)), kOk) << i;
  }
  EXPECT_EQ(checker.totals().ok, 50U);
  EXPECT_EQ(checker.totals().repeated, 0U);
  EXPECT_EQ(checker.totals().skipped, 0U);
}

TEST(CounterChecker, RepeatedCounter) {
  CounterChecker checker;
  checker.check(0x300, 4);
  EXPECT_EQ(checker.check(0x300, 4), kRepeated);
  EXPECT_EQ(checker.check(0x300, 4), kRepeated);
  EXPECT_EQ(checker.check(0x300, 5), kOk);  // the sequence resumes
  EXPECT_EQ(checker.totals().repeated, 2U);
}

TEST(CounterChecker, SkippedCountsTheLostFramesAcrossTheWrap) {
  CounterChecker checker;
  checker.check(0x300, 14);
  EXPECT_EQ(checker.check(0x300, 0), skipped(1));   // 15 lost
  EXPECT_EQ(checker.check(0x300, 1), kOk);
  EXPECT_EQ(checker.check(0x300, 5), skipped(3));   // 2, 3, 4 lost
  EXPECT_EQ(checker.check(0x300, 4), skipped(14));  // one back = 14 lost (4 bits cannot tell)
  EXPECT_EQ(checker.totals().skipped, 3U);
  EXPECT_EQ(checker.totals().frames_missed, 18U);
  EXPECT_EQ(checker.totals().ok, 2U);
}

TEST(CounterChecker, OnlyTheLowNibbleCounts) {
  CounterChecker checker;
  checker.check(0x302, 0x13);           // counter 3
  EXPECT_EQ(checker.check(0x302, 0xF4), kOk);  // counter 4
}

TEST(CounterChecker, IdsAreIndependent) {
  CounterChecker checker;
  checker.check(0x300, 0);
  checker.check(0x301, 9);
  EXPECT_EQ(checker.check(0x300, 1), kOk);
  EXPECT_EQ(checker.check(0x301, 10), kOk);
  EXPECT_EQ(checker.check(0x301, 10), kRepeated);
  EXPECT_EQ(checker.check(0x300, 3), skipped(1));
  EXPECT_EQ(checker.totals(0x300), (CounterTotals{2, 0, 1, 1}));
  EXPECT_EQ(checker.totals(0x301), (CounterTotals{2, 1, 0, 0}));
  EXPECT_EQ(checker.totals(0x305), CounterTotals{});
  EXPECT_EQ(checker.totals(), (CounterTotals{4, 1, 1, 1}));
}

TEST(CounterChecker, ResetMakesTheNextFrameOkAndKeepsTotals) {
  CounterChecker checker;
  checker.check(0x300, 0);
  checker.check(0x301, 0);
  checker.check(0x300, 0);  // repeated
  checker.reset();
  EXPECT_EQ(checker.check(0x300, 9), kOk);
  EXPECT_EQ(checker.check(0x301, 0), kOk);  // would be repeated without the reset
  EXPECT_EQ(checker.totals().repeated, 1U);
  EXPECT_EQ(checker.check(0x301, 1), kOk);
  // Resetting one ID leaves the others checked.
  checker.reset(0x300);
  EXPECT_EQ(checker.check(0x300, 3), kOk);
  EXPECT_EQ(checker.check(0x301, 1), kRepeated);
  checker.reset(0x7FF);  // never seen: nothing happens
  EXPECT_EQ(checker.check(0x300, 4), kOk);
}

TEST(CounterChecker, StatusNames) {
  EXPECT_EQ(to_string(CounterStatus::ok), "ok");
  EXPECT_EQ(to_string(CounterStatus::repeated), "repeated");
  EXPECT_EQ(to_string(CounterStatus::skipped), "skipped");
}

}  // namespace
}  // namespace plans::can
