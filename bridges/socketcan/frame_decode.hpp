// Turning what recvmsg()/recvmmsg() returned on a raw CAN socket into a frame: the datagram itself,
// the control messages that carry its kernel timestamp and the socket's drop counter, and the
// frame's receive time on the monotonic clock. Pure functions on buffers and times, so they are
// tested without a CAN-capable kernel.
#pragma once

#include "bridges/can/raw_frame.hpp"
#include "bridges/socketcan/received_frame.hpp"

#include <sys/socket.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <variant>

namespace plans::socketcan {

// Large enough for every control message the socket is asked for: one SCM_TIMESTAMPING (three
// timespecs) or SCM_TIMESTAMP, plus SO_RXQ_OVFL, with room to spare for the 64-bit time variants.
inline constexpr std::size_t kControlBufferBytes = 256;

struct Ancillary {
  // The software receive timestamp (SCM_TIMESTAMPING ts[0], or SCM_TIMESTAMPNS / SCM_TIMESTAMP),
  // CLOCK_REALTIME. Empty when none was attached or it was zero (no software stamp taken).
  std::optional<RealtimePoint> kernel_time;
  // SO_RXQ_OVFL: the socket's cumulative drop count when the frame was queued. The kernel attaches
  // it only once the count is non-zero, so empty means "no drops yet".
  std::optional<std::uint32_t> drops_total;
};

// Reads the control messages of `msg` (msg_control/msg_controllen as recvmsg() left them); unknown
// ones are skipped. Never reads beyond msg_controllen.
[[nodiscard]] Ancillary parse_ancillary(const msghdr& msg) noexcept;

// Decodes one datagram of `bytes.size()` bytes; `msg_flags` is msghdr::msg_flags after recvmsg()
// (MSG_TRUNC marks a datagram larger than the buffer). A classic frame (CAN_MTU bytes, length field
// 0–8, no CAN_ERR_FLAG) becomes a RawFrame with the flag bits moved into `extended`/`rtr` and the
// bytes beyond `len` zeroed (all of them for a remote frame, which carries no data).
[[nodiscard]] std::variant<can::RawFrame, RejectReason> decode_frame(std::span<const std::byte> bytes,
                                                                     int msg_flags) noexcept;

// Both clocks, read one right after the other (CLOCK_REALTIME first) once a receive call returned.
struct ClockReading {
  RealtimePoint realtime{};
  MonotonicClock::time_point monotonic{};
};

// When a frame was received, on CLOCK_MONOTONIC (ReceivedFrame::receive_time). The kernel's
// CLOCK_REALTIME stamp is moved onto the monotonic clock with the offset between the two clocks at
// `now`, and the result kept within [not_before, now.monotonic]: it cannot have been received after
// the call that returned it, nor before the frame queued ahead of it (`not_before`: that frame's
// receive time, or when the socket was opened). The bounds also contain a wall-clock step (date -s,
// NTP) between the stamp and `now`, which would otherwise shift the stamp by the step. Without a
// kernel stamp: now.monotonic, the time the frame reached user space.
[[nodiscard]] MonotonicClock::time_point monotonic_receive_time(const std::optional<RealtimePoint>& kernel_time,
                                                                const ClockReading& now,
                                                                MonotonicClock::time_point not_before) noexcept;

}  // namespace plans::socketcan
