#include "bridges/socketcan/backoff.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <stdexcept>
#include <vector>

namespace plans::socketcan {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

std::vector<long> take(Backoff& b, int n) {
  std::vector<long> out;
  for (int i = 0; i < n; ++i) out.push_back(static_cast<long>(b.next().count()));
  return out;
}

TEST(Backoff, DoublesFromInitialAndCapsAtMax) {
  Backoff b(BackoffConfig{milliseconds(100), milliseconds(5000), 2.0});
  EXPECT_EQ(take(b, 9), (std::vector<long>{100, 200, 400, 800, 1600, 3200, 5000, 5000, 5000}));
}

TEST(Backoff, PeekDoesNotAdvanceAndResetStartsOver) {
  Backoff b(BackoffConfig{milliseconds(30), milliseconds(100), 3.0});
  EXPECT_EQ(b.peek(), milliseconds(30));
  EXPECT_EQ(b.peek(), milliseconds(30));
  EXPECT_EQ(take(b, 3), (std::vector<long>{30, 90, 100}));
  EXPECT_EQ(b.peek(), milliseconds(100));
  b.reset();
  EXPECT_EQ(take(b, 2), (std::vector<long>{30, 90}));
}

TEST(Backoff, MultiplierOneIsAConstantWait) {
  Backoff b(BackoffConfig{milliseconds(250), milliseconds(1000), 1.0});
  EXPECT_EQ(take(b, 4), (std::vector<long>{250, 250, 250, 250}));
}

TEST(Backoff, EqualInitialAndMaxIsAConstantWait) {
  Backoff b(BackoffConfig{milliseconds(40), milliseconds(40), 2.0});
  EXPECT_EQ(take(b, 3), (std::vector<long>{40, 40, 40}));
}

TEST(Backoff, LongOutageWithHugeMaxDoesNotOverflow) {
  // A max near the representable limit: the wait must saturate there, never wrap negative.
  const milliseconds huge(std::numeric_limits<milliseconds::rep>::max() / 2);
  Backoff b(BackoffConfig{milliseconds(1), huge, 10.0});
  milliseconds last{0};
  for (int i = 0; i < 200; ++i) {
    const milliseconds w = b.next();
    ASSERT_GE(w, last) << "step " << i;
    ASSERT_LE(w, huge) << "step " << i;
    last = w;
  }
  EXPECT_EQ(last, huge);
}

TEST(Backoff, RejectsBadConfigNamingTheField) {
  EXPECT_THAT([] { check_backoff({milliseconds(0), milliseconds(10), 2.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("initial wait is 0 ms")));
  EXPECT_THAT([] { check_backoff({milliseconds(-5), milliseconds(10), 2.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("expected > 0 ms")));
  EXPECT_THAT([] { check_backoff({milliseconds(100), milliseconds(50), 2.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("max wait 50 ms is below")));
  EXPECT_THAT([] { check_backoff({milliseconds(100), milliseconds(500), 0.5}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("multiplier")));
  EXPECT_THAT(
      [] { check_backoff({milliseconds(100), milliseconds(500), std::numeric_limits<double>::quiet_NaN()}); },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("multiplier")));
  EXPECT_THROW(Backoff(BackoffConfig{milliseconds(0), milliseconds(1), 2.0}), std::invalid_argument);
  EXPECT_NO_THROW(check_backoff(BackoffConfig{}));
}

}  // namespace
}  // namespace plans::socketcan
