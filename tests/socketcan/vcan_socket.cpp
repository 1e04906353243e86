// CanSocket on real vcan interfaces (run by ctest through tests/uml/run-in-uml): timestamps, the
// kernel filter, the drop counter, rejected frames, and the errors of missing or downed interfaces.
#include "bridges/socketcan/can_socket.hpp"
#include "tests/socketcan/vcan_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

namespace plans::socketcan {
namespace {

using std::chrono::milliseconds;
using testing::RawSender;
using testing::sh;
using testing::show;
using ::testing::HasSubstr;

const ::testing::Environment* const vcan_env = ::testing::AddGlobalTestEnvironment(new testing::VcanEnvironment);

// The next datagram, waiting up to a second for it.
Receipt next(CanSocket& s) {
  if (!s.wait_readable(milliseconds(1000))) return NothingQueued{};
  return s.receive();
}

ReceivedFrame next_frame(CanSocket& s) {
  const Receipt r = next(s);
  if (const auto* f = std::get_if<ReceivedFrame>(&r)) return *f;
  ADD_FAILURE() << "expected a frame, got " << (std::holds_alternative<Rejected>(r) ? "a rejected datagram" : "nothing");
  return {};
}

can::RawFrame raw(std::uint32_t id, std::vector<std::uint8_t> data, bool extended = false, bool rtr = false) {
  can::RawFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) f.data[i] = data[i];
  f.extended = extended;
  f.rtr = rtr;
  return f;
}

std::int64_t ns(RealtimePoint t) { return t.time_since_epoch().count(); }
std::int64_t ns(MonotonicClock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

TEST(VcanSocket, FrameArrivesWithAKernelTimestampCloseToItsReceiveTime) {
  CanSocket rx(SocketConfig{"vcan0", {}, 0});
  EXPECT_EQ(rx.timestamp_source(), TimestampSource::timestamping);
  EXPECT_GT(rx.interface_index(), 0u);
  EXPECT_TRUE(rx.interface_up());
  RawSender tx("vcan0");

  const RealtimePoint real_before = RealtimeClock::now();
  const MonotonicClock::time_point mono_before = MonotonicClock::now();
  tx.send(0x300, {1, 2, 3, 4, 5, 6, 7, 8});
  const ReceivedFrame f = next_frame(rx);
  const MonotonicClock::time_point mono_after = MonotonicClock::now();
  const RealtimePoint real_after = RealtimeClock::now();

  EXPECT_EQ(show(f.frame), show(raw(0x300, {1, 2, 3, 4, 5, 6, 7, 8})));
  EXPECT_EQ(f.drops_total, 0u);
  ASSERT_TRUE(f.kernel_time.has_value());
  EXPECT_GE(*f.kernel_time, real_before);
  EXPECT_LE(*f.kernel_time, real_after);
  EXPECT_GE(f.receive_time, mono_before);
  EXPECT_LE(f.receive_time, mono_after);
  // On one time line (realtime minus the realtime-monotonic offset now), the kernel stamp precedes
  // the user-space receive time by the wake-up latency only.
  const std::int64_t offset_ns = ns(real_after) - ns(mono_after);
  const std::int64_t lag_ns = ns(f.receive_time) - (ns(*f.kernel_time) - offset_ns);
  EXPECT_GT(lag_ns, -2'000'000) << "kernel stamp after the receive time";
  EXPECT_LT(lag_ns, 50'000'000) << "kernel stamp far before the receive time";
}

TEST(VcanSocket, FramesFromCansendArrive) {
  CanSocket rx(SocketConfig{"vcan0", {}, 0});
  ASSERT_EQ(sh("cansend vcan0 301#DEADBEEF"), 0);
  const ReceivedFrame a = next_frame(rx);
  EXPECT_EQ(show(a.frame), show(raw(0x301, {0xDE, 0xAD, 0xBE, 0xEF})));
  EXPECT_TRUE(a.kernel_time.has_value());
  ASSERT_EQ(sh("cansend vcan0 18FEF100#0102"), 0);
  EXPECT_EQ(show(next_frame(rx).frame), show(raw(0x18FEF100, {1, 2}, true)));
  ASSERT_EQ(sh("cansend vcan0 123#R3"), 0);
  EXPECT_EQ(show(next_frame(rx).frame), show(raw(0x123, {0, 0, 0}, false, true)));
}

TEST(VcanSocket, KernelFilterPassesOnlyTheConfiguredIds) {
  CanSocket rx(SocketConfig{"vcan0", {{0x300}, {0x302}, {0x18FEF100, true}}, 0});
  RawSender tx("vcan0");
  for (canid_t id : {0x2FFu, 0x300u, 0x301u, 0x302u, 0x303u, 0x300u | CAN_EFF_FLAG, 0x18FEF100u | CAN_EFF_FLAG,
                     0x302u | CAN_EFF_FLAG, 0x300u | CAN_RTR_FLAG})
    tx.send_len(id, 1, static_cast<std::uint8_t>(id));
  EXPECT_EQ(show(next_frame(rx).frame), show(raw(0x300, {0x00})));
  EXPECT_EQ(show(next_frame(rx).frame), show(raw(0x302, {0x02})));
  EXPECT_EQ(show(next_frame(rx).frame), show(raw(0x18FEF100, {0x00}, true)));
  EXPECT_EQ(show(next_frame(rx).frame), show(raw(0x300, {0}, false, true)));  // a remote frame: length 1, no data
  // The remote frame was sent last and frames on one interface keep their order: nothing else came.
  EXPECT_TRUE(std::holds_alternative<NothingQueued>(rx.receive()));
}

TEST(VcanSocket, AFullReceiveQueueCountsDrops) {
  // The smallest buffer the kernel allows holds a handful of frames.
  CanSocket rx(SocketConfig{"vcan0", {{0x300}}, 1});
  RawSender tx("vcan0");
  constexpr int kFlood = 300;
  for (int i = 0; i < kFlood; ++i)
    tx.send_len(0x300, 2, static_cast<std::uint8_t>(i & 0xFF), static_cast<std::uint8_t>(i >> 8));
  int received = 0;
  int last_index = -1;
  while (true) {
    const Receipt r = rx.receive();
    if (std::holds_alternative<NothingQueued>(r)) break;
    const auto& f = std::get<ReceivedFrame>(r);
    const int index = f.frame.data[0] | (f.frame.data[1] << 8);
    EXPECT_GT(index, last_index) << "frames out of order";
    last_index = index;
    ++received;
  }
  ASSERT_GT(received, 0);
  ASSERT_LT(received, kFlood) << "the queue did not overflow";
  // The queued frames were queued before the overflow; the count arrives with the next frame.
  tx.send_len(0x300, 2, 0xFF, 0xFF);
  const ReceivedFrame after = next_frame(rx);
  EXPECT_EQ(after.frame.data[0], 0xFF);
  EXPECT_EQ(after.drops_total, static_cast<std::uint32_t>(kFlood - received));
  EXPECT_EQ(rx.drops_total(), after.drops_total);
}

TEST(VcanSocket, CanFdAndErrorFramesAreRejectedNotDelivered) {
  CanSocket rx(SocketConfig{"vcan0", {{0x300}}, 0});
  RawSender tx("vcan0");
  tx.send_fd(0x300, 12);
  tx.send_fd(0x300, 8);
  tx.send_len(CAN_ERR_FLAG | CAN_ERR_CRTL, CAN_ERR_DLC);
  tx.send(0x300, {7});
  for (int i = 0; i < 2; ++i) {
    const Receipt r = next(rx);
    ASSERT_TRUE(std::holds_alternative<Rejected>(r)) << "FD frame " << i;
    EXPECT_EQ(std::get<Rejected>(r).reason, RejectReason::fd_frame);
  }
  const Receipt error = next(rx);
  ASSERT_TRUE(std::holds_alternative<Rejected>(error));
  EXPECT_EQ(std::get<Rejected>(error).reason, RejectReason::error_frame);
  EXPECT_EQ(show(next_frame(rx).frame), show(raw(0x300, {7})));
}

TEST(VcanSocket, OpenErrorsNameTheInterfaceAndTheProblem) {
  try {
    const CanSocket s(SocketConfig{"vcan9", {}, 0});
    ADD_FAILURE() << "opened a missing interface";
  } catch (const SocketError& e) {
    EXPECT_EQ(e.code().value(), ENODEV);
    EXPECT_EQ(e.step(), SocketStep::find_interface);
    EXPECT_THAT(e.what(), HasSubstr("CAN interface 'vcan9': no such network interface"));
  }
  try {
    const CanSocket s(SocketConfig{"lo", {}, 0});
    ADD_FAILURE() << "bound a CAN socket to lo";
  } catch (const SocketError& e) {
    EXPECT_EQ(e.code().value(), ENODEV);
    EXPECT_EQ(e.step(), SocketStep::bind);
    EXPECT_THAT(e.what(), HasSubstr("'lo': cannot bind: not a CAN interface"));
  }
  ASSERT_EQ(sh("ip link set vcan1 down"), 0);
  try {
    const CanSocket s(SocketConfig{"vcan1", {}, 0});
    ADD_FAILURE() << "opened a down interface";
  } catch (const SocketError& e) {
    EXPECT_EQ(e.code().value(), ENETDOWN);
    EXPECT_EQ(e.step(), SocketStep::check_up);
    EXPECT_THAT(e.what(), HasSubstr("'vcan1': the interface is down (bring it up: ip link set vcan1 up)"));
  }
  ASSERT_EQ(sh("ip link set vcan1 up"), 0);
  EXPECT_NO_THROW(CanSocket(SocketConfig{"vcan1", {}, 0}));
}

TEST(VcanSocket, ALinkGoingDownIsReportedOnceAndTheSocketWorksWhenItIsBack) {
  CanSocket rx(SocketConfig{"vcan1", {}, 0});
  RawSender tx("vcan1");
  tx.send(0x305, {1});  // queued before the link goes down
  ASSERT_EQ(sh("ip link set vcan1 down"), 0);
  EXPECT_FALSE(rx.interface_up());
  ASSERT_TRUE(rx.wait_readable(milliseconds(1000)));
  try {
    (void)rx.receive();
    ADD_FAILURE() << "no error after the link went down";
  } catch (const SocketError& e) {
    EXPECT_EQ(e.code().value(), ENETDOWN);
    EXPECT_EQ(e.step(), SocketStep::receive);
    EXPECT_THAT(e.what(), HasSubstr("'vcan1': the interface went down"));
  }
  // The error is reported once, ahead of what was queued before it.
  EXPECT_EQ(show(next_frame(rx).frame), show(raw(0x305, {1})));
  EXPECT_TRUE(std::holds_alternative<NothingQueued>(rx.receive()));
  ASSERT_EQ(sh("ip link set vcan1 up"), 0);
  EXPECT_TRUE(rx.interface_up());
  tx.send(0x305, {2});
  EXPECT_EQ(show(next_frame(rx).frame), show(raw(0x305, {2})));
}

TEST(VcanSocket, ADeletedInterfaceIsReportedAsGone) {
  ASSERT_EQ(sh("ip link add dev vcan5 type vcan && ip link set vcan5 up"), 0);
  CanSocket rx(SocketConfig{"vcan5", {}, 0});
  ASSERT_EQ(sh("ip link del vcan5"), 0);
  EXPECT_FALSE(rx.interface_up());
  ASSERT_TRUE(rx.wait_readable(milliseconds(1000)));
  try {
    (void)rx.receive();
    ADD_FAILURE() << "no error after the interface was deleted";
  } catch (const SocketError& e) {
    // Deleting a link takes it down first, then unregisters it; the socket sees the last error.
    EXPECT_TRUE(e.code().value() == ENODEV || e.code().value() == ENETDOWN) << e.what();
    EXPECT_THAT(e.what(), HasSubstr("'vcan5'"));
  }
}

// --- receive_batch(): recvmmsg ---------------------------------------------------------------------

std::vector<ReceivedFrame> frames_of(std::span<const Receipt> batch) {
  std::vector<ReceivedFrame> out;
  for (const Receipt& r : batch) {
    if (const auto* f = std::get_if<ReceivedFrame>(&r)) {
      out.push_back(*f);
    } else {
      ADD_FAILURE() << "expected only frames in the batch";
    }
  }
  return out;
}

TEST(VcanSocket, ABatchReadsWhatIsQueuedInOrderEachFrameWithItsOwnTimes) {
  CanSocket rx(SocketConfig{"vcan0", {}, 0});
  RawSender tx("vcan0");
  constexpr std::size_t kSent = 2 * kReceiveBatchFrames + 22;
  std::vector<can::RawFrame> sent;
  for (std::size_t i = 0; i < kSent; ++i)
    sent.push_back(raw(0x300 + static_cast<std::uint32_t>(i % 6), {static_cast<std::uint8_t>(i), 0, 0, 0, 0, 0, 0,
                                                                    static_cast<std::uint8_t>(i >> 8)}));
  const MonotonicClock::time_point before = MonotonicClock::now();
  tx.send_many(sent);
  ASSERT_TRUE(rx.wait_readable(milliseconds(1000)));

  std::vector<ReceivedFrame> got;
  std::vector<std::size_t> sizes;
  for (;;) {
    const std::span<const Receipt> batch = rx.receive_batch();
    const MonotonicClock::time_point read = MonotonicClock::now();
    if (batch.empty()) break;
    sizes.push_back(batch.size());
    for (const ReceivedFrame& f : frames_of(batch)) {
      EXPECT_LE(f.receive_time, read) << "received after the call that returned it";
      got.push_back(f);
    }
  }
  EXPECT_EQ(sizes, (std::vector<std::size_t>{kReceiveBatchFrames, kReceiveBatchFrames, 22}));
  ASSERT_EQ(got.size(), kSent);
  for (std::size_t i = 0; i < kSent; ++i) {
    EXPECT_EQ(show(got[i].frame), show(sent[i])) << i;
    ASSERT_TRUE(got[i].kernel_time.has_value()) << i;
    EXPECT_EQ(got[i].drops_total, 0u);
    EXPECT_GE(got[i].receive_time, before);
    if (i > 0) {
      EXPECT_GE(got[i].receive_time, got[i - 1].receive_time) << i;
      EXPECT_GE(*got[i].kernel_time, *got[i - 1].kernel_time) << i;
    }
  }
  // Frames read by one call keep the spacing of their kernel stamps: the receive times of the
  // first batch span what its stamps span, not one instant.
  const auto stamps = *got[kReceiveBatchFrames - 1].kernel_time - *got[0].kernel_time;
  const auto times = got[kReceiveBatchFrames - 1].receive_time - got[0].receive_time;
  EXPECT_GT(stamps.count(), 0);
  EXPECT_EQ(times, stamps);
  EXPECT_TRUE(rx.receive_batch().empty());
}

TEST(VcanSocket, ABatchCarriesRejectedDatagramsInPlace) {
  CanSocket rx(SocketConfig{"vcan0", {{0x300}}, 0});
  RawSender tx("vcan0");
  tx.send(0x300, {1});
  tx.send_fd(0x300, 12);
  tx.send(0x300, {2});
  tx.send_len(CAN_ERR_FLAG | CAN_ERR_CRTL, CAN_ERR_DLC);
  tx.send(0x300, {3});
  ASSERT_TRUE(rx.wait_readable(milliseconds(1000)));
  const std::span<const Receipt> b = rx.receive_batch();
  ASSERT_EQ(b.size(), 5u);
  EXPECT_EQ(show(std::get<ReceivedFrame>(b[0]).frame), show(raw(0x300, {1})));
  EXPECT_EQ(std::get<Rejected>(b[1]).reason, RejectReason::fd_frame);
  EXPECT_EQ(show(std::get<ReceivedFrame>(b[2]).frame), show(raw(0x300, {2})));
  EXPECT_EQ(std::get<Rejected>(b[3]).reason, RejectReason::error_frame);
  EXPECT_EQ(show(std::get<ReceivedFrame>(b[4]).frame), show(raw(0x300, {3})));
}

TEST(VcanSocket, ABatchAfterAnOverflowCarriesTheDropCount) {
  CanSocket rx(SocketConfig{"vcan0", {{0x300}}, 1});
  RawSender tx("vcan0");
  constexpr int kFlood = 300;
  std::vector<can::RawFrame> flood;
  for (int i = 0; i < kFlood; ++i)
    flood.push_back(raw(0x300, {static_cast<std::uint8_t>(i & 0xFF), static_cast<std::uint8_t>(i >> 8)}));
  tx.send_many(flood);
  std::size_t received = 0;
  for (std::span<const Receipt> b = rx.receive_batch(); !b.empty(); b = rx.receive_batch()) {
    for (const ReceivedFrame& f : frames_of(b)) EXPECT_EQ(f.drops_total, 0u) << "queued before the overflow";
    received += b.size();
  }
  ASSERT_GT(received, 0u);
  ASSERT_LT(received, static_cast<std::size_t>(kFlood)) << "the queue did not overflow";
  tx.send_len(0x300, 2, 0xFF, 0xFF);
  ASSERT_TRUE(rx.wait_readable(milliseconds(1000)));
  const std::vector<ReceivedFrame> after = frames_of(rx.receive_batch());
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].frame.data[0], 0xFF);
  EXPECT_EQ(after[0].drops_total, static_cast<std::uint32_t>(kFlood - static_cast<int>(received)));
  EXPECT_EQ(rx.drops_total(), after[0].drops_total);
}

