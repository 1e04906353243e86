#include "daemon/core/filter_thread.hpp"

#include <gtest/gtest.h>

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
