// The reopen backoff: exponential from `initial`, capped at `max`, restartable, validated.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bridges/serial/backoff.hpp"

namespace plans::serial {
namespace {

using std::chrono::milliseconds;

std::vector<long> first_waits(const BackoffConfig& config, int n) {
  Backoff backoff(config);
  std::vector<long> waits;
  for (int i = 0; i < n; ++i) waits.push_back(static_cast<long>(backoff.next().count()));
  return waits;
}

TEST(Backoff, DoublesFrom100MsUpTo5S) {
  EXPECT_EQ(first_waits({}, 10),
            (std::vector<long>{100, 200, 400, 800, 1600, 3200, 5000, 5000, 5000, 5000}));
}

TEST(Backoff, ResetStartsOverAndPeekDoesNotAdvance) {
  Backoff backoff({milliseconds(10), milliseconds(1000), 3.0});
  EXPECT_EQ(backoff.next(), milliseconds(10));
  EXPECT_EQ(backoff.next(), milliseconds(30));
  EXPECT_EQ(backoff.peek(), milliseconds(90));
  EXPECT_EQ(backoff.peek(), milliseconds(90));
  backoff.reset();
  EXPECT_EQ(backoff.peek(), milliseconds(10));
  EXPECT_EQ(backoff.next(), milliseconds(10));
}

TEST(Backoff, AMultiplierOfOneKeepsTheWaitConstant) {
  EXPECT_EQ(first_waits({milliseconds(250), milliseconds(5000), 1.0}, 4),
            (std::vector<long>{250, 250, 250, 250}));
}

TEST(Backoff, SmallWaitsStillGrowWithAMultiplierJustAboveOne) {
  // 1 ms × 1.1 rounds back to 1 ms; the wait must still grow towards max.
  const std::vector<long> waits = first_waits({milliseconds(1), milliseconds(4), 1.1}, 6);
  EXPECT_EQ(waits, (std::vector<long>{1, 2, 3, 4, 4, 4}));
}

TEST(Backoff, AHugeMultiplierSaturatesAtMax) {
  EXPECT_EQ(first_waits({milliseconds(100), milliseconds(5000), 1e300}, 3),
            (std::vector<long>{100, 5000, 5000}));
  EXPECT_EQ(
      first_waits({milliseconds(100), milliseconds(5000), std::numeric_limits<double>::infinity()},
                  2),
      (std::vector<long>{100, 5000}));
}

std::string error_of(const BackoffConfig& config) {
  try {
    Backoff backoff(config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Backoff, BadSettingsNameTheFieldAndTheRange) {
  EXPECT_NE(
      error_of({milliseconds(0), milliseconds(10), 2.0}).find("initial must be > 0 ms, got 0"),
      std::string::npos);
  EXPECT_NE(error_of({milliseconds(-5), milliseconds(10), 2.0}).find("got -5 ms"),
            std::string::npos);
  EXPECT_NE(error_of({milliseconds(100), milliseconds(50), 2.0})
                .find("max (50 ms) must be >= initial (100 ms)"),
            std::string::npos);
  EXPECT_NE(error_of({milliseconds(100), milliseconds(500), 0.5}).find("multiplier must be >= 1"),
            std::string::npos);
  EXPECT_NE(error_of({milliseconds(100), milliseconds(500), std::nan("")}).find("multiplier"),
            std::string::npos);
  EXPECT_EQ(error_of({milliseconds(100), milliseconds(100), 1.0}), "no error");
}

}  // namespace
}  // namespace plans::serial
