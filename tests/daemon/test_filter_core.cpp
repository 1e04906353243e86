#include "daemon/core/filter_core.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace plans::daemon {
namespace {

using geodesy::deg;

struct Drive {
  CoreConfig config;
  std::vector<std::shared_ptr<const bus::Snapshot>> snapshots;
  std::vector<TrackPoint> track;
  FilterCore core;
  std::uint32_t pulses = 0;
  std::uint16_t ms = 0;
  double t = 1000.0;

  static CoreConfig with_start() {
    CoreConfig c;
    c.start = geodesy::Position{65 * deg, -100 * deg, 0};
    return c;
  }
  explicit Drive(CoreConfig c = with_start())
      : config(c), core(c, nullptr, nullptr, [this](auto s) { snapshots.push_back(s); },
                        [this](const TrackPoint& p) { track.push_back(p); }) {}
  void take(bus::Payload p) { core.take({bus::bus_time(t), std::move(p)}); }
  // 10 m/s due north for `seconds`.
  void run(double seconds) {
    for (int i = 0; i < std::lround(seconds * 4); ++i) {
      t += 0.25;
      pulses += 12;  // 12 × 0.2094 m in 0.25 s ≈ 10 m/s
      ms = static_cast<std::uint16_t>(ms + 250);
      take(bus::GyroSample{0.0, nav::GyroMode::gyrocompass, true, false});
      take(bus::OdometerSample{{pulses, ms, false, false}});
    }
  }
};

TEST(FilterCore, StartsAtTheConfiguredPositionAndNavigates) {
  Drive d;
  EXPECT_FALSE(d.core.initialised());
  EXPECT_EQ(d.core.snapshot()->health, bus::Health::fault);
  d.run(60);
  ASSERT_TRUE(d.core.initialised());
  const auto s = d.core.snapshot();
  EXPECT_TRUE(s->initialised);
  // 60 s north at 10.05 m/s: about 600 m from the start.
  EXPECT_NEAR((s->solution.position.lat_rad - 65 * deg) * 6.36e6, 603, 10);
  EXPECT_NEAR(s->solution.speed_mps, 10.05, 0.05);
  EXPECT_EQ(s->gyro_mode, nav::GyroMode::gyrocompass);
  EXPECT_EQ(s->health, bus::Health::ok) << (s->problems.empty() ? "" : s->problems[0]);
  EXPECT_EQ(s->sensors[static_cast<int>(bus::SensorId::odometer)].frames, 240u);
  EXPECT_NEAR(s->sensors[static_cast<int>(bus::SensorId::odometer)].rate_hz, 4.0, 0.11);
  EXPECT_DOUBLE_EQ(*s->sensors[static_cast<int>(bus::SensorId::odometer)].last_age_s, 0.0);
  EXPECT_FALSE(s->sensors[static_cast<int>(bus::SensorId::baro)].last_age_s);
  // Snapshots at most at 10 Hz of bus time (here with every 4 Hz step), track points at 1 Hz.
  EXPECT_EQ(d.snapshots.size(), 240u);
  EXPECT_NEAR(static_cast<double>(d.track.size()), 60, 1);
  EXPECT_FALSE(d.track.back().time);  // no UTC yet
}

TEST(FilterCore, WithoutAStartItWaitsForTheFirstGnssFix) {
  Drive d(CoreConfig{});
  d.run(5);
  EXPECT_FALSE(d.core.initialised());
  EXPECT_EQ(d.core.snapshot()->problems.at(0), "no start position: waiting for a fix");
  d.take(bus::GnssPosition{70 * deg, -90 * deg, 100.0, 1.0, 1.5, std::nullopt});
  EXPECT_TRUE(d.core.initialised());
  d.run(1);
  EXPECT_NEAR(d.core.snapshot()->solution.position.lat_rad / deg, 70.0, 1e-3);
}

TEST(FilterCore, AConfiguredStartPositionStartsTheFilterWithoutAnyOdometerReading) {
  // Live with the CAN bus silent: only the clock moves (FilterThread's advance).
  Drive d;
  d.core.advance(bus::bus_time(d.t));
  ASSERT_TRUE(d.core.initialised());
  const auto s = d.core.snapshot();
  EXPECT_TRUE(s->initialised);
  EXPECT_NEAR(s->solution.position.lat_rad / deg, 65.0, 1e-9);
  for (const auto& p : s->problems) EXPECT_EQ(p.find("waiting"), std::string::npos) << p;
}

TEST(FilterCore, AConfiguredSensorNeverHeardIsAProblemAndEveryReasonIsListed) {
  CoreConfig c;  // no start position
  c.expected = {bus::SensorId::odometer, bus::SensorId::gyro, bus::SensorId::fluxvalve, bus::SensorId::baro};
  Drive d(c);
  d.core.advance(bus::bus_time(d.t));
  // Within their timeouts nobody is blamed yet.
  EXPECT_EQ(d.core.snapshot()->problems, std::vector<std::string>{"no start position: waiting for a fix"});
  d.core.advance(bus::bus_time(d.t + 10));  // past odometer, gyro (1 s) and magnetic (5 s), not baro (120 s)
  auto s = d.core.snapshot();
  EXPECT_EQ(s->health, bus::Health::fault);
  EXPECT_EQ(s->problems, (std::vector<std::string>{"no start position: waiting for a fix", "odometer: never heard",
                                                   "gyro: never heard", "fluxvalve: never heard"}));
  for (const auto& in : s->navigator.sensors) EXPECT_TRUE(in.stale);  // never heard is not fresh
  d.core.advance(bus::bus_time(d.t + 200));
  s = d.core.snapshot();
  EXPECT_EQ(s->problems.back(), "baro: never heard");
  EXPECT_EQ(s->problems.size(), 5u);
}

TEST(FilterCore, UtcFromTheReceiverTimesTheTrackAndPlacesTransitFixes) {
  Drive d;
  d.run(10);
  const bus::UtcTime utc0{std::chrono::seconds(489110400)};  // 1985-07-02T00:00:00Z
  d.take(bus::UtcTick{utc0});
  d.run(600);
  ASSERT_TRUE(d.track.back().time);
  EXPECT_EQ(iso8601(*d.track.back().time).substr(0, 19), "1985-07-02T00:10:00");
  // A Transit-type fix for a closest approach 5 min ago, 100 m east of where the DR was then.
  const auto tca = bus::UtcTime(utc0.time_since_epoch() + std::chrono::seconds(300));
  const auto then = d.track.at(d.track.size() - 301);
  bus::TransitFix f;
  f.closest_approach = tca;
  f.lat_rad = then.lat_deg * deg;
  f.lon_rad = then.lon_deg * deg + 100.0 / (6.39e6 * std::cos(65.03 * deg));
  f.max_elevation_rad = 35 * deg;
  d.take(f);
  const auto s = d.core.snapshot();
  EXPECT_EQ(s->navigator.fusion[static_cast<int>(nav::Fusion::transit)].accepted, 2);
  ASSERT_TRUE(s->last_fix_age_s);
  EXPECT_DOUBLE_EQ(*s->last_fix_age_s, 0.0);
  const nav::LateFixNavigator* n = d.core.navigator();
  ASSERT_NE(n, nullptr);
  if (n != nullptr) {
    EXPECT_EQ(n->replays(), 1);
  }
}

TEST(FilterCore, TheSmoothersRecordGoesToTheStepSinkWithUtcAndAReplayResendsIt) {
  Drive d;
  struct Got {
    nav::SmootherStep step;
    std::optional<bus::UtcTime> utc;
    bus::Health health;
  };
  std::vector<Got> got;
  d.core.set_step_sink([&](const nav::SmootherStep& s, std::optional<bus::UtcTime> utc, bus::Health h) {
    got.push_back({s, utc, h});
  });
  d.run(10);
  const bus::UtcTime utc0{std::chrono::seconds(489110400)};  // 1985-07-02T00:00:00Z
  d.take(bus::UtcTick{utc0});
  d.run(600);
  ASSERT_FALSE(got.empty());
  EXPECT_TRUE(got.front().step.start);
  EXPECT_FALSE(got.front().utc);  // before the receiver gave UTC
  // One interval a second, each ending a second after the last; UTC from the receiver's offset.
  EXPECT_NEAR(static_cast<double>(got.size()), 610, 2);
  for (std::size_t i = 1; i < got.size(); ++i) {
    ASSERT_EQ(got[i].step.sequence, got[i - 1].step.sequence + 1);
    ASSERT_EQ(got[i].step.t_start_s, got[i - 1].step.t_s);
  }
  ASSERT_TRUE(got.back().utc);
  EXPECT_EQ(iso8601(*got.back().utc).substr(0, 19), "1985-07-02T00:09:59");
  EXPECT_EQ(got.back().health, bus::Health::ok);
  // A Transit-type fix 5 min late: the replay sends the intervals since its checkpoint again.
  const auto last_sequence = got.back().step.sequence;
  const auto then = d.track.at(d.track.size() - 301);
  bus::TransitFix f;
  f.closest_approach = bus::UtcTime(utc0.time_since_epoch() + std::chrono::seconds(300));
  f.lat_rad = then.lat_deg * deg;
  f.lon_rad = then.lon_deg * deg + 100.0 / (6.39e6 * std::cos(65.03 * deg));
  f.max_elevation_rad = 35 * deg;
  const auto before = got.size();
  d.take(f);
  ASSERT_GT(got.size(), before + 290);
  EXPECT_LT(got[before].step.sequence, last_sequence - 290);
  std::vector<nav::SmootherStep> steps;
  for (const auto& g : got) steps.push_back(g.step);
  const auto chains = nav::chains(steps);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].size(), static_cast<std::size_t>(last_sequence + 1));
  // Nothing updated the filter but the fix: the record holds its update once, at its closest approach
  // (UTC 00:05:00, bus time 1010 + 300 s), where the replay fused it.
  std::vector<double> updated_at;
  for (const auto& step : chains[0]) {
    if (step.updated) updated_at.push_back(step.t_s);
  }
  ASSERT_EQ(updated_at.size(), 1u);
  EXPECT_NEAR(updated_at[0], 1310.0, 0.5);
  for (std::size_t i = 0; i < before; ++i) EXPECT_FALSE(got[i].step.updated);
}

