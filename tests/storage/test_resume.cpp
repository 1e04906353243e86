#include "storage/resume.hpp"

#include <gtest/gtest.h>

#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

using namespace std::chrono_literals;
using test::utc_s;

constexpr auto kMaxAge = std::chrono::microseconds(3600s);

TEST(Resume, AYoungSnapshotOfThisVehicleAndConfigurationIsResumedWithItsGap) {
  const SnapshotRow s = test::snapshot_row(utc_s(1000), 0.5);
  const ResumeDecision d = decide(s, utc_s(1000 + 754.25), kMaxAge, "BV206-7", "0123456789abcdef");
  ASSERT_TRUE(d.resume);
  EXPECT_EQ(d.why, ColdStartReason::none);
  ASSERT_TRUE(d.state);
  EXPECT_EQ(d.state->x, s.state.x);
  EXPECT_EQ(d.state->P, s.state.P);
  EXPECT_EQ(d.gap, std::chrono::microseconds(754250000));
  EXPECT_DOUBLE_EQ(d.gap_s, 754.25);
  EXPECT_NE(d.message.find("12 min 34 s ago"), std::string::npos) << d.message;
  // Exactly max_age old is still resumed.
  EXPECT_TRUE(decide(s, utc_s(1000 + 3600), kMaxAge, "BV206-7", "0123456789abcdef").resume);
}

TEST(Resume, ColdStartsSayWhy) {
  const SnapshotRow s = test::snapshot_row(utc_s(1000));
  const std::string v = "BV206-7", c = "0123456789abcdef";

  const ResumeDecision none = decide(std::nullopt, utc_s(0), kMaxAge, v, c);
  EXPECT_FALSE(none.resume);
  EXPECT_FALSE(none.state);
  EXPECT_EQ(none.why, ColdStartReason::no_snapshot);
  EXPECT_EQ(none.message, "cold start: no saved state in the database");

  const ResumeDecision old = decide(s, utc_s(1000 + 3600.000001), kMaxAge, v, c);
  EXPECT_FALSE(old.resume);
  EXPECT_EQ(old.why, ColdStartReason::too_old);
  EXPECT_NE(old.message.find("1 h 0 min old, older than 1 h 0 min"), std::string::npos) << old.message;
  EXPECT_NE(old.message.find("2026-01-01T00:16:40"), std::string::npos) << old.message;

  const ResumeDecision days = decide(s, utc_s(1000 + 3 * 86400 + 7200), kMaxAge, v, c);
  EXPECT_NE(days.message.find("3 d 2 h old"), std::string::npos) << days.message;

  const ResumeDecision other = decide(s, utc_s(1001), kMaxAge, "BV206-8", c);
  EXPECT_EQ(other.why, ColdStartReason::another_vehicle);
  EXPECT_NE(other.message.find("from vehicle 'BV206-7', this is 'BV206-8'"), std::string::npos) << other.message;

  const ResumeDecision config = decide(s, utc_s(1001), kMaxAge, v, "fedcba9876543210");
  EXPECT_EQ(config.why, ColdStartReason::another_configuration);
  EXPECT_NE(config.message.find("0123456789abcdef, this is fedcba9876543210"), std::string::npos);

  const ResumeDecision future = decide(s, utc_s(940), kMaxAge, v, c);
  EXPECT_EQ(future.why, ColdStartReason::from_the_future);
  EXPECT_NE(future.message.find("1 min 0 s ahead of the clock"), std::string::npos) << future.message;

  // Another vehicle is reported before the age: the more basic mismatch first.
  EXPECT_EQ(decide(s, utc_s(1e6), kMaxAge, "X", c).why, ColdStartReason::another_vehicle);
  EXPECT_EQ(name(ColdStartReason::too_old), "too_old");
}

TEST(ConfigFingerprint, StableHexOfTheTextThatChangesWithIt) {
  EXPECT_EQ(config_fingerprint(""), "cbf29ce484222325");  // FNV-1a 64 of nothing: the offset basis
  EXPECT_EQ(config_fingerprint("a"), "af63dc4c8601ec8c");  // published FNV-1a test vector
  EXPECT_NE(config_fingerprint("gyro=directional"), config_fingerprint("gyro=gyrocompass"));
  EXPECT_EQ(config_fingerprint("x").size(), 16u);
}

TEST(DescribeDuration, Units) {
  EXPECT_EQ(describe_duration(std::chrono::milliseconds(1500)), "1.5 s");
  EXPECT_EQ(describe_duration(std::chrono::seconds(61)), "1 min 1 s");
  EXPECT_EQ(describe_duration(std::chrono::seconds(7260)), "2 h 1 min");
  EXPECT_EQ(describe_duration(-std::chrono::microseconds(std::chrono::seconds(5))), "-5.0 s");
}

}  // namespace
}  // namespace plans::storage
