// The paced replay's clock (on a wall clock the test moves) and its feeder (on the real one).
#include "daemon/core/paced.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <mutex>

#include "bridges/can/codec.hpp"
#include "bridges/nmea/encoder.hpp"
#include "daemon/core/recorder.hpp"

namespace plans::daemon {
namespace {

using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;

const bus::BusTime kFirst = bus::BusTime(std::chrono::microseconds(1733000000LL * 1000000));

struct FakeWall {
  Steady::time_point now = Steady::time_point(100s);
  PacedClock::Wall fn() {
    return [this] { return now; };
  }
};

TEST(PacedClock, RunsAtPaceFromTheFirstLineHeldBackToTheFeedAndStopsAtTheEnd) {
  FakeWall wall;
  PacedClock clock(kFirst, 10.0, 500ms, wall.fn());
  // Before the start and in the first window: first + the window (the filter's horizon at the first line).
  EXPECT_EQ(clock.now(), kFirst + 500ms);
  clock.start();
  clock.pending(kFirst + 60s);
  wall.now += 2s;
  EXPECT_EQ(clock.now(), kFirst + 20s);  // 10x
  EXPECT_EQ(clock.due(kFirst + 30s), Steady::time_point(100s) + 3s);
  // A feeder behind its lines holds the clock at its next line.
  clock.pending(kFirst + 21s);
  wall.now += 1s;
  EXPECT_EQ(clock.now(), kFirst + 21s);
  // Never backwards, even when the next line lies a little before (jitter inside the window).
  clock.pending(kFirst + 20800ms);
  EXPECT_EQ(clock.now(), kFirst + 21s);
  clock.pending(kFirst + 90s);
  EXPECT_EQ(clock.now(), kFirst + 30s);
  // After the last line it runs on to the end and stays there.
  clock.finish(kFirst + 40s);
  wall.now += 10s;
  EXPECT_EQ(clock.now(), kFirst + 40s);
  wall.now += 1h;
  EXPECT_EQ(clock.now(), kFirst + 40s);
}

TEST(PacedClock, AFractionalPaceSlowsTheSessionDown) {
  FakeWall wall;
  PacedClock clock(kFirst, 0.5, 500ms, wall.fn());
  clock.start();
  clock.pending(kFirst + 1h);
  wall.now += 4s;
  EXPECT_EQ(clock.now(), kFirst + 2s);
  EXPECT_EQ(clock.due(kFirst + 3s), Steady::time_point(100s) + 6s);
}

// Odometer and gyro at 4 Hz and ZDA every second, for `seconds`, with one unreadable line.
std::filesystem::path write_session(const std::string& name, int seconds) {
  const auto dir = std::filesystem::temp_directory_path() / ("plans-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  {
    SessionRecorder rec(dir);
    const can::Layout layout;
    std::uint8_t counter = 0;
    for (int i = 1; i <= seconds * 4; ++i) {
      const auto t = kFirst.time_since_epoch() + std::chrono::microseconds(i * 250000LL);
      rec.can(t, can::encode(layout, can::Odometer{static_cast<std::uint32_t>(i * 12),
                                                   static_cast<std::uint16_t>(i * 250), false, false, 0},
                              counter++));
      if (i % 4 == 0) {
        nmea::Zda z;
        z.time_of_day_s = 20 * 3600 + 53 * 60 + 20 + i * 0.25, z.date = nmea::Date{2024, 11, 30};
        rec.nmea(t + 1000us, nmea::encode(z));
      }
    }
  }
  std::ofstream(dir / "can.log", std::ios::app) << "(17330x0000.000000) can0 300#00\n";
  return dir;
}

TEST(PacedFeeder, FeedsEachLineWhenItIsDueInTimeOrderAndCountsWhatItRefused) {
  const auto dir = write_session("paced-feeder", 4);  // 4 s of session: 0.4 s at 10x
  SessionReader reader(dir, can::Layout{}, 500ms);
  const auto first = reader.peek();
  ASSERT_TRUE(first);
  PacedClock clock(*first, 10.0, 500ms);
  std::mutex mutex;
  std::vector<bus::BusTime> times;
  std::vector<Steady::duration> late;  // how long after its due time each came
  PacedFeeder feeder(reader, clock, 500ms, dir.string(), [&](bus::Measurement m) {
    std::lock_guard lock(mutex);
    late.push_back(Steady::now() - clock.due(m.time));
    times.push_back(m.time);
  });
  const auto t0 = Steady::now();
  feeder.start();
  while (!feeder.finished() && Steady::now() - t0 < 5s) std::this_thread::sleep_for(5ms);
  ASSERT_TRUE(feeder.finished());
  const double wall_s = std::chrono::duration<double>(Steady::now() - t0).count();
  EXPECT_GT(wall_s, 0.35);  // (4 − 0.25) s of session / 10
  EXPECT_LT(wall_s, 2.0);
  std::lock_guard lock(mutex);
  EXPECT_EQ(times.size(), 16u + 4u);
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  for (const auto& d : late) EXPECT_GE(d, -1ms) << "never before its time";
  // Finished: the clock runs on at pace to a window past the last line (50 ms at 10x), so
  // everything held is released, and stops there.
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(clock.now(), times.back() + 500ms);
  const auto s = feeder.status();
  EXPECT_TRUE(s.finished);
  EXPECT_EQ(s.pace, 10.0);
  EXPECT_EQ(s.dir, dir.string());
  EXPECT_EQ(s.files.at("can.log").lines, 17u);
  EXPECT_EQ(s.files.at("can.log").refused.at("unreadable candump line"), 1u);
  EXPECT_EQ(s.files.at("nmea.log").lines, 4u);
  EXPECT_NEAR(s.session_s, 3.751, 1e-6);
  const auto r = feeder.result();
  EXPECT_EQ(r.bad_lines.size(), 1u);
  EXPECT_NEAR(r.wall_s, wall_s, 0.1);
  std::filesystem::remove_all(dir);
}

TEST(PacedFeeder, StopsAtOnceInTheMiddleOfASession) {
  const auto dir = write_session("paced-stop", 600);  // 600 s at 1x: far longer than the test
  SessionReader reader(dir, can::Layout{}, 500ms);
  PacedClock clock(*reader.peek(), 1.0, 500ms);
  std::atomic<int> pushed{0};
  PacedFeeder feeder(reader, clock, 500ms, dir.string(), [&](bus::Measurement) { ++pushed; });
  feeder.start();
  std::this_thread::sleep_for(300ms);
  const auto t0 = Steady::now();
  feeder.stop();
  EXPECT_LT(Steady::now() - t0, 100ms);
  EXPECT_FALSE(feeder.finished());
  EXPECT_GE(pushed.load(), 1);  // the first line is due at once
  EXPECT_LT(pushed.load(), 10);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plans::daemon