TEST(FilterCore, RejectionsCountAsErrorsAndASilentOdometerIsAFault) {
  Drive d;
  d.run(10);
  d.take(bus::Rejected{bus::SensorId::gyro, "bad CRC", false});
  d.take(bus::Rejected{bus::SensorId::gyro, "rolling counter skipped 2 frames", true});
  auto s = d.core.snapshot();
  const auto& g = s->sensors[static_cast<int>(bus::SensorId::gyro)];
  EXPECT_EQ(g.errors, 2u);
  EXPECT_EQ(g.frames, 41u);  // the counter jump is not a frame of its own
  // Only baro for 5 s: odometer and gyro go stale.
  for (int i = 0; i < 5; ++i) {
    d.t += 1.0;
    d.take(bus::BaroSample{100000.0, 0.0, false});
  }
  s = d.core.snapshot();
  EXPECT_EQ(s->health, bus::Health::fault);
  EXPECT_NE(std::find(s->problems.begin(), s->problems.end(), "odometer silent"), s->problems.end());
  d.run(2);
  EXPECT_EQ(d.core.snapshot()->health, bus::Health::ok);
}

TEST(FilterCore, ALevelledMagnetometerGivesTheFilterAHeading) {
  Drive d;
  d.run(1);
  // Field pointing forward-down with the vehicle level: magnetic heading 0. The filter has no model
  // here, so the heading is counted as heard only.
  d.take(bus::AttitudeSample{0.0, 0.0, false});
  d.take(bus::MagneticFieldSample{10000.0, 0.0, 50000.0, false});
  const auto s = d.core.snapshot();
  EXPECT_EQ(s->sensors[static_cast<int>(bus::SensorId::mag3)].frames, 1u);
  EXPECT_TRUE(s->navigator.sensors[static_cast<int>(nav::Sensor::magnetic)].last_s);
}

