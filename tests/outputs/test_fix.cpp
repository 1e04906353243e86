// outputs/fix: the outputs read the snapshot as /api/v1/position does; GNSS-aided or dead
// reckoning by the age of the last GNSS fix; the epochs an output sends.
#include <gtest/gtest.h>

#include "api/json.hpp"
#include "outputs/fix.hpp"
#include "tests/outputs/snapshot_fixture.hpp"

namespace plans::outputs {
namespace {

using test::navigating;

TEST(OutputFix, EqualsThePositionDocument) {
  for (const double lon : {12.5, -179.9999999, 179.99999999, 180.0, -180.0, 0.0}) {
    const bus::Snapshot s = navigating(69.65, lon, 359.99999);
    const OutputFix f = output_fix(&s);
    const api::Json p = api::position_json(s);
    EXPECT_TRUE(f.valid);
    EXPECT_EQ(f.lat_deg, p["lat_deg"].get<double>()) << lon;
    EXPECT_EQ(f.lon_deg, p["lon_deg"].get<double>()) << lon;
    EXPECT_EQ(f.heading_deg, p["heading_deg"].get<double>()) << lon;
    EXPECT_GE(f.lon_deg, -180.0);
    EXPECT_LT(f.lon_deg, 180.0);
    EXPECT_EQ(f.height_msl_m, 123.4);
    EXPECT_EQ(f.time, s.time);
  }
}

TEST(OutputFix, GnssAidedWithinSixtySecondsOfAGnssFix) {
  bus::Snapshot s = navigating(60, 10);
  s.last_gnss_fix_age_s = 59.9;
  EXPECT_TRUE(output_fix(&s).gnss_aided);
  s.last_gnss_fix_age_s = 60.1;
  EXPECT_FALSE(output_fix(&s).gnss_aided);
  s.last_gnss_fix_age_s.reset();  // a Transit fix alone is not GNSS
  s.last_fix_age_s = 1;
  EXPECT_FALSE(output_fix(&s).gnss_aided);
}

TEST(OutputFix, TrackIsTheCourseWhileMovingAndTheHeadingAtRest) {
  bus::Snapshot s = navigating(60, 10, 90, 10);
  EXPECT_NEAR(output_fix(&s).track_deg, 90, 1e-9);
  s.solution.vn_mps = 0, s.solution.ve_mps = -5;  // reversing west while heading east
  EXPECT_NEAR(output_fix(&s).track_deg, 270, 1e-9);
  s.solution.vn_mps = 0, s.solution.ve_mps = 0.1;
  EXPECT_NEAR(output_fix(&s).track_deg, 90, 1e-9);
  s.solution.speed_mps = -5;
  EXPECT_EQ(output_fix(&s).speed_mps, 5);
}

TEST(OutputFix, InvalidBeforeTheFilterStartsOrWhenNotFinite) {
  EXPECT_FALSE(output_fix(nullptr).valid);
  EXPECT_FALSE(output_fix(nullptr).time);
  bus::Snapshot s = navigating(60, 10);
  s.initialised = false;
  EXPECT_FALSE(output_fix(&s).valid);
  EXPECT_EQ(output_fix(&s).time, s.time);
  s = navigating(60, 10);
  s.solution.position.lat_rad = std::nan("");
  EXPECT_FALSE(output_fix(&s).valid);
}

TEST(EpochClock, OncePerSecondOfTheSolutionsTime) {
  using namespace std::chrono;
  EpochClock c;
  bus::Snapshot s = navigating(60, 10);
  const auto t0 = steady_clock::now();
  EXPECT_TRUE(c.due(&s, t0));
  s.time = *s.time + milliseconds(500);  // 12.845: the same second
  s.bus_time_s += 0.5;
  EXPECT_FALSE(c.due(&s, t0 + milliseconds(500)));
  s.time = *s.time + milliseconds(200);  // 13.045
  s.bus_time_s += 0.2;
  EXPECT_TRUE(c.due(&s, t0 + milliseconds(700)));
  // Paced at 10x: ten seconds of the solution in one wall second, ten epochs.
  int epochs = 0;
  for (int i = 1; i <= 10; ++i) {
    s.time = *s.time + seconds(1);
    s.bus_time_s += 1;
    epochs += c.due(&s, t0 + milliseconds(700 + 100 * i));
  }
  EXPECT_EQ(epochs, 10);
}

TEST(EpochClock, OnceAWallSecondWhileTheFiltersClockStandsStill) {
  using namespace std::chrono;
  EpochClock c;
  const bus::Snapshot s = navigating(60, 10);
  const auto t0 = steady_clock::now();
  EXPECT_TRUE(c.due(&s, t0));
  EXPECT_FALSE(c.due(&s, t0 + milliseconds(990)));
  EXPECT_TRUE(c.due(&s, t0 + milliseconds(1000)));
  EXPECT_FALSE(c.due(&s, t0 + milliseconds(1500)));
  EpochClock none;
  EXPECT_TRUE(none.due(nullptr, t0));
  EXPECT_FALSE(none.due(nullptr, t0 + milliseconds(500)));
  EXPECT_TRUE(none.due(nullptr, t0 + milliseconds(1001)));
}

}  // namespace
}  // namespace plans::outputs
