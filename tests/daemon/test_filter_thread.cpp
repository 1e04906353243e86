#include "daemon/core/filter_thread.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <sstream>
#include <thread>

#include "daemon/core/log.hpp"

namespace plans::daemon {
namespace {

using geodesy::deg;

CoreConfig started() {
  CoreConfig c;
  c.start = geodesy::Position{65 * deg, -100 * deg, 0};
  return c;
}

TEST(FilterThread, ProducersOnOtherThreadsFeedTheFilterAndReadersSeeSnapshots) {
  bus::SnapshotPublisher pub;
  FilterThread ft(started(), nullptr, nullptr, 4096, std::chrono::milliseconds(20), pub);
  ft.start();
  // An odometer/gyro pair every 2.5 ms of real time, stamped with the bus clock, from two threads.
  std::jthread gyro([&] {
    for (int i = 0; i < 200; ++i) {
      ft.queue().push({bus_now(), bus::GyroSample{0.0, nav::GyroMode::gyrocompass, true, false}});
      std::this_thread::sleep_for(std::chrono::microseconds(2500));
    }
  });
  std::jthread odometer([&] {
    for (int i = 1; i <= 200; ++i) {
      ft.queue().push({bus_now(), bus::OdometerSample{{static_cast<std::uint32_t>(i), static_cast<std::uint16_t>(i * 3), false, false}}});
      std::this_thread::sleep_for(std::chrono::microseconds(2500));
    }
  });
  int seen = 0;
  while (gyro.joinable() && seen < 1000000) {
    if (auto s = pub.latest()) seen += s->initialised ? 1 : 0;
    if (seen > 0) break;
    std::this_thread::yield();
  }
  gyro.join();
  odometer.join();
  ft.stop();
  const auto s = ft.final_snapshot();
  ASSERT_TRUE(s);
  EXPECT_EQ(pub.latest(), s);
  EXPECT_TRUE(s->initialised);
  EXPECT_EQ(s->sensors[static_cast<int>(bus::SensorId::gyro)].frames + s->bus.late, 200u);
  EXPECT_EQ(s->bus.overflow, 0u);
  EXPECT_GT(seen, 0);
}

TEST(FilterThread, AFullQueueCountsItsDrops) {
  bus::SnapshotPublisher pub;
  FilterThread ft(started(), nullptr, nullptr, 8, std::chrono::milliseconds(0), pub);
  // Not started: nothing drains the queue.
  for (int i = 0; i < 20; ++i) ft.queue().push({bus_now(), bus::BaroSample{1e5, 0, false}});
  EXPECT_EQ(ft.queue().overflow(), 12u);
  ft.start();
  ft.stop();
  EXPECT_EQ(ft.final_snapshot()->bus.overflow, 12u);
  EXPECT_EQ(ft.final_snapshot()->health, bus::Health::fault);  // no odometer: cannot navigate
}

// A paced replay's clock: the filter releases and advances on it, not on the steady clock, and the
// UTC before the receiver's is the one given (here: none, so times stay null).
TEST(FilterThread, AnInjectedClockDrivesTheReorderWindowAndTheAdvance) {
  bus::SnapshotPublisher pub;
  FilterThread ft(started(), nullptr, nullptr, 64, std::chrono::milliseconds(500), pub);
  const bus::BusTime t0(std::chrono::seconds(1733000000));
  std::atomic<std::int64_t> now_us{(t0 + std::chrono::milliseconds(500)).time_since_epoch().count()};
  ft.set_clock([&] { return bus::BusTime(std::chrono::microseconds(now_us.load())); }, std::nullopt);
  EXPECT_EQ(ft.now(), t0 + std::chrono::milliseconds(500));
  ft.start();
  ft.queue().push({t0 + std::chrono::seconds(1), bus::OdometerSample{{1, 3, false, false}}});
  // Within the window on the injected clock: held, however long it waits in real time.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  auto s = pub.latest();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->sensors[static_cast<int>(bus::SensorId::odometer)].frames, 0u);
  EXPECT_DOUBLE_EQ(s->bus_time_s, bus::seconds(t0));  // advanced to the horizon: clock − window
  now_us = (t0 + std::chrono::seconds(3)).time_since_epoch().count();
  for (int i = 0; i < 100 && pub.latest()->sensors[static_cast<int>(bus::SensorId::odometer)].frames == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  s = pub.latest();
  EXPECT_EQ(s->sensors[static_cast<int>(bus::SensorId::odometer)].frames, 1u);
  EXPECT_NEAR(s->bus_time_s, bus::seconds(t0) + 2.5, 1e-9);
  EXPECT_FALSE(s->time) << "no UTC fallback was given";
  ft.stop();
}

// A clock that stands still (a held replay): what the daemon sees from outside (here the replay's
// end) still reaches the published snapshot, its solution as it was.
TEST(FilterThread, WhileTheClockStandsStillTheDaemonsViewIsStillPublished) {
  bus::SnapshotPublisher pub;
  FilterThread ft(started(), nullptr, nullptr, 64, std::chrono::milliseconds(0), pub);
  const bus::BusTime t0(std::chrono::seconds(1733000000));
  ft.set_clock([&] { return t0 + std::chrono::seconds(2); }, std::nullopt);
  ft.start();
  ft.queue().push({t0 + std::chrono::seconds(1), bus::OdometerSample{{1, 3, false, false}}});
  for (int i = 0; i < 200 && (!pub.latest() || pub.latest()->sensors[static_cast<int>(bus::SensorId::odometer)].frames == 0); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto before = pub.latest();
  ASSERT_TRUE(before);
  ASSERT_FALSE(before->replay);
  bus::External e;
  e.storage = "ok";
  e.replay = bus::ReplayStatus{};
  e.replay->finished = true;
  ft.set_external(e);
  for (int i = 0; i < 200 && !pub.latest()->replay; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto after = pub.latest();
  ASSERT_TRUE(after->replay);
  EXPECT_TRUE(after->replay->finished);
  EXPECT_EQ(after->storage, "ok");
  EXPECT_DOUBLE_EQ(after->bus_time_s, before->bus_time_s);
  EXPECT_EQ(after->solution.position.lat_rad, before->solution.position.lat_rad);
  EXPECT_EQ(after->solution.position.lon_rad, before->solution.position.lon_rad);
  ft.stop();
}

TEST(Logger, PrefixesTheSyslogPriorityAndFiltersByLevel) {
  std::ostringstream out;
  Logger log(out, Level::info);
  log.info("started");
  log.debug("noise");
  log.err("broken");
  EXPECT_EQ(out.str(), "<6>started\n<3>broken\n");
  EXPECT_EQ(parse_level("warning"), Level::warning);
  EXPECT_FALSE(parse_level("verbose"));
  EXPECT_EQ(name(Level::notice), "notice");
}

}  // namespace
}  // namespace plans::daemon