TEST(TrackCsv, IsTheContractsFormat) {
  EXPECT_EQ(track_csv_header(), "time,lat_deg,lon_deg,height_m,heading_deg,speed_mps,sigma_north_m,sigma_east_m");
  TrackPoint p;
  p.time = bus::UtcTime(std::chrono::milliseconds(1733000000250));
  p.lat_deg = 74.7, p.lon_deg = -95.0, p.height_m = 12.34, p.heading_deg = 45.678, p.speed_mps = 9.996;
  p.sigma_north_m = 150.04, p.sigma_east_m = 99.96;
  EXPECT_EQ(track_csv_line(p), "2024-11-30T20:53:20.250Z,74.7000000,-95.0000000,12.3,45.68,10.00,150.0,100.0");
}

}  // namespace
}  // namespace plans::daemon

namespace plans::daemon {
namespace {

// Live, the filter thread advances the core every 50 ms while it waits for input: between odometer
// readings that must change nothing (it once reset the speed window: GNSS velocity was rejected with
// a 2 700 m/s innovation on the vcan rig).
TEST(FilterCore, AdvancingBetweenOdometerReadingsLeavesTheSpeedAlone) {
  Drive d;
  for (int i = 0; i < 240; ++i) {
    d.run(0.25);
    for (int k = 1; k <= 4; ++k) d.core.advance(bus::bus_time(d.t + 0.05 * k));
  }
  const auto s = d.core.snapshot();
  EXPECT_NEAR(s->solution.speed_mps, 10.05, 0.05);
  EXPECT_EQ(s->health, bus::Health::ok);
  // Silent for longer than the odometer's timeout: then advancing notices it.
  d.core.advance(bus::bus_time(d.t + 2.0));
  EXPECT_EQ(d.core.snapshot()->health, bus::Health::fault);
}

}  // namespace
}  // namespace plans::daemon

