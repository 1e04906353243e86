// Record a session with the daemon's own recorder, replay it through ingest, reorder and filter.
#include "daemon/core/replay.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bridges/can/codec.hpp"
#include "bridges/nmea/encoder.hpp"
#include "daemon/core/recorder.hpp"

namespace plans::daemon {
namespace {

using geodesy::deg;

std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("plans-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

// Ten minutes heading east at 10 m/s from 65N 100W: odometer and gyro at 4 Hz, ZDA every second,
// GGA+RMC every 30 s; one frame with a broken CRC and one unreadable line.
void write_session(const std::filesystem::path& dir) {
  SessionRecorder rec(dir);
  const can::Layout layout;
  const std::int64_t t0 = 1733000000LL * 1000000;  // 2024-11-30T20:53:20Z
  std::uint8_t odo_counter = 0, gyro_counter = 0;
  std::uint32_t pulses = 0;
  for (int i = 1; i <= 600 * 4; ++i) {
    const std::int64_t t = t0 + i * 250000LL;
    pulses += 12;
    can::Gyro g;
    g.heading_deg = 90.0;
    g.mode = can::GyroMode::gyrocompass;
    g.settled = true;
    rec.can(std::chrono::microseconds(t), can::encode(layout, g, gyro_counter++));
    auto odo = can::encode(layout, can::Odometer{pulses, static_cast<std::uint16_t>(i * 250), false, false, 0}, odo_counter++);
    if (i == 100) odo.data[7] ^= 0xFF;  // corrupted on the wire
    rec.can(std::chrono::microseconds(t), odo);
    if (i % 4 == 0) {
      const double tod = 20 * 3600 + 53 * 60 + 20 + i * 0.25;
      nmea::Zda z;
      z.time_of_day_s = tod, z.date = nmea::Date{2024, 11, 30};
      rec.nmea(std::chrono::microseconds(t + 1000), nmea::encode(z));
      if (i % 120 == 0) {
        nmea::Gga gga;
        gga.time_of_day_s = tod, gga.lat_deg = 65.0;
        gga.lon_deg = -100.0 + 10.05 * i * 0.25 / (6.39e6 * std::cos(65 * deg)) / deg;
        gga.fix_quality = 1, gga.satellites = 8, gga.hdop = 1.0, gga.alt_msl_m = 300.0, gga.geoid_sep_m = 0.0;
        rec.nmea(std::chrono::microseconds(t + 2000), nmea::encode(gga));
      }
    }
  }
  std::ofstream(dir / "nmea.log", std::ios::app) << "# a comment line is skipped\n(garbage) $GPZDA\n";
}

std::string replay_to_csv(const std::filesystem::path& dir, ReplayResult* result = nullptr) {
  std::ostringstream csv;
  ReplayOptions o;
  o.dir = dir;
  o.on_track = [&](const TrackPoint& p) { csv << track_csv_line(p) << "\n"; };
  auto r = replay(o);
  if (result) *result = std::move(r);
  return csv.str();
}

TEST(Replay, ARecordedSessionNavigatesAndIsDeterministic) {
  const auto dir = temp_dir("replay");
  write_session(dir);
  ReplayResult r;
  const std::string a = replay_to_csv(dir, &r);
  EXPECT_EQ(r.can_lines, 4800u);
  EXPECT_EQ(r.nmea_lines, 621u);
  ASSERT_EQ(r.bad_lines.size(), 1u);
  EXPECT_NE(r.bad_lines[0].find("nmea.log:622"), std::string::npos) << r.bad_lines[0];
  EXPECT_EQ(r.can_stats[can::MessageKind::odometer].bad_crc, 1u);
  ASSERT_TRUE(r.final_snapshot);
  const auto& s = *r.final_snapshot;
  EXPECT_TRUE(s.initialised);  // started at the first GGA
  EXPECT_EQ(s.sensors[static_cast<int>(bus::SensorId::odometer)].errors, 2u);  // the CRC and the counter jump after it
  EXPECT_NEAR(s.solution.heading_rad / deg, 90.0, 0.5);
  EXPECT_NEAR(s.solution.position.lat_rad / deg, 65.0, 0.001);
  EXPECT_EQ(s.navigator.fusion[static_cast<int>(nav::Fusion::gnss_position)].accepted, 2 * 19);  // north and east of 19 fixes
  EXPECT_NEAR(r.session_s, 599.752, 1e-6);
  // Track points once a second from the first fix (30 s in), timed by the receiver's UTC.
  EXPECT_NEAR(std::count(a.begin(), a.end(), '\n'), 570, 2);
  EXPECT_EQ(a.substr(0, 17), "2024-11-30T20:53:");
  // Byte-identical a second time.
  EXPECT_EQ(replay_to_csv(dir), a);
  std::filesystem::remove_all(dir);
}

TEST(Replay, RefusedLinesAreCountedByFileAndReasonNamedAndLeaveTheSessionTimeAlone) {
  const auto dir = temp_dir("replay-refused");
  write_session(dir);
  {
    std::ofstream can(dir / "can.log", std::ios::app);
    for (int i = 0; i < 7; ++i) can << "(1733000x00.000000) can0 300#00\n";  // seven unreadable timestamps
    std::ofstream(dir / "nmea.log", std::ios::app) << "(0000000001.000000) $GPZDA,old*00\n";
  }
  ReplayResult r;
  replay_to_csv(dir, &r);
  const auto& can = r.findings.at("can.log");
  EXPECT_EQ(can.refused_total(), 7u);
  EXPECT_EQ(can.refused.at("unreadable candump line"), 7u);
  const auto& nmea = r.findings.at("nmea.log");
  EXPECT_EQ(nmea.refused.at("no (seconds.microseconds) prefix"), 1u);  // the session's own "(garbage)" line
  EXPECT_EQ(nmea.refused.at("timestamp goes back"), 1u);
  // The first five of each file are named with their line numbers, the rest only counted.
  const auto named_can = std::count_if(r.bad_lines.begin(), r.bad_lines.end(),
                                       [](const std::string& l) { return l.starts_with("can.log:"); });
  EXPECT_EQ(named_can, static_cast<long>(kNamedLines));
  EXPECT_NE(std::find_if(r.bad_lines.begin(), r.bad_lines.end(),
                         [](const std::string& l) { return l.starts_with("nmea.log:623: timestamp goes back: 1970-01-01"); }),
            r.bad_lines.end());
  // The decoder's rejection (the corrupted CRC) is reported apart: traffic, not a bad recording.
  EXPECT_EQ(r.findings.at("can.log").rejected_total(), 1u);
  ASSERT_EQ(r.rejected_lines.size(), 1u);
  EXPECT_TRUE(r.rejected_lines[0].starts_with("can.log:")) << r.rejected_lines[0];
  EXPECT_NEAR(r.session_s, 599.752, 1e-6);  // from the accepted lines only
  // Every timestamped line read is counted in its file's findings too (refused ones included).
  EXPECT_EQ(can.lines, r.can_lines);
  EXPECT_EQ(nmea.lines, r.nmea_lines);
  EXPECT_EQ(can.lines, 2u * 600 * 4 + 7);
  std::filesystem::remove_all(dir);
}

TEST(Replay, NoLogsIsAnErrorNamingThePaths) {
  ReplayOptions o;
  o.dir = temp_dir("empty");
  std::filesystem::create_directories(o.dir);
  try {
    replay(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("can.log"), std::string::npos);
  }
  std::filesystem::remove_all(o.dir);
}

TEST(NmeaLog, LinesRoundTrip) {
  const auto line = format_nmea_log_line(std::chrono::microseconds(1733000000250000), "$GPZDA,1*00");
  EXPECT_EQ(line, "(1733000000.250000) $GPZDA,1*00");
  const auto p = parse_nmea_log_line(line);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->time.time_since_epoch().count(), 1733000000250000);
  EXPECT_EQ(p->sentence, "$GPZDA,1*00");
  EXPECT_FALSE(parse_nmea_log_line("(1733000000.25) $GP"));
  EXPECT_FALSE(parse_nmea_log_line("1733000000.250000 $GP"));
  EXPECT_FALSE(parse_nmea_log_line("(1733000000.250000)   "));
}

TEST(Recorder, ReopenAfterTheFileWasMovedAwayStartsANewOne) {
  const auto dir = temp_dir("reopen");
  SessionRecorder rec(dir);
  rec.nmea(std::chrono::microseconds(1000000), "$A");
  std::filesystem::rename(dir / "nmea.log", dir / "nmea.log.1");
  rec.reopen();
  rec.nmea(std::chrono::microseconds(2000000), "$B");
  std::ifstream a(dir / "nmea.log.1"), b(dir / "nmea.log");
  std::string la, lb;
  std::getline(a, la);
  std::getline(b, lb);
  EXPECT_EQ(la, "(0000000001.000000) $A");
  EXPECT_EQ(lb, "(0000000002.000000) $B");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plans::daemon
