#include "bus/queue.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace plans::bus {
namespace {

Measurement at(double s, int tag = 0) { return {bus_time(s), Rejected{SensorId::odometer, std::to_string(tag), false}}; }
int tag(const Measurement& m) { return std::stoi(std::get<Rejected>(m.payload).cause); }

TEST(MeasurementQueue, DeliversInArrivalOrderAndCountsOverflow) {
  MeasurementQueue q(3);
  EXPECT_TRUE(q.push(at(1, 1)));
  EXPECT_TRUE(q.push(at(2, 2)));
  EXPECT_TRUE(q.push(at(3, 3)));
  EXPECT_FALSE(q.push(at(4, 4)));  // full: dropped, counted
  EXPECT_EQ(q.overflow(), 1u);
  std::vector<Measurement> out;
  EXPECT_TRUE(q.pop_all(out, std::chrono::milliseconds(0)));
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(tag(out[0]), 1);
  EXPECT_EQ(tag(out[2]), 3);
  q.close();
  EXPECT_FALSE(q.push(at(5)));
  out.clear();
  EXPECT_FALSE(q.pop_all(out, std::chrono::milliseconds(10)));
  EXPECT_THROW(MeasurementQueue(0), std::invalid_argument);
}

TEST(MeasurementQueue, ManyProducersLoseNothingUncounted) {
  MeasurementQueue q(1000);
  constexpr int kPer = 20000;
  std::uint64_t got = 0;
  std::vector<Measurement> out;
  std::jthread consumer([&] {
    while (q.pop_all(out, std::chrono::milliseconds(5))) {
      got += out.size();
      out.clear();
    }
    got += out.size();
  });
  {
    std::vector<std::jthread> producers;
    for (int p = 0; p < 4; ++p) {
      producers.emplace_back([&q, p] {
        for (int i = 0; i < kPer; ++i) q.push(at(i, p));
      });
    }
  }  // joined
  q.close();
  consumer.join();
  EXPECT_EQ(got + q.overflow(), 4u * kPer);
}

TEST(Reorderer, PutsLateArrivalsInOrderWithinTheWindowAndRejectsLater) {
  Reorderer r(std::chrono::milliseconds(500));
  std::vector<Measurement> out;
  r.add(at(10.0, 1));
  r.add(at(10.3, 2));
  r.add(at(10.1, 3));  // 0.2 s late: reordered
  r.release(out);
  EXPECT_TRUE(out.empty());  // nothing is 0.5 s older than the newest yet
  r.add(at(11.0, 4));
  r.release(out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(tag(out[0]), 1);
  EXPECT_EQ(tag(out[1]), 3);
  EXPECT_EQ(tag(out[2]), 2);
  EXPECT_EQ(r.reordered(), 1u);
  r.add(at(10.2, 5));  // older than what was released: too late
  EXPECT_EQ(r.late(), 1u);
  r.flush(out);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(tag(out[3]), 4);
  EXPECT_EQ(r.held(), 0u);
}

TEST(Reorderer, EqualTimesKeepArrivalOrder) {
  Reorderer r(std::chrono::microseconds(0));
  std::vector<Measurement> out;
  for (int i = 0; i < 10; ++i) r.add(at(5.0, i));
  r.release(out);
  ASSERT_EQ(out.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(tag(out[static_cast<std::size_t>(i)]), i);
}

TEST(Snapshot, PublisherHandsReadersTheLatestWithoutCopying) {
  SnapshotPublisher p;
  EXPECT_EQ(p.latest(), nullptr);
  auto s = std::make_shared<Snapshot>();
  s->bus_time_s = 42;
  p.publish(s);
  EXPECT_EQ(p.latest().get(), s.get());
  EXPECT_EQ(name(SensorId::receiver), "receiver");
  EXPECT_EQ(name(Health::degraded), "degraded");
  EXPECT_EQ(sensor_of(GnssPosition{}), SensorId::receiver);
  EXPECT_EQ(sensor_of(BaroSample{}), SensorId::baro);
}

}  // namespace
}  // namespace plans::bus

namespace plans::bus {
namespace {

TEST(Reorderer, ReleasingUpToAClockTimeMakesOlderArrivalsLate) {
  Reorderer r(std::chrono::seconds(1));
  std::vector<Measurement> out;
  r.add(at(10.0, 1));
  r.release_until(bus_time(10.5), out);
  ASSERT_EQ(out.size(), 1u);
  r.add(at(10.4, 2));  // older than the released clock: late
  EXPECT_EQ(r.late(), 1u);
  r.add(at(10.6, 3));
  r.flush(out);
  EXPECT_EQ(out.size(), 2u);
}

}  // namespace
}  // namespace plans::bus