namespace plans::daemon {
namespace {

struct Recorded {
  std::vector<CoreEvent> events;
  std::vector<std::pair<nav::FixReport, std::optional<bus::UtcTime>>> fixes;
  explicit Recorded(FilterCore& core) {
    core.set_event_sink([this](const CoreEvent& e) { events.push_back(e); });
    core.set_fix_sink([this](const nav::FixReport& f, std::optional<bus::UtcTime> utc) { fixes.emplace_back(f, utc); });
  }
  std::vector<std::string> of(CoreEventKind kind) const {
    std::vector<std::string> out;
    for (const auto& e : events) {
      if (e.kind == kind) out.push_back(e.detail);
    }
    return out;
  }
};

TEST(FilterCoreEvents, ASensorFallingSilentOrFlaggingAFaultIsAnEventAndSoIsItsRecovery) {
  Drive d;
  Recorded r(d.core);
  d.run(10);
  EXPECT_TRUE(r.events.empty());  // sensors never heard (baro, GNSS) are not faults
  for (int i = 0; i < 3; ++i) {   // only baro for 3 s: odometer and gyro fall silent
    d.t += 1.0;
    d.take(bus::BaroSample{100000.0, 0.0, false});
  }
  const auto faults = r.of(CoreEventKind::sensor_fault);
  ASSERT_EQ(faults.size(), 2u);
  EXPECT_EQ(faults[0].substr(0, 15), "odometer silent");
  EXPECT_EQ(faults[1].substr(0, 11), "gyro silent");
  d.run(1);
  EXPECT_EQ(r.of(CoreEventKind::sensor_recovery), (std::vector<std::string>{"gyro heard again", "odometer heard again"}));
  // The baro's own fault flag: one event when it is raised, one when it clears, none in between.
  d.take(bus::BaroSample{100000.0, 0.0, true});
  d.take(bus::BaroSample{100000.0, 0.0, true});
  d.take(bus::BaroSample{100000.0, 0.0, false});
  EXPECT_EQ(r.of(CoreEventKind::sensor_fault).back(), "baro reports a fault");
  EXPECT_EQ(r.of(CoreEventKind::sensor_fault).size(), 3u);
  EXPECT_EQ(r.of(CoreEventKind::sensor_recovery).back(), "baro fault cleared");
  EXPECT_FALSE(r.events.back().time);  // no UTC from the receiver yet
}

TEST(FilterCoreEvents, ModeChangesAndDirectionalGyroResetsAreEvents) {
  CoreConfig c = Drive::with_start();
  c.start = geodesy::Position{79.99 * deg, 20 * deg, 0};  // 10 m/s north: past 80°N in about 2 min
  c.filter.dg_reset_interval_s = 60.0;
  Drive d(c);
  Recorded r(d.core);
  d.run(300);
  const auto modes = r.of(CoreEventKind::mode_change);
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_NE(modes[0].find("gyrocompass -> directional"), std::string::npos) << modes[0];
  EXPECT_NE(modes[0].find("latitude"), std::string::npos) << modes[0];
  const auto resets = r.of(CoreEventKind::dg_reset);
  EXPECT_GE(resets.size(), 2u);
  EXPECT_EQ(resets.at(0).substr(0, 10), "DG reset 1");
}

TEST(FilterCoreEvents, TheFixThatStartsTheFilterIsReportedToo) {
  Drive d(CoreConfig{});
  Recorded r(d.core);
  d.take(bus::UtcTick{bus::UtcTime{std::chrono::seconds(489110400)}});
  d.take(bus::GnssPosition{70 * deg, -90 * deg, 100.0, 1.2, 1.5, std::nullopt});
  ASSERT_TRUE(d.core.initialised());
  ASSERT_EQ(r.fixes.size(), 1u);
  const auto& [fix, utc] = r.fixes[0];
  EXPECT_TRUE(fix.accepted);
  EXPECT_TRUE(std::isnan(fix.innovation_north_m));
  EXPECT_DOUBLE_EQ(fix.sigma_m, 1.2 * 5.0);  // HDOP × 5 m
  EXPECT_DOUBLE_EQ(fix.lat_rad, 70 * deg);
  EXPECT_EQ(utc, bus::UtcTime{std::chrono::seconds(489110400)});
}

TEST(FilterCoreEvents, EveryFixTakenGoesToTheFixSinkWithItsUtc) {
  Drive d;
  Recorded r(d.core);
  d.run(10);
  const bus::UtcTime utc0{std::chrono::seconds(489110400)};
  d.take(bus::UtcTick{utc0});
  const auto s = d.core.snapshot()->solution;
  d.take(bus::GnssPosition{s.position.lat_rad, s.position.lon_rad, std::nullopt, 1.0, 1.0, std::nullopt});
  d.run(1);
  d.take(bus::GnssPosition{s.position.lat_rad + 0.01, s.position.lon_rad + 0.01, std::nullopt, 1.0, 1.0, std::nullopt});
  ASSERT_EQ(r.fixes.size(), 2u);
  EXPECT_TRUE(r.fixes[0].first.accepted);
  EXPECT_EQ(r.fixes[0].second, utc0);
  EXPECT_FALSE(r.fixes[1].first.accepted);  // 64 km north, 27 km east: gated out
  EXPECT_FALSE(r.fixes[1].first.reason.empty());
  EXPECT_EQ(*r.fixes[1].second - utc0, std::chrono::seconds(1));
}

}  // namespace
}  // namespace plans::daemon
