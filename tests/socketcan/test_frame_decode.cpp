#include "bridges/socketcan/frame_decode.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/errqueue.h>
#include <linux/time_types.h>
#include <sys/socket.h>
#include <sys/time.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstring>
#include <vector>

namespace plans::socketcan {
namespace {

using std::chrono::nanoseconds;
using std::chrono::seconds;

// A control buffer laid out the way recvmsg() fills one: each message CMSG_SPACE-aligned,
// msg_controllen = the bytes used.
class Control {
 public:
  Control() { msg_.msg_control = buf_.data(); }

  template <typename T>
  Control& add(int level, int type, const T& value, std::size_t declared_len = sizeof(T)) {
    cmsghdr h{};
    h.cmsg_level = level;
    h.cmsg_type = type;
    h.cmsg_len = CMSG_LEN(declared_len);
    std::memcpy(buf_.data() + used_, &h, sizeof h);
    std::memcpy(buf_.data() + used_ + CMSG_LEN(0), &value, sizeof value);
    used_ += CMSG_SPACE(sizeof value);
    msg_.msg_controllen = used_;
    return *this;
  }
  const msghdr& msg() const { return msg_; }

 private:
  alignas(cmsghdr) std::array<unsigned char, kControlBufferBytes> buf_{};
  std::size_t used_ = 0;
  msghdr msg_{};
};

RealtimePoint at(long long sec, long long nsec) { return RealtimePoint(seconds(sec) + nanoseconds(nsec)); }

TEST(ParseAncillary, SoftwareStampOfScmTimestamping) {
  scm_timestamping ts{};
  ts.ts[0] = {1733000000, 250000123};
  ts.ts[2] = {5, 6};  // a hardware stamp on another clock: not the one we want
  Control c;
  c.add(SOL_SOCKET, SO_TIMESTAMPING_OLD, ts);
  const Ancillary a = parse_ancillary(c.msg());
  ASSERT_TRUE(a.kernel_time.has_value());
  EXPECT_EQ(*a.kernel_time, at(1733000000, 250000123));
  EXPECT_FALSE(a.drops_total.has_value());
}

TEST(ParseAncillary, ZeroSoftwareStampMeansNone) {
  scm_timestamping ts{};
  ts.ts[2] = {1733000000, 1};  // only a hardware stamp
  Control c;
  c.add(SOL_SOCKET, SO_TIMESTAMPING_OLD, ts);
  EXPECT_FALSE(parse_ancillary(c.msg()).kernel_time.has_value());
}

TEST(ParseAncillary, SixtyFourBitTimestampingVariant) {
  __kernel_timespec ts[3]{};
  ts[0] = {1733000001, 999999999};
  Control c;
  c.add(SOL_SOCKET, SO_TIMESTAMPING_NEW, ts);
  EXPECT_EQ(parse_ancillary(c.msg()).kernel_time, at(1733000001, 999999999));
}

TEST(ParseAncillary, TimestampFallbacksInMicrosecondsAndNanoseconds) {
  {
    timeval tv{1733000000, 250000};
    Control c;
    c.add(SOL_SOCKET, SO_TIMESTAMP_OLD, tv);
    EXPECT_EQ(parse_ancillary(c.msg()).kernel_time, at(1733000000, 250000000));
  }
  {
    __kernel_sock_timeval tv{1733000000, 7};
    Control c;
    c.add(SOL_SOCKET, SO_TIMESTAMP_NEW, tv);
    EXPECT_EQ(parse_ancillary(c.msg()).kernel_time, at(1733000000, 7000));
  }
  {
    timespec ts{1733000000, 42};
    Control c;
    c.add(SOL_SOCKET, SO_TIMESTAMPNS_OLD, ts);
    EXPECT_EQ(parse_ancillary(c.msg()).kernel_time, at(1733000000, 42));
  }
  {
    __kernel_timespec ts{1733000000, 43};
    Control c;
    c.add(SOL_SOCKET, SO_TIMESTAMPNS_NEW, ts);
    EXPECT_EQ(parse_ancillary(c.msg()).kernel_time, at(1733000000, 43));
  }
}

TEST(ParseAncillary, DropCounterAndTimestampTogetherInEitherOrder) {
  scm_timestamping ts{};
  ts.ts[0] = {100, 5};
  const std::uint32_t drops = 4000000000u;
  Control first, second;
  first.add(SOL_SOCKET, SO_TIMESTAMPING_OLD, ts).add(SOL_SOCKET, SO_RXQ_OVFL, drops);
  second.add(SOL_SOCKET, SO_RXQ_OVFL, drops).add(SOL_SOCKET, SO_TIMESTAMPING_OLD, ts);
  for (const Control* c : {&first, &second}) {
    const Ancillary a = parse_ancillary(c->msg());
    EXPECT_EQ(a.drops_total, drops);
    EXPECT_EQ(a.kernel_time, at(100, 5));
  }
}

TEST(ParseAncillary, IgnoresOtherLevelsShortPayloadsAndNoControl) {
  const std::uint32_t drops = 9;
  Control other_level;
  other_level.add(SOL_CAN_RAW, SO_RXQ_OVFL, drops);
  EXPECT_FALSE(parse_ancillary(other_level.msg()).drops_total.has_value());

  Control short_payload;  // cmsg_len claims 2 bytes: not a whole counter
  short_payload.add(SOL_SOCKET, SO_RXQ_OVFL, drops, 2);
  EXPECT_FALSE(parse_ancillary(short_payload.msg()).drops_total.has_value());

  Control unknown;
  unknown.add(SOL_SOCKET, 9999, drops).add(SOL_SOCKET, SO_RXQ_OVFL, drops);
  EXPECT_EQ(parse_ancillary(unknown.msg()).drops_total, 9u);

  const msghdr empty{};
  const Ancillary none = parse_ancillary(empty);
  EXPECT_FALSE(none.kernel_time.has_value());
  EXPECT_FALSE(none.drops_total.has_value());
}

std::vector<std::byte> bytes_of(const can_frame& f) {
  std::vector<std::byte> out(sizeof f);
  std::memcpy(out.data(), &f, sizeof f);
  return out;
}

can_frame classic(canid_t id, std::uint8_t len, std::array<std::uint8_t, 8> data) {
  can_frame f{};
  f.can_id = id;
  f.len = len;
  std::memcpy(f.data, data.data(), 8);
  return f;
}

TEST(DecodeFrame, StandardDataFrame) {
  const auto r = decode_frame(bytes_of(classic(0x300, 8, {1, 2, 3, 4, 5, 6, 7, 8})), 0);
  ASSERT_TRUE(std::holds_alternative<can::RawFrame>(r));
  const auto& f = std::get<can::RawFrame>(r);
  EXPECT_EQ(f.id, 0x300u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data, (std::array<std::uint8_t, 8>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_FALSE(f.extended);
  EXPECT_FALSE(f.rtr);
}

TEST(DecodeFrame, BytesBeyondLengthAreZeroed) {
  const auto r = decode_frame(bytes_of(classic(0x7FF, 3, {0xDE, 0xAD, 0xBE, 0xEF, 0xEF, 0xEF, 0xEF, 0xEF})), 0);
  const auto& f = std::get<can::RawFrame>(r);
  EXPECT_EQ(f.id, 0x7FFu);
  EXPECT_EQ(f.len, 3);
  EXPECT_EQ(f.data, (std::array<std::uint8_t, 8>{0xDE, 0xAD, 0xBE, 0, 0, 0, 0, 0}));
}

TEST(DecodeFrame, ExtendedIdLosesTheFlagBit) {
  const auto r = decode_frame(bytes_of(classic(0x18FEF100u | CAN_EFF_FLAG, 2, {9, 8})), 0);
  const auto& f = std::get<can::RawFrame>(r);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x18FEF100u);
  EXPECT_EQ(f.len, 2);
}

TEST(DecodeFrame, RemoteFrameKeepsItsLengthButNoData) {
  const auto r = decode_frame(bytes_of(classic(0x123 | CAN_RTR_FLAG, 4, {1, 1, 1, 1, 1, 1, 1, 1})), 0);
  const auto& f = std::get<can::RawFrame>(r);
  EXPECT_TRUE(f.rtr);
  EXPECT_EQ(f.id, 0x123u);
  EXPECT_EQ(f.len, 4);
  EXPECT_EQ(f.data, (std::array<std::uint8_t, 8>{}));
}

TEST(DecodeFrame, ErrorFrameIsRejected) {
  const auto r = decode_frame(bytes_of(classic(CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC, {})), 0);
  ASSERT_TRUE(std::holds_alternative<RejectReason>(r));
  EXPECT_EQ(std::get<RejectReason>(r), RejectReason::error_frame);
}

TEST(DecodeFrame, CanFdFrameIsRejectedWhateverItsLength) {
  for (std::uint8_t len : {std::uint8_t{8}, std::uint8_t{64}}) {
    canfd_frame fd{};
    fd.can_id = 0x300;
    fd.len = len;
    std::vector<std::byte> b(sizeof fd);
    std::memcpy(b.data(), &fd, sizeof fd);
    const auto r = decode_frame(b, 0);
    ASSERT_TRUE(std::holds_alternative<RejectReason>(r));
    EXPECT_EQ(std::get<RejectReason>(r), RejectReason::fd_frame);
  }
}

TEST(DecodeFrame, WrongSizesLengthsAndTruncationAreMalformed) {
  for (std::size_t size : {0u, 8u, 15u, 17u, 71u, 73u}) {
    const std::vector<std::byte> b(size);
    const auto r = decode_frame(b, 0);
    ASSERT_TRUE(std::holds_alternative<RejectReason>(r)) << size;
    EXPECT_EQ(std::get<RejectReason>(r), RejectReason::malformed) << size;
  }
  const auto too_long = decode_frame(bytes_of(classic(0x300, 9, {})), 0);
  EXPECT_EQ(std::get<RejectReason>(too_long), RejectReason::malformed);
  const auto truncated = decode_frame(bytes_of(classic(0x300, 8, {})), MSG_TRUNC);
  EXPECT_EQ(std::get<RejectReason>(truncated), RejectReason::malformed);
}

// --- monotonic_receive_time ---------------------------------------------------------------------

using Mono = MonotonicClock::time_point;
Mono mono_ms(long long ms) { return Mono(std::chrono::milliseconds(ms)); }
ClockReading reading(RealtimePoint realtime, Mono monotonic) { return {realtime, monotonic}; }

TEST(MonotonicReceiveTime, MovesTheKernelStampOntoTheMonotonicClock) {
  // Realtime 1 733 000 000.500 s is monotonic 1 000 s: a frame stamped 3.25 ms before that was
  // received at monotonic 1 000 s - 3.25 ms.
  const ClockReading now = reading(at(1733000000, 500'000'000), mono_ms(1'000'000));
  const Mono t = monotonic_receive_time(at(1733000000, 496'750'000), now, mono_ms(990'000));
  EXPECT_EQ(t, mono_ms(1'000'000) - std::chrono::microseconds(3250));
}

TEST(MonotonicReceiveTime, FramesOfOneBatchKeepTheirOwnTimes) {
  const ClockReading now = reading(at(100, 0), mono_ms(50'000));
  Mono previous = mono_ms(49'000);
  std::vector<Mono> times;
  for (int i = 0; i < 8; ++i) {
    // Stamped 125 µs apart, the last one 100 µs before the batch was read.
    const RealtimePoint stamp = at(100, 0) - std::chrono::microseconds(100 + 125 * (7 - i));
    previous = monotonic_receive_time(stamp, now, previous);
    times.push_back(previous);
  }
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_EQ(times[i] - times[i - 1], std::chrono::microseconds(125));
  EXPECT_EQ(times.back(), mono_ms(50'000) - std::chrono::microseconds(100));
}

TEST(MonotonicReceiveTime, WithoutAStampItIsTheRead) {
  const ClockReading now = reading(at(100, 0), mono_ms(7'000));
  EXPECT_EQ(monotonic_receive_time(std::nullopt, now, mono_ms(6'000)), mono_ms(7'000));
}

TEST(MonotonicReceiveTime, NeverAfterTheReadNorBeforeThePreviousFrame) {
  const ClockReading now = reading(at(100, 0), mono_ms(7'000));
  // A stamp "after" the read (clock read jitter, or the wall clock stepped back by 2 s since).
  EXPECT_EQ(monotonic_receive_time(at(100, 1), now, mono_ms(6'000)), mono_ms(7'000));
  EXPECT_EQ(monotonic_receive_time(at(102, 0), now, mono_ms(6'000)), mono_ms(7'000));
  // The wall clock stepped forward by an hour after the frame was stamped: the stamp looks an hour
  // old, but the frame cannot predate the one queued before it.
  EXPECT_EQ(monotonic_receive_time(at(100, 0) - std::chrono::hours(1), now, mono_ms(6'500)), mono_ms(6'500));
  // A stamp far outside any clock's range does not overflow (UBSan would say so).
  EXPECT_EQ(monotonic_receive_time(RealtimePoint::min() + std::chrono::seconds(1), now, mono_ms(6'500)),
            mono_ms(6'500));
  EXPECT_EQ(monotonic_receive_time(RealtimePoint::max(), now, mono_ms(6'500)), mono_ms(7'000));
  // A lower bound after the read (cannot happen on one socket) yields the read, not a later time.
  EXPECT_EQ(monotonic_receive_time(at(99, 0), now, mono_ms(8'000)), mono_ms(7'000));
}

TEST(RejectReason, NamesMatchTheStatsCounters) {
  EXPECT_EQ(to_string(RejectReason::malformed), "malformed");
  EXPECT_EQ(to_string(RejectReason::fd_frame), "fd_frame");
  EXPECT_EQ(to_string(RejectReason::error_frame), "error_frame");
}

}  // namespace
}  // namespace plans::socketcan
