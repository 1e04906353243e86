// CanReceiver on real vcan interfaces (run by ctest through tests/uml/run-in-uml): delivery and
// counters, and recovery when the interface goes down, is deleted, or does not exist yet.
#include "bridges/socketcan/can_receiver.hpp"
#include "bridges/can/codec.hpp"
#include "bridges/can/counter.hpp"
#include "tests/socketcan/plans_traffic.hpp"
#include "tests/socketcan/receiver_log.hpp"
#include "tests/socketcan/vcan_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace plans::socketcan {
namespace {

using std::chrono::milliseconds;
using testing::FrameLog;
using testing::RawSender;
using testing::reached;
using testing::sh;
using testing::StatusLog;
using ::testing::AnyOf;
using ::testing::HasSubstr;

const ::testing::Environment* const vcan_env = ::testing::AddGlobalTestEnvironment(new testing::VcanEnvironment);

constexpr milliseconds kWait(3000);  // generous: a UML guest on a loaded machine is slow

ReceiverConfig config_for(const char* interface, std::vector<FilterId> ids = {}, int buffer = 0) {
  ReceiverConfig c;
  c.socket = SocketConfig{interface, std::move(ids), buffer};
  c.backoff = io::BackoffConfig{milliseconds(20), milliseconds(160), 2.0};
  return c;
}

// Polls `done` until it holds or `timeout` passes.
bool eventually(const std::function<bool()>& done, milliseconds timeout = kWait) {
  const auto deadline = MonotonicClock::now() + timeout;
  while (!done()) {
    if (MonotonicClock::now() > deadline) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

std::function<bool(const FrameLog::Entries&)> frames_at_least(std::size_t n) {
  return [n](const FrameLog::Entries& e) { return e.size() >= n; };
}

TEST(VcanReceiver, DeliversFramesInOrderAndCountsWhatItRejects) {
  FrameLog frames;
  StatusLog status;
  CanReceiver r(config_for("vcan0", {{0x300}}), std::ref(frames), std::ref(status));
  r.start();
  ASSERT_TRUE(status.wait(reached(LinkState::up), kWait));
  EXPECT_EQ(r.status().state, LinkState::up);
  EXPECT_EQ(r.status().interface, "vcan0");

  RawSender tx("vcan0");
  for (std::uint8_t i = 0; i < 20; ++i) {
    tx.send(0x300, {i, 0, 0, 0, 0, 0, static_cast<std::uint8_t>(i & 0x0F), 0});
    tx.send(0x301, {i});  // not in the filter: never seen
  }
  tx.send_fd(0x300, 16);
  tx.send_len(CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC);
  ASSERT_EQ(sh("cansend vcan0 300#15"), 0);
  ASSERT_TRUE(frames.wait(frames_at_least(21), kWait));
  ASSERT_TRUE(eventually([&] { return r.stats().rejected() == 2; }));
  r.stop();

  const auto e = frames.entries();
  ASSERT_EQ(e.size(), 21u);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(e[i].value.frame.id, 0x300u);
    EXPECT_EQ(e[i].value.frame.data[0], i);
    EXPECT_EQ(e[i].value.frame.data[6], i & 0x0F);
    EXPECT_TRUE(e[i].value.kernel_time.has_value());
    EXPECT_EQ(e[i].value.drops_total, 0u);
    if (i > 0) {
      EXPECT_GE(e[i].value.receive_time, e[i - 1].value.receive_time);
    }
  }
  EXPECT_EQ(e[20].value.frame.len, 1);
  EXPECT_EQ(e[20].value.frame.data[0], 0x15);

  const ReceiverStats s = r.stats();
  EXPECT_EQ(s.frames, 21u);
  EXPECT_EQ(s.rejected_fd, 1u);
  EXPECT_EQ(s.rejected_error_frame, 1u);
  EXPECT_EQ(s.rejected_malformed, 0u);
  EXPECT_EQ(s.drops, 0u);
  EXPECT_EQ(s.connects, 1u);
  EXPECT_EQ(s.losses, 0u);
  EXPECT_EQ(s.reopens, 0u);
  EXPECT_EQ(r.status().state, LinkState::stopped);
}

TEST(VcanReceiver, LinkDownIsReportedAndTheReceiverResumesWhenItIsUpAgain) {
  FrameLog frames;
  StatusLog status;
  CanReceiver r(config_for("vcan0"), std::ref(frames), std::ref(status));
  r.start();
  ASSERT_TRUE(status.wait(reached(LinkState::up), kWait));
  RawSender tx("vcan0");
  tx.send(0x300, {1});
  ASSERT_TRUE(frames.wait(frames_at_least(1), kWait));

  ASSERT_EQ(sh("ip link set vcan0 down"), 0);
  ASSERT_TRUE(status.wait(reached(LinkState::down), kWait));
  // Retrying against the down link: each attempt says it is down.
  ASSERT_TRUE(status.wait(reached(LinkState::down, 3), kWait));
  const auto downs = status.entries();
  bool first = true;
  for (const auto& d : downs) {
    if (d.value.state != LinkState::down) continue;
    EXPECT_EQ(d.value.error_number, ENETDOWN);
    if (first) {
      EXPECT_THAT(d.value.reason, HasSubstr("CAN interface 'vcan0': the interface went down"));
      EXPECT_EQ(d.value.attempt, 1u);
      EXPECT_EQ(d.value.retry_in, milliseconds(20));
      first = false;
    } else {
      EXPECT_THAT(d.value.reason, HasSubstr("the interface is down (bring it up: ip link set vcan0 up)"));
    }
  }

  const auto up_again_at = MonotonicClock::now();
  ASSERT_EQ(sh("ip link set vcan0 up"), 0);
  ASSERT_TRUE(status.wait(reached(LinkState::up, 2), kWait));
  // Back within the longest backoff (160 ms) plus the time to open.
  EXPECT_LT(status.entries().back().when - up_again_at, milliseconds(1000));
  tx.send(0x300, {2});
  ASSERT_TRUE(frames.wait(frames_at_least(2), kWait));
  EXPECT_EQ(frames.entries()[1].value.frame.data[0], 2);

  const ReceiverStats s = r.stats();
  EXPECT_EQ(s.connects, 2u);
  EXPECT_EQ(s.losses, 1u);
  EXPECT_GE(s.reopens, 3u);
  EXPECT_EQ(r.status().reopens, s.reopens);
  r.stop();
}

TEST(VcanReceiver, ADeletedInterfaceIsAwaitedUntilItIsCreatedAgain) {
  FrameLog frames;
  StatusLog status;
  CanReceiver r(config_for("vcan1"), std::ref(frames), std::ref(status));
  r.start();
  ASSERT_TRUE(status.wait(reached(LinkState::up), kWait));

  ASSERT_EQ(sh("ip link del vcan1"), 0);
  ASSERT_TRUE(status.wait(reached(LinkState::down, 3), kWait));
  // The first report says the socket was lost (down, then gone: either errno, depending on when the
  // receiver looked); once the deletion is complete, each attempt says there is no such interface.
  const auto e = status.entries();
  const auto first = std::find_if(e.begin(), e.end(), [](const auto& x) { return x.value.state == LinkState::down; });
  ASSERT_NE(first, e.end());
  EXPECT_THAT(first->value.error_number, AnyOf(ENODEV, ENETDOWN));
  EXPECT_THAT(first->value.reason, HasSubstr("CAN interface 'vcan1'"));
  const auto last = std::find_if(e.rbegin(), e.rend(), [](const auto& x) { return x.value.state == LinkState::down; });
  EXPECT_EQ(last->value.error_number, ENODEV);
  EXPECT_THAT(last->value.reason, HasSubstr("'vcan1': no such network interface"));

  ASSERT_EQ(sh("ip link add dev vcan1 type vcan && ip link set vcan1 up"), 0);
  ASSERT_TRUE(status.wait(reached(LinkState::up, 2), kWait));
  RawSender tx("vcan1");
  tx.send(0x301, {9});
  ASSERT_TRUE(frames.wait(frames_at_least(1), kWait));
  EXPECT_EQ(frames.entries()[0].value.frame.id, 0x301u);
  EXPECT_EQ(r.stats().losses, 1u);
  r.stop();
}

TEST(VcanReceiver, StartsBeforeItsInterfaceExists) {
  FrameLog frames;
  StatusLog status;
  CanReceiver r(config_for("vcan7"), std::ref(frames), std::ref(status));
  r.start();
  ASSERT_TRUE(status.wait(reached(LinkState::down, 2), kWait));
  const ReceiverStatus first = status.entries().front().value;
  EXPECT_EQ(first.state, LinkState::down);
  EXPECT_EQ(first.error_number, ENODEV);
  EXPECT_THAT(first.reason, HasSubstr("CAN interface 'vcan7': no such network interface"));

  ASSERT_EQ(sh("ip link add dev vcan7 type vcan && ip link set vcan7 up"), 0);
  ASSERT_TRUE(status.wait(reached(LinkState::up), kWait));
  RawSender tx("vcan7");
  tx.send(0x302, {3});
  ASSERT_TRUE(frames.wait(frames_at_least(1), kWait));
  r.stop();
  EXPECT_EQ(r.stats().connects, 1u);
  EXPECT_EQ(r.stats().losses, 0u);
  EXPECT_EQ(sh("ip link del vcan7"), 0);
}

TEST(VcanReceiver, KernelDropsAreCountedAcrossReopenedSockets) {
  // The first frame's callback blocks until released, so the flood behind it overflows the
  // smallest receive buffer the kernel allows.
  std::mutex mutex;
  std::condition_variable cv;
  bool blocked = false, released = false;
  FrameLog frames;
  StatusLog status;
  CanReceiver r(config_for("vcan0", {{0x300}}, 1),
                [&](const ReceivedFrame& f) {
                  std::unique_lock lock(mutex);
                  if (!blocked) {
                    blocked = true;
                    cv.notify_all();
                    cv.wait(lock, [&] { return released; });
                  }
                  lock.unlock();
                  frames(f);
                },
                std::ref(status));
  r.start();
  ASSERT_TRUE(status.wait(reached(LinkState::up), kWait));
  RawSender tx("vcan0");
  tx.send(0x300, {0});
  {
    std::unique_lock lock(mutex);
    ASSERT_TRUE(cv.wait_for(lock, kWait, [&] { return blocked; }));
  }
  constexpr int kFlood = 200;
  for (int i = 1; i <= kFlood; ++i) tx.send(0x300, {static_cast<std::uint8_t>(i)});
  {
    const std::lock_guard lock(mutex);
    released = true;
  }
  cv.notify_all();
  // Let the receiver drain what was queued; then one more frame brings the kernel's count.
  std::size_t settled = 0;
  ASSERT_TRUE(eventually([&] {
    const std::size_t n = frames.size();
    std::this_thread::sleep_for(milliseconds(50));
    settled = frames.size();
    return n > 0 && settled == n;
  }));
  tx.send(0x300, {0xEE});
  ASSERT_TRUE(frames.wait(frames_at_least(settled + 1), kWait));
  const ReceivedFrame last = frames.entries().back().value;
  EXPECT_EQ(last.frame.data[0], 0xEE);
  const std::uint64_t drops = r.stats().drops;
  EXPECT_GT(drops, 0u);
  EXPECT_EQ(last.drops_total, drops);
  EXPECT_EQ(settled + drops, 1u + kFlood) << "every frame sent before the last was received or dropped";

  // A reopened socket's kernel count starts at 0 again; the receiver's does not.
  ASSERT_EQ(sh("ip link set vcan0 down && ip link set vcan0 up"), 0);
  ASSERT_TRUE(status.wait(reached(LinkState::up, 2), kWait));
  tx.send(0x300, {0xEF});
  ASSERT_TRUE(frames.wait(frames_at_least(settled + 2), kWait));
  EXPECT_EQ(frames.entries().back().value.drops_total, drops);
  EXPECT_EQ(r.stats().drops, drops);
  r.stop();
}

TEST(VcanReceiver, StopsPromptlyWhileUpAndCanRunAgain) {
  FrameLog frames;
  StatusLog status;
  CanReceiver r(config_for("vcan0"), std::ref(frames), std::ref(status));
  {
    std::jthread t([&](std::stop_token stop) { r.run(std::move(stop)); });
    ASSERT_TRUE(status.wait(reached(LinkState::up), kWait));
    const auto t0 = MonotonicClock::now();
    t.request_stop();
    t.join();
    EXPECT_LT(MonotonicClock::now() - t0, milliseconds(500));
  }
  EXPECT_EQ(r.status().state, LinkState::stopped);
  r.start();
  ASSERT_TRUE(status.wait(reached(LinkState::up, 2), kWait));
  RawSender tx("vcan0");
  tx.send(0x300, {5});
  ASSERT_TRUE(frames.wait(frames_at_least(1), kWait));
  r.stop();
  EXPECT_EQ(r.stats().connects, 2u);
}

TEST(VcanReceiver, FramesArrivingWhileItWaitsAreReadTogetherWithTheirOwnTimes) {
  FrameLog frames;
  StatusLog status;
  ReceiverConfig c = config_for("vcan0");
  c.coalesce = milliseconds(100);
  CanReceiver r(c, std::ref(frames), std::ref(status));
  r.start();
  ASSERT_TRUE(status.wait(reached(LinkState::up), kWait));
  RawSender tx("vcan0");
  tx.send(0x300, {1});
  ASSERT_TRUE(frames.wait(frames_at_least(1), kWait));
  // Within the wait that follows the first frame's read: read together at its end.
  tx.send(0x300, {2});
  std::this_thread::sleep_for(milliseconds(5));
  tx.send(0x300, {3});
  ASSERT_TRUE(frames.wait(frames_at_least(3), kWait));
  r.stop();
  const auto e = frames.entries();
  ASSERT_EQ(e.size(), 3u);
  // The first frame after a quiet spell is delivered at once...
  EXPECT_LT(e[0].when - e[0].value.receive_time, milliseconds(50));
  // ... the next two when the wait is over, together ...
  EXPECT_GE(e[1].when - e[0].when, milliseconds(90));
  EXPECT_LT(e[2].when - e[1].when, milliseconds(5));
  // ... but with the times the kernel received them, not when they were read.
  EXPECT_LT(e[1].when - e[1].value.receive_time, e[1].when - e[0].when);
  EXPECT_GE(e[2].value.receive_time - e[1].value.receive_time, milliseconds(4));
}

TEST(VcanReceiver, AFloodOfValidTrafficArrivesIntactInOrderAndInStep) {
  // The traffic of bench/can_flood, sent in sendmmsg() bursts of 64 the way it sends them: the
  // receiver reads them in recvmmsg() batches, and every frame must still be there, in order,
  // decodable, with its rolling counter in step and its own receive time.
  testing::PlansTraffic traffic;
  const can::Layout layout;
  std::mutex mutex;
  std::size_t delivered = 0, bad = 0, out_of_step = 0, backwards = 0;
  MonotonicClock::time_point last{};
  can::CounterChecker counters;
  std::condition_variable cv;
  std::vector<FilterId> ids;
  for (std::uint32_t i = 0; i < 6; ++i) ids.push_back({0x300 + i});
  StatusLog status;
  CanReceiver r(config_for("vcan0", ids),
                [&](const ReceivedFrame& f) {
                  const std::lock_guard lock(mutex);
                  const can::DecodeResult d = can::decode(layout, f.frame);
                  if (!d.ok()) {
                    ++bad;
                  } else if (counters.check(f.frame.id, can::counter_of(d.message())).status != can::CounterStatus::ok) {
                    ++out_of_step;
                  }
                  if (f.receive_time < last) ++backwards;
                  last = f.receive_time;
                  ++delivered;
                  cv.notify_all();
                },
                std::ref(status));
  r.start();
  ASSERT_TRUE(status.wait(reached(LinkState::up), kWait));
  RawSender tx("vcan0");
  constexpr std::size_t kBursts = 100, kBurst = 64;
  std::vector<can::RawFrame> burst;
  for (std::size_t b = 0; b < kBursts; ++b) {
    burst.clear();
    for (std::size_t i = 0; i < kBurst; ++i) burst.push_back(traffic.next().frame);
    tx.send_many(burst);
    // Paced by the receiver, so that the socket's queue (a few hundred frames) never overflows.
    std::unique_lock lock(mutex);
    ASSERT_TRUE(cv.wait_for(lock, kWait, [&] { return delivered + r.stats().drops >= (b + 1) * kBurst; }));
  }
  r.stop();
  const ReceiverStats s = r.stats();
  EXPECT_EQ(s.drops, 0u);
  EXPECT_EQ(s.frames, kBursts * kBurst);
  EXPECT_EQ(delivered, kBursts * kBurst);
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(out_of_step, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(s.rejected(), 0u);
}

}  // namespace
}  // namespace plans::socketcan
