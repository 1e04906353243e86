// The reopen backoff the CAN receiver and the serial link share: exponential from `initial`, capped
// at `max`, restartable, saturating instead of overflowing, and validated with messages that name
// the setting, the field and the expected range.
#include "bridges/io/backoff.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace plans::io {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

constexpr std::string_view kCan = "CAN reopen backoff";
constexpr std::string_view kSerial = "serial backoff";

std::vector<long> take(Backoff& b, int n) {
  std::vector<long> out;
  for (int i = 0; i < n; ++i) out.push_back(static_cast<long>(b.next().count()));
  return out;
}

std::vector<long> first_waits(const BackoffConfig& config, int n) {
  Backoff backoff(config, kSerial);
  return take(backoff, n);
}

TEST(Backoff, DoublesFromInitialAndCapsAtMax) {
  // The defaults: 100 ms doubling up to 5 s.
  EXPECT_EQ(first_waits({}, 10),
            (std::vector<long>{100, 200, 400, 800, 1600, 3200, 5000, 5000, 5000, 5000}));
  Backoff b(BackoffConfig{milliseconds(100), milliseconds(5000), 2.0}, kCan);
  EXPECT_EQ(take(b, 9), (std::vector<long>{100, 200, 400, 800, 1600, 3200, 5000, 5000, 5000}));
}

TEST(Backoff, PeekDoesNotAdvanceAndResetStartsOver) {
  Backoff b(BackoffConfig{milliseconds(30), milliseconds(100), 3.0}, kCan);
  EXPECT_EQ(b.peek(), milliseconds(30));
  EXPECT_EQ(b.peek(), milliseconds(30));
  EXPECT_EQ(take(b, 3), (std::vector<long>{30, 90, 100}));
  EXPECT_EQ(b.peek(), milliseconds(100));
  b.reset();
  EXPECT_EQ(take(b, 2), (std::vector<long>{30, 90}));

  // Reset in the middle of the sequence, before it reached max.
  Backoff backoff({milliseconds(10), milliseconds(1000), 3.0}, kSerial);
  EXPECT_EQ(backoff.next(), milliseconds(10));
  EXPECT_EQ(backoff.next(), milliseconds(30));
  EXPECT_EQ(backoff.peek(), milliseconds(90));
  EXPECT_EQ(backoff.peek(), milliseconds(90));
  backoff.reset();
  EXPECT_EQ(backoff.peek(), milliseconds(10));
  EXPECT_EQ(backoff.next(), milliseconds(10));
}

TEST(Backoff, AMultiplierOfOneKeepsTheWaitConstant) {
  Backoff b(BackoffConfig{milliseconds(250), milliseconds(1000), 1.0}, kCan);
  EXPECT_EQ(take(b, 4), (std::vector<long>{250, 250, 250, 250}));
  EXPECT_EQ(first_waits({milliseconds(250), milliseconds(5000), 1.0}, 4),
            (std::vector<long>{250, 250, 250, 250}));
}

TEST(Backoff, EqualInitialAndMaxIsAConstantWait) {
  Backoff b(BackoffConfig{milliseconds(40), milliseconds(40), 2.0}, kCan);
  EXPECT_EQ(take(b, 3), (std::vector<long>{40, 40, 40}));
}

TEST(Backoff, SmallWaitsStillGrowWithAMultiplierJustAboveOne) {
  // 1 ms × 1.1 rounds back to 1 ms; the wait must still grow towards max, and not past it.
  EXPECT_EQ(first_waits({milliseconds(1), milliseconds(4), 1.1}, 6),
            (std::vector<long>{1, 2, 3, 4, 4, 4}));
  // Rounding to the nearest millisecond, not truncation: 15 × 1.1 = 16.5 → 17 (not 16).
  EXPECT_EQ(first_waits({milliseconds(15), milliseconds(100), 1.1}, 3),
            (std::vector<long>{15, 17, 19}));
}

