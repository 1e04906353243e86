#include "bridges/socketcan/frame_decode.hpp"

#include <linux/can.h>
#include <linux/errqueue.h>
#include <linux/time_types.h>
#include <sys/socket.h>
#include <sys/time.h>

#include <algorithm>
#include <cstring>
#include <ctime>

namespace plans::socketcan {
namespace {

// Copies the payload of `c` into a T if it holds at least sizeof(T) bytes (memcpy: the payload is
// only guaranteed to be aligned for cmsghdr's own fields).
template <typename T>
bool read_payload(const cmsghdr& c, T& out) noexcept {
  if (c.cmsg_len < CMSG_LEN(sizeof(T))) return false;
  std::memcpy(&out, CMSG_DATA(&c), sizeof(T));
  return true;
}

std::optional<RealtimePoint> to_realtime(std::int64_t sec, std::int64_t nsec) noexcept {
  if (sec == 0 && nsec == 0) return std::nullopt;  // the kernel's "no timestamp"
  return RealtimePoint(std::chrono::seconds(sec) + std::chrono::nanoseconds(nsec));
}

}  // namespace

Ancillary parse_ancillary(const msghdr& msg) noexcept {
  Ancillary out;
  if (msg.msg_control == nullptr || msg.msg_controllen < sizeof(cmsghdr)) return out;
  // CMSG_NXTHDR takes a non-const msghdr but only reads it.
  auto& m = const_cast<msghdr&>(msg);
  for (cmsghdr* c = CMSG_FIRSTHDR(&m); c != nullptr; c = CMSG_NXTHDR(&m, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    switch (c->cmsg_type) {
      case SO_RXQ_OVFL: {
        std::uint32_t drops = 0;
        if (read_payload(*c, drops)) out.drops_total = drops;
        break;
      }
      // The kernel answers in the variant the socket asked for: the "old" one of the C library's
      // time_t (64-bit on x86-64), or the explicit 64-bit "new" one on 32-bit systems.
      case SO_TIMESTAMPING_OLD: {
        scm_timestamping ts{};
        if (read_payload(*c, ts)) out.kernel_time = to_realtime(ts.ts[0].tv_sec, ts.ts[0].tv_nsec);
        break;
      }
      case SO_TIMESTAMPING_NEW: {
        __kernel_timespec ts[3]{};
        if (read_payload(*c, ts)) out.kernel_time = to_realtime(ts[0].tv_sec, ts[0].tv_nsec);
        break;
      }
      case SO_TIMESTAMPNS_OLD: {
        timespec ts{};
        if (read_payload(*c, ts)) out.kernel_time = to_realtime(ts.tv_sec, ts.tv_nsec);
        break;
      }
      case SO_TIMESTAMPNS_NEW: {
        __kernel_timespec ts{};
        if (read_payload(*c, ts)) out.kernel_time = to_realtime(ts.tv_sec, ts.tv_nsec);
        break;
      }
      case SO_TIMESTAMP_OLD: {
        timeval tv{};
        if (read_payload(*c, tv)) out.kernel_time = to_realtime(tv.tv_sec, std::int64_t{tv.tv_usec} * 1000);
        break;
      }
      case SO_TIMESTAMP_NEW: {
        __kernel_sock_timeval tv{};
        if (read_payload(*c, tv)) out.kernel_time = to_realtime(tv.tv_sec, tv.tv_usec * 1000);
        break;
      }
      default: break;
    }
  }
  return out;
}

std::variant<can::RawFrame, RejectReason> decode_frame(std::span<const std::byte> bytes,
                                                       int msg_flags) noexcept {
  if ((msg_flags & MSG_TRUNC) != 0) return RejectReason::malformed;
  if (bytes.size() == CANFD_MTU) {
    // A CAN FD frame, whatever its length (even one of 8 bytes or less has FD framing on the bus).
    return RejectReason::fd_frame;
  }
  if (bytes.size() != CAN_MTU) return RejectReason::malformed;

  can_frame cf{};
  std::memcpy(&cf, bytes.data(), sizeof cf);
  if ((cf.can_id & CAN_ERR_FLAG) != 0) return RejectReason::error_frame;
  if (cf.len > CAN_MAX_DLEN) return RejectReason::malformed;

  can::RawFrame f;
  f.extended = (cf.can_id & CAN_EFF_FLAG) != 0;
  f.rtr = (cf.can_id & CAN_RTR_FLAG) != 0;
  f.id = cf.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  f.len = cf.len;
  // A remote frame's length is the DLC it requests; it carries no data, whatever the buffer holds.
  if (!f.rtr) std::copy_n(cf.data, cf.len, f.data.begin());
  return f;
}

MonotonicClock::time_point monotonic_receive_time(const std::optional<RealtimePoint>& kernel_time,
                                                  const ClockReading& now,
                                                  MonotonicClock::time_point not_before) noexcept {
  if (!kernel_time) return now.monotonic;
  // The realtime clock was read first: the offset errs towards a later receive time, by the time
  // between the two reads, and the upper bound catches that.
  if (*kernel_time >= now.realtime) return now.monotonic;
  const MonotonicClock::time_point low = std::min(not_before, now.monotonic);
  // Compared before subtracting, so that no stamp, however far off, can overflow the arithmetic.
  const auto window = std::chrono::duration_cast<RealtimePoint::duration>(now.monotonic - low);
  if (*kernel_time <= now.realtime - window) return low;
  return now.monotonic - std::chrono::duration_cast<MonotonicClock::duration>(now.realtime - *kernel_time);
}

}  // namespace plans::socketcan