TEST(VcanSocket, ABatchReportsALinkGoingDownOnceThenWhatWasQueued) {
  CanSocket rx(SocketConfig{"vcan1", {}, 0});
  RawSender tx("vcan1");
  tx.send_many(std::vector<can::RawFrame>{raw(0x305, {1}), raw(0x305, {2}), raw(0x305, {3})});
  ASSERT_EQ(sh("ip link set vcan1 down"), 0);
  ASSERT_TRUE(rx.wait_readable(milliseconds(1000)));
  try {
    (void)rx.receive_batch();
    ADD_FAILURE() << "no error after the link went down";
  } catch (const SocketError& e) {
    EXPECT_EQ(e.code().value(), ENETDOWN);
    EXPECT_EQ(e.step(), SocketStep::receive);
    EXPECT_THAT(e.what(), HasSubstr("'vcan1': the interface went down"));
  }
  const std::vector<ReceivedFrame> queued = frames_of(rx.receive_batch());
  ASSERT_EQ(queued.size(), 3u);
  for (std::uint8_t i = 0; i < 3; ++i) EXPECT_EQ(show(queued[i].frame), show(raw(0x305, {static_cast<std::uint8_t>(i + 1)})));
  EXPECT_TRUE(rx.receive_batch().empty());
  ASSERT_EQ(sh("ip link set vcan1 up"), 0);
}

}  // namespace
}  // namespace plans::socketcan