TEST(Backoff, AHugeMultiplierSaturatesAtMax) {
  EXPECT_EQ(first_waits({milliseconds(100), milliseconds(5000), 1e300}, 3),
            (std::vector<long>{100, 5000, 5000}));
  EXPECT_EQ(
      first_waits({milliseconds(100), milliseconds(5000), std::numeric_limits<double>::infinity()},
                  2),
      (std::vector<long>{100, 5000}));
}

TEST(Backoff, LongOutageWithHugeMaxDoesNotOverflow) {
  // A max near the representable limit: the wait must saturate there, never wrap negative.
  const milliseconds huge(std::numeric_limits<milliseconds::rep>::max() / 2);
  Backoff b(BackoffConfig{milliseconds(1), huge, 10.0}, kCan);
  milliseconds last{0};
  for (int i = 0; i < 200; ++i) {
    const milliseconds w = b.next();
    ASSERT_GE(w, last) << "step " << i;
    ASSERT_LE(w, huge) << "step " << i;
    last = w;
  }
  EXPECT_EQ(last, huge);
}

// The message of the std::invalid_argument that check_backoff() throws, or "no error". Any other
// exception escapes and fails the test.
std::string check_error(const BackoffConfig& config, std::string_view what) {
  try {
    check_backoff(config, what);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

// The same for constructing a Backoff.
std::string error_of(const BackoffConfig& config, std::string_view what = kSerial) {
  try {
    Backoff backoff(config, what);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Backoff, BadSettingsNameTheSettingTheFieldAndTheRange) {
  // The whole message: the setting the caller named, then the field, its value and what was
  // expected.
  EXPECT_EQ(check_error({milliseconds(0), milliseconds(10), 2.0}, kCan),
            "CAN reopen backoff: initial wait is 0 ms; expected > 0 ms");
  EXPECT_EQ(
      check_error({milliseconds(100), milliseconds(50), 2.0}, kSerial),
      "serial backoff: max wait 50 ms is below the initial wait 100 ms; expected max >= initial");
  EXPECT_EQ(check_error({milliseconds(100), milliseconds(500), 0.5}, kCan),
            "CAN reopen backoff: multiplier is 0.5; expected a number >= 1");

  EXPECT_THAT(check_error({milliseconds(-5), milliseconds(10), 2.0}, kCan),
              HasSubstr("initial wait is -5 ms; expected > 0 ms"));
  EXPECT_THAT(check_error({milliseconds(100), milliseconds(50), 2.0}, kCan),
              HasSubstr("CAN reopen backoff: max wait 50 ms is below"));
  EXPECT_THAT(check_error({milliseconds(100), milliseconds(500), 0.5}, kSerial),
              HasSubstr("serial backoff: multiplier is 0.5"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(check_error({milliseconds(100), milliseconds(500), nan}, kCan),
              HasSubstr("multiplier is nan"));
  const double minus_infinity = -std::numeric_limits<double>::infinity();
  EXPECT_THAT(check_error({milliseconds(100), milliseconds(500), minus_infinity}, kSerial),
              HasSubstr("multiplier is -inf"));

  // The constructor validates the same way.
  EXPECT_EQ(error_of({milliseconds(0), milliseconds(1), 2.0}, kCan),
            "CAN reopen backoff: initial wait is 0 ms; expected > 0 ms");
  EXPECT_THAT(error_of({milliseconds(-5), milliseconds(10), 2.0}),
              HasSubstr("serial backoff: initial wait is -5 ms"));
  EXPECT_THAT(error_of({milliseconds(100), milliseconds(500), std::nan("")}),
              HasSubstr("serial backoff: multiplier is nan"));

  // Edges that are allowed.
  EXPECT_EQ(check_error(BackoffConfig{}, kCan), "no error");
  EXPECT_EQ(error_of({milliseconds(100), milliseconds(100), 1.0}), "no error");
  EXPECT_EQ(error_of({milliseconds(1), milliseconds(1), std::numeric_limits<double>::infinity()}),
            "no error");
}

}  // namespace
}  // namespace plans::io
