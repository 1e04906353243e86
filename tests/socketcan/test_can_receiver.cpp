// CanReceiver without a CAN-capable kernel: configuration checks, and the retry loop on an
// interface it cannot open (no CAN support here, or no such interface). Frames, link down/up and
// interface deletion on real vcan interfaces: vcan_receiver.cpp.
#include "bridges/socketcan/can_receiver.hpp"
#include "tests/socketcan/receiver_log.hpp"

#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace plans::socketcan {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

using testing::count_state;
using testing::reached;
using testing::StatusLog;

// The errno opening a CAN socket on a missing interface gives on this kernel, and the text that
// must explain it.
std::pair<int, std::string> expected_open_failure() {
  const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (probe < 0) {
    const int e = errno;
    return {e, e == EAFNOSUPPORT ? "this kernel has no CAN support" : "cannot create"};
  }
  ::close(probe);
  return {ENODEV, "no such network interface"};
}

ReceiverConfig config_for(const char* interface, milliseconds initial, milliseconds max) {
  ReceiverConfig c;
  c.socket.interface = interface;
  c.backoff = io::BackoffConfig{initial, max, 2.0};
  return c;
}

void ignore_frame(const ReceivedFrame&) {}

TEST(CanReceiver, RejectsBadConfigAtConstruction) {
  EXPECT_THAT([] { CanReceiver r(config_for("much_too_long_name0", milliseconds(10), milliseconds(20)), ignore_frame); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("at most 15")));
  EXPECT_THAT([] { CanReceiver r(config_for("vcan0", milliseconds(0), milliseconds(20)), ignore_frame); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("initial wait is 0 ms")));
  EXPECT_THAT([] { CanReceiver r(config_for("vcan0", milliseconds(10), milliseconds(20)), FrameHandler{}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("frame callback is required")));
}

TEST(CanReceiver, CoalescingWaitMustBeInRange) {
  ReceiverConfig c = config_for("vcan0", milliseconds(10), milliseconds(20));
  EXPECT_EQ(c.coalesce, milliseconds(2));  // the default
  for (const auto ok : {milliseconds(0), milliseconds(2), kMaxCoalesce}) {
    c.coalesce = ok;
    EXPECT_NO_THROW(check_receiver_config(c)) << ok.count();
  }
  c.coalesce = kMaxCoalesce + milliseconds(1);
  EXPECT_THAT([&] { check_receiver_config(c); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("coalescing wait is 101 ms; expected 0 (off) to 100 ms")));
  c.coalesce = milliseconds(-1);
  EXPECT_THAT([&] { CanReceiver r(c, ignore_frame); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("coalescing wait is -1 ms")));
}

TEST(CanReceiver, StateNames) {
  EXPECT_EQ(to_string(LinkState::stopped), "stopped");
  EXPECT_EQ(to_string(LinkState::up), "up");
  EXPECT_EQ(to_string(LinkState::down), "down");
  EXPECT_EQ(to_string(LinkState::reopening), "reopening");
}

TEST(CanReceiver, RetriesWithExponentialBackoffAndReportsWhy) {
  const auto [errno_expected, text_expected] = expected_open_failure();
  StatusLog log;
  std::vector<ReceivedFrame> frames;
  CanReceiver r(config_for("plansnone0", milliseconds(20), milliseconds(80)),
                [&](const ReceivedFrame& f) { frames.push_back(f); }, std::ref(log));
  EXPECT_EQ(r.status().state, LinkState::stopped);
  r.start();
  ASSERT_TRUE(log.wait(reached(LinkState::down, 5), milliseconds(5000)));
  r.stop();
  const auto e = log.entries();

  // down 1 (20 ms), reopening 1, down 2 (40 ms), reopening 2, down 3 (80 ms), ... then stopped.
  const std::vector<long> waits{20, 40, 80, 80, 80};
  ASSERT_GE(e.size(), 2 * waits.size());
  for (std::size_t k = 0; k < waits.size(); ++k) {
    const ReceiverStatus& down = e[2 * k].value;
    SCOPED_TRACE("attempt " + std::to_string(k + 1));
    ASSERT_EQ(down.state, LinkState::down);
    EXPECT_EQ(down.interface, "plansnone0");
    EXPECT_EQ(down.attempt, k + 1);
    EXPECT_EQ(down.retry_in, milliseconds(waits[k]));
    EXPECT_EQ(down.error_number, errno_expected);
    EXPECT_THAT(down.reason, HasSubstr("CAN interface 'plansnone0'"));
    EXPECT_THAT(down.reason, HasSubstr(text_expected));
    if (2 * k + 1 < e.size() - 1) {
      const ReceiverStatus& reopening = e[2 * k + 1].value;
      EXPECT_EQ(reopening.state, LinkState::reopening);
      EXPECT_EQ(reopening.attempt, k + 1);
      EXPECT_EQ(reopening.reopens, k + 1);
      // The reopen waited at least the announced time after the down report.
      EXPECT_GE(e[2 * k + 1].when - e[2 * k].when, milliseconds(waits[k]) - milliseconds(1));
    }
  }
  EXPECT_EQ(e.back().value.state, LinkState::stopped);
  EXPECT_EQ(r.status().state, LinkState::stopped);

  const ReceiverStats s = r.stats();
  EXPECT_EQ(s.connects, 0u);
  EXPECT_EQ(s.losses, 0u);
  EXPECT_EQ(s.frames, 0u);
  EXPECT_EQ(s.reopens, count_state(e, LinkState::reopening));
  EXPECT_TRUE(frames.empty());
}

TEST(CanReceiver, StopInterruptsALongBackoffAtOnce) {
  StatusLog log;
  CanReceiver r(config_for("plansnone0", milliseconds(60000), milliseconds(60000)), ignore_frame,
                std::ref(log));
  r.start();
  ASSERT_TRUE(log.wait(reached(LinkState::down), milliseconds(5000)));
  const auto t0 = MonotonicClock::now();
  r.stop();
  EXPECT_LT(MonotonicClock::now() - t0, milliseconds(500));
  EXPECT_EQ(r.status().state, LinkState::stopped);
  EXPECT_EQ(r.stats().reopens, 0u);
}

TEST(CanReceiver, RunsOnACallersJthreadAndRefusesASecondRun) {
  StatusLog log;
  CanReceiver r(config_for("plansnone0", milliseconds(10), milliseconds(10)), ignore_frame, std::ref(log));
  {
    std::jthread t([&](std::stop_token stop) { r.run(std::move(stop)); });
    ASSERT_TRUE(log.wait(reached(LinkState::down, 2), milliseconds(5000)));
    EXPECT_THROW(r.run(std::stop_token{}), std::logic_error);
  }  // ~jthread requests the stop and joins
  EXPECT_EQ(r.status().state, LinkState::stopped);
  // A receiver can run again after a stop; a wake-up left from the last stop must not end it early.
  const std::size_t before = count_state(log.entries(), LinkState::down);
  r.start();
  ASSERT_TRUE(log.wait(reached(LinkState::down, before + 3), milliseconds(5000)));
  r.stop();
}

}  // namespace
}  // namespace plans::socketcan
