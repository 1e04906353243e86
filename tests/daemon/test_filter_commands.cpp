// The operator's commands into the filter (daemon/core/filter_commands.cpp): manual fixes gated and
// placed at their time, the start position, the gyro and odometer modes, the DG reset, their events.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "daemon/core/filter_core.hpp"

namespace plans::daemon {
namespace {

using geodesy::deg;
constexpr double kNorthM = 6.36e6;  // metres per radian of latitude near 65°N (roughly)

struct Drive {
  std::vector<std::pair<nav::FixReport, std::optional<bus::UtcTime>>> fixes;
  std::vector<CoreEvent> events;
  std::vector<TrackPoint> track;
  FilterCore core;
  std::uint32_t pulses = 0;
  std::uint16_t ms = 0;
  double t = 1000.0;
  nav::GyroMode unit = nav::GyroMode::gyrocompass;
  double gyro_rad = 0.0;

  static CoreConfig at(double lat_deg, double lon_deg) {
    CoreConfig c;
    c.start = geodesy::Position{lat_deg * deg, lon_deg * deg, 0};
    return c;
  }
  explicit Drive(CoreConfig c = at(65, -100))
      : core(c, nullptr, nullptr, {}, [this](const TrackPoint& p) { track.push_back(p); }) {
    core.set_fix_sink([this](const nav::FixReport& f, std::optional<bus::UtcTime> u) { fixes.emplace_back(f, u); });
    core.set_event_sink([this](const CoreEvent& e) { events.push_back(e); });
  }
  void take(bus::Payload p) { core.take({bus::bus_time(t), std::move(p)}); }
  // 10 m/s along the gyro's heading for `seconds` (the gyro reads gyro_rad in mode `unit`).
  void run(double seconds) {
    for (int i = 0; i < std::lround(seconds * 4); ++i) {
      t += 0.25;
      pulses += 12;  // 12 × 0.2094 m in 0.25 s ≈ 10 m/s
      ms = static_cast<std::uint16_t>(ms + 250);
      take(bus::GyroSample{gyro_rad, unit, true, false});
      take(bus::OdometerSample{{pulses, ms, false, false}});
    }
  }
  const nav::LateFixNavigator& nav() const {
    if (core.navigator() == nullptr) throw std::logic_error("the filter has not started");
    return *core.navigator();
  }
  nav::Solution now() const { return nav().solution(); }
  long count(CoreEventKind kind) const {
    return std::count_if(events.begin(), events.end(), [&](const CoreEvent& e) { return e.kind == kind; });
  }
};

ManualFix fix_at(double lat_rad, double lon_rad, double sigma_m, std::optional<bus::UtcTime> time = {}) {
  ManualFix f;
  f.lat_rad = lat_rad, f.lon_rad = lon_rad, f.sigma_m = sigma_m, f.time = time;
  return f;
}

TEST(FilterCommands, AManualFixNearTheEstimateIsAcceptedAndOneFarFromItRejectedByTheGate) {
  Drive d;
  d.run(60);
  const auto s = d.now();
  // 30 m north of the estimate, 1σ 20 m: inside the 5σ gate, and it pulls the estimate north.
  const auto near = d.core.manual_fix(fix_at(s.position.lat_rad + 30.0 / kNorthM, s.position.lon_rad, 20.0));
  EXPECT_FALSE(near.started);
  EXPECT_TRUE(near.report.accepted) << near.report.reason;
  EXPECT_EQ(near.report.type, nav::Fusion::manual);
  EXPECT_NEAR(near.report.innovation_north_m, 30.0, 2.0);
  EXPECT_NEAR(near.report.innovation_east_m, 0.0, 1.0);
  EXPECT_LT(near.report.test_ratio, 1.0);
  EXPECT_GT(d.now().position.lat_rad, s.position.lat_rad + 5.0 / kNorthM);
  ASSERT_EQ(d.fixes.size(), 1u);  // to the fix sink (storage, the stream) as well
  EXPECT_EQ(d.fixes.back().first.type, nav::Fusion::manual);
  EXPECT_EQ(d.core.snapshot()->navigator.fusion[static_cast<int>(nav::Fusion::manual)].accepted, 2);

  // 5 km north and east with 1σ 10 m: far outside the gate, the estimate unchanged.
  const auto before = d.now();
  const auto far = d.core.manual_fix(fix_at(before.position.lat_rad + 5000.0 / kNorthM,
                                            before.position.lon_rad + 5000.0 / (kNorthM * std::cos(65 * deg)), 10.0));
  EXPECT_FALSE(far.report.accepted);
  EXPECT_GT(far.report.test_ratio, 1.0);
  EXPECT_NE(far.report.reason.find("gate"), std::string::npos) << far.report.reason;
  EXPECT_DOUBLE_EQ(d.now().position.lon_rad, before.position.lon_rad);
  EXPECT_DOUBLE_EQ(d.now().position.lat_rad, before.position.lat_rad);
  EXPECT_EQ(d.fixes.size(), 2u);
  EXPECT_FALSE(d.fixes.back().first.accepted);
}

TEST(FilterCommands, AManualFixStartsTheFilterBeforeAnyOtherFix) {
  Drive d{CoreConfig{}};
  d.run(5);
  ASSERT_FALSE(d.core.initialised());
  const auto out = d.core.manual_fix(fix_at(70 * deg, -90 * deg, 15.0));
  EXPECT_TRUE(out.started);
  EXPECT_TRUE(out.report.accepted);
  EXPECT_TRUE(std::isnan(out.report.innovation_north_m));  // compared with nothing
  ASSERT_TRUE(d.core.initialised());
  EXPECT_NEAR(d.now().position.lat_rad / deg, 70.0, 1e-9);
  EXPECT_NEAR(d.now().sigma_north_m, 100.0, 1e-6);  // at least the navigator's initial σ
  ASSERT_EQ(d.fixes.size(), 1u);
  EXPECT_EQ(d.fixes[0].first.type, nav::Fusion::manual);
  d.run(10);
  EXPECT_NEAR((d.now().position.lat_rad - 70 * deg) * kNorthM, 100.0, 10.0);  // navigating from there
}

TEST(FilterCommands, AManualFixOfThePastIsComparedWithTheEstimateOfThatTime) {
  Drive d;
  d.run(10);
  const bus::UtcTime utc0{std::chrono::seconds(489110400)};  // 1985-07-02T00:00:00Z, at bus t
  const double t0 = d.t;
  d.take(bus::UtcTick{utc0});
  d.run(120);
  // Where the track was 60 s ago (600 m south of now), given as the fix of that time: accepted with a
  // small innovation. The same point said to be now is 600 m south: its north component is rejected
  // (the east one, which agrees, is used, as for any position fix).
  const TrackPoint then = d.track.at(d.track.size() - 61);
  ASSERT_TRUE(then.time);
  const auto past = d.core.manual_fix(fix_at(then.lat_deg * deg, then.lon_deg * deg, 10.0, then.time));
  EXPECT_TRUE(past.report.accepted) << past.report.reason;
  EXPECT_LT(std::abs(past.report.innovation_north_m), 5.0);
  EXPECT_EQ(*past.time, *then.time);
  EXPECT_EQ(d.nav().replays(), 1);
  const auto now = d.core.manual_fix(fix_at(then.lat_deg * deg, then.lon_deg * deg, 10.0));
  EXPECT_EQ(now.report.reason, "north component outside the gate");
  EXPECT_NEAR(now.report.innovation_north_m, -600.0, 20.0);

  // The future (beyond a round's tolerance) and a time before the filter started are refused, naming why.
  const auto utc_now = bus::UtcTime(utc0.time_since_epoch() + std::chrono::microseconds(std::llround((d.t - t0) * 1e6)));
  try {
    d.core.manual_fix(fix_at(then.lat_deg * deg, then.lon_deg * deg, 10.0, utc_now + std::chrono::seconds(10)));
    FAIL() << "a fix 10 s in the future was taken";
  } catch (const CommandRefused& e) {
    EXPECT_EQ(e.why, CommandRefused::Why::invalid);
    EXPECT_NE(std::string(e.what()).find("time: 1985-07-02T00:02:10.000Z is in the future"), std::string::npos) << e.what();
  }
  const auto fixes = d.fixes.size();
  try {
    d.core.manual_fix(fix_at(then.lat_deg * deg, then.lon_deg * deg, 10.0, utc0 - std::chrono::seconds(600)));
    FAIL() << "a fix from before the start was taken";
  } catch (const CommandRefused& e) {
    EXPECT_EQ(e.why, CommandRefused::Why::invalid);
    EXPECT_NE(std::string(e.what()).find("older than the filter can go back to"), std::string::npos) << e.what();
  }
  EXPECT_EQ(d.fixes.size(), fixes);  // a refused fix is no fix
  // Within a round of now is now.
  EXPECT_TRUE(d.core.manual_fix(fix_at(d.now().position.lat_rad, d.now().position.lon_rad, 10.0,
                                       utc_now + std::chrono::seconds(1)))
                  .report.accepted);
}

TEST(FilterCommands, AManualFixWithATimeNeedsUtc) {
  Drive d;
  d.run(5);
  EXPECT_THROW(d.core.manual_fix(fix_at(65 * deg, -100 * deg, 10.0, bus::UtcTime{std::chrono::seconds(489110400)})),
               CommandRefused);
}

TEST(FilterCommands, AStartPositionStartsTheFilterAtOnceAndIsRefusedOnceItNavigates) {
  Drive d{CoreConfig{}};
  d.core.advance(bus::bus_time(d.t));
  ASSERT_FALSE(d.core.initialised());
  const auto out = d.core.start({60 * deg, 10 * deg, 50.0}, std::nullopt);
  EXPECT_TRUE(out.started);
  ASSERT_TRUE(d.core.initialised());
  EXPECT_NEAR(d.now().position.lat_rad / deg, 60.0, 1e-12);
  EXPECT_NEAR(d.now().position.height_m, 50.0, 1e-9);
  ASSERT_EQ(d.count(CoreEventKind::start_position), 1);
  EXPECT_EQ(d.events.back().detail.rfind("operator: start at 60.000000, 10.000000, 50 m", 0), 0u) << d.events.back().detail;
  try {
    d.core.start({61 * deg, 10 * deg, 0.0}, std::nullopt);
    FAIL() << "a second start was taken";
  } catch (const CommandRefused& e) {
    EXPECT_EQ(e.why, CommandRefused::Why::conflict);
    EXPECT_NE(std::string(e.what()).find("/api/v1/fix"), std::string::npos);
  }
  EXPECT_NEAR(d.now().position.lat_rad / deg, 60.0, 1e-12);
}

TEST(FilterCommands, AStartBeforeTheFirstTimeWaitsForIt) {
  Drive d{CoreConfig{}};
  EXPECT_FALSE(d.core.start({60 * deg, 10 * deg, 0.0}, std::nullopt).started);
  EXPECT_FALSE(d.core.initialised());
  d.run(1);
  ASSERT_TRUE(d.core.initialised());
  EXPECT_NEAR(d.now().position.lat_rad / deg, 60.0, 1e-4);
}

TEST(FilterCommands, AStartHeadingSetsTheDirectionalGyrosHeadingAndIsNotAppliedToAGyrocompass) {
  Drive dg{CoreConfig{}};
  dg.unit = nav::GyroMode::directional;
  dg.gyro_rad = 30 * deg;  // the DG's own reference, not north
  dg.run(2);
  const auto out = dg.core.start({60 * deg, 10 * deg, 0.0}, 90 * deg);
  EXPECT_TRUE(out.heading_applied) << out.note;
  EXPECT_NEAR(dg.now().heading_rad / deg, 90.0, 1e-9);
  dg.run(10);  // the gyro still reads 30°: due east at 10 m/s
  EXPECT_NEAR(dg.now().heading_rad / deg, 90.0, 0.1);
  EXPECT_NEAR((dg.now().position.lat_rad - 60 * deg) * kNorthM, 0.0, 2.0);

  Drive gc{CoreConfig{}};
  gc.run(2);
  const auto refused = gc.core.start({60 * deg, 10 * deg, 0.0}, 90 * deg);
  EXPECT_TRUE(refused.started);
  EXPECT_FALSE(refused.heading_applied);
  EXPECT_NE(refused.note.find("gyrocompass gives the heading"), std::string::npos) << refused.note;
  EXPECT_NEAR(gc.now().heading_rad / deg, 0.0, 1e-9);
}

TEST(FilterCommands, TheOperatorsGyroModeIsKeptAgainstTheUnitsAndADgResetNeedsDirectional) {
  Drive d;
  d.run(10);
  EXPECT_THROW(d.core.dg_reset(), CommandRefused);  // gyrocompass
  auto m = d.core.set_gyro_mode(nav::GyroMode::directional);
  EXPECT_EQ(m.mode, nav::GyroMode::directional);
  EXPECT_EQ(m.operator_mode, nav::GyroMode::directional);
  ASSERT_EQ(d.count(CoreEventKind::mode_change), 1);  // said once, by the command
  EXPECT_EQ(d.events.back().detail, "operator: gyro mode directional (filter gyrocompass -> directional)");
  d.run(10);  // the unit keeps saying gyrocompass
  EXPECT_EQ(d.core.snapshot()->gyro_mode, nav::GyroMode::directional);
  EXPECT_EQ(d.count(CoreEventKind::mode_change), 1);

  m = d.core.dg_reset();
  EXPECT_EQ(m.dg_resets, 1);
  ASSERT_EQ(d.count(CoreEventKind::dg_reset), 1);
  EXPECT_EQ(d.events.back().detail.rfind("operator: DG reset 1: heading adjustment now", 0), 0u);
  d.run(1);
  EXPECT_EQ(d.count(CoreEventKind::dg_reset), 1);  // not said again by the filter's watch

  m = d.core.set_gyro_mode(std::nullopt);  // the unit's mode again
  EXPECT_EQ(m.mode, nav::GyroMode::gyrocompass);
  EXPECT_FALSE(m.operator_mode);
  EXPECT_EQ(d.count(CoreEventKind::mode_change), 2);
  try {
    d.core.dg_reset();
    FAIL();
  } catch (const CommandRefused& e) {
    EXPECT_EQ(e.why, CommandRefused::Why::conflict);
    EXPECT_NE(std::string(e.what()).find("needs directional mode"), std::string::npos);
  }
}

TEST(FilterCommands, AboveTheFallbackLatitudeTheFilterRunsDirectionalWhateverTheOperatorSays) {
  Drive d{Drive::at(85, 20)};
  d.run(2);
  EXPECT_EQ(d.core.mode_state().mode, nav::GyroMode::directional);
  const auto m = d.core.set_gyro_mode(nav::GyroMode::gyrocompass);
  EXPECT_EQ(m.mode, nav::GyroMode::directional);
  EXPECT_TRUE(m.dg_fallback);
  EXPECT_EQ(m.operator_mode, nav::GyroMode::gyrocompass);
  EXPECT_NE(m.note.find("above 80 deg latitude"), std::string::npos) << m.note;
  EXPECT_NE(d.events.back().detail.find("filter stays directional"), std::string::npos) << d.events.back().detail;
}

TEST(FilterCommands, OdometerInvalidModeStopsTheOdometersMotionAndIsAnEvent) {
  Drive d;
  d.run(10);
  const auto m = d.core.set_odometer_invalid(true);
  EXPECT_TRUE(m.odometer_invalid);
  ASSERT_EQ(d.count(CoreEventKind::odometer_invalid), 1);
  EXPECT_EQ(d.events.back().detail, "operator: odometer-invalid mode on");
  const double lat = d.now().position.lat_rad;
  const double variance = std::pow(d.now().sigma_north_m, 2);
  d.run(60);
  EXPECT_NEAR((d.now().position.lat_rad - lat) * kNorthM, 0.0, 1e-6);  // the pulses move nothing
  EXPECT_GT(std::pow(d.now().sigma_north_m, 2), variance + 50.0);     // the position walks, 1 m²/s
  const auto problems = d.core.snapshot()->problems;
  EXPECT_NE(std::find(problems.begin(), problems.end(), "odometer-invalid mode"), problems.end());
  EXPECT_FALSE(d.core.set_odometer_invalid(false).odometer_invalid);
  d.run(10);
  EXPECT_NEAR((d.now().position.lat_rad - lat) * kNorthM, 100.0, 10.0);
}

TEST(FilterCommands, ModesGivenBeforeTheStartAreAppliedAtIt) {
  Drive d{CoreConfig{}};
  d.run(1);
  auto m = d.core.set_odometer_invalid(true);
  m = d.core.set_gyro_mode(nav::GyroMode::directional);
  EXPECT_FALSE(m.started);
  EXPECT_THROW(d.core.dg_reset(), CommandRefused);
  d.core.manual_fix(fix_at(60 * deg, 10 * deg, 20.0));
  m = d.core.mode_state();
  EXPECT_TRUE(m.started);
  EXPECT_TRUE(m.odometer_invalid);
  EXPECT_EQ(m.mode, nav::GyroMode::directional);
}

}  // namespace
}  // namespace plans::daemon
