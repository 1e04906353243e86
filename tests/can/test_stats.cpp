#include "bridges/can/stats.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <span>

namespace plans::can {
namespace {

// Decode + counter check + counting, the way the CAN bridge does it, over a scripted stream.
TEST(CanStats, CountsEveryCausePerMessage) {
  const Layout layout;
  CanStats stats;
  CounterChecker counters;
  const auto feed = [&](const RawFrame& f) {
    const DecodeResult r = decode(layout, f);
    stats.record(r);
    if (r.ok()) stats.record(kind_of(r.message()), counters.check(f.id, counter_of(r.message())));
  };

  Gyro gyro;
  gyro.heading_deg = 10.0;
  feed(encode(layout, gyro, 0));
  feed(encode(layout, gyro, 1));
  feed(encode(layout, gyro, 1));  // repeated
  feed(encode(layout, gyro, 4));  // skipped
  RawFrame bad = encode(layout, gyro, 5);
  bad.data[0] ^= 0x40;
  feed(bad);  // bad CRC
  bad = encode(layout, gyro, 5);
  bad.len = 4;
  feed(bad);  // bad length
  RawFrame value = encode(layout, gyro, 5);
  value.data = {0xA0, 0x8C, 0, 0, 0, 0, 5, 0};  // heading 36000 (360.00°)
  value.data[7] = frame_crc(value.id, std::span<const std::uint8_t, 7>(value.data.data(), 7));
  feed(value);  // bad value

  feed(encode(layout, Baro{100000.0, 1.0, false, 0}, 0));
  RawFrame foreign = encode(layout, Baro{}, 0);
  foreign.id = 0x123;
  feed(foreign);
  foreign.id = 0x300;
  foreign.extended = true;
  feed(foreign);

  const MessageStats& g = stats[MessageKind::gyro];
  EXPECT_EQ(g.frames, 7U);
  EXPECT_EQ(g.bad_crc, 1U);
  EXPECT_EQ(g.bad_length, 1U);
  EXPECT_EQ(g.bad_value, 1U);
  EXPECT_EQ(g.counter_repeat, 1U);
  EXPECT_EQ(g.counter_skip, 1U);
  EXPECT_EQ(g.rejected(), 3U);
  EXPECT_EQ(g.accepted(), 4U);
  EXPECT_EQ(g.errors(), 5U);

  const MessageStats& b = stats[MessageKind::baro];
  EXPECT_EQ(b, (MessageStats{1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(b.errors(), 0U);
  EXPECT_EQ(stats[MessageKind::odometer], MessageStats{});
  EXPECT_EQ(stats.unknown_id, 2U);
}

TEST(CanStats, CounterOkAddsNothing) {
  CanStats stats;
  stats.record(MessageKind::mag3, CounterCheck{CounterStatus::ok, 0});
  EXPECT_EQ(stats, CanStats{});
  stats.record(MessageKind::mag3, CounterCheck{CounterStatus::skipped, 3});
  EXPECT_EQ(stats[MessageKind::mag3].counter_skip, 1U);
  EXPECT_EQ(stats[MessageKind::mag3].frames, 0U);  // frames are counted by record(DecodeResult)
}

}  // namespace
}  // namespace plans::can
