// What the SocketCAN bridge hands on: one classic CAN frame with the times it was received, or why
// a datagram was not a frame the bridge delivers.
#pragma once

#include "bridges/can/raw_frame.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string_view>

namespace plans::socketcan {

// CLOCK_REALTIME: the clock of the kernel's receive timestamps. UTC without leap seconds; it jumps
// when the system time is set, so it dates a frame but does not order frames.
using RealtimeClock = std::chrono::system_clock;
using RealtimePoint = std::chrono::time_point<RealtimeClock, std::chrono::nanoseconds>;
// CLOCK_MONOTONIC (libstdc++'s steady_clock on Linux): the clock the bus orders measurements by.
using MonotonicClock = std::chrono::steady_clock;

struct ReceivedFrame {
  can::RawFrame frame;
  // When the kernel's network stack received the frame (software RX timestamp, SO_TIMESTAMPING, or
  // SO_TIMESTAMP on kernels without it), in CLOCK_REALTIME as the kernel gives it, nanosecond
  // resolution (microsecond with SO_TIMESTAMP). Empty when the kernel attached no timestamp.
  std::optional<RealtimePoint> kernel_time;
  // When the frame was received, CLOCK_MONOTONIC (the bus clock's source): the kernel time moved
  // onto CLOCK_MONOTONIC with the offset between the clocks read right after the receive call
  // returned, kept between the previous frame's receive time and that read (see
  // monotonic_receive_time in frame_decode.hpp). So frames read together in one batch keep their
  // own times, and the scheduling latency before user space ran (tens of microseconds; more under
  // load) does not delay them. Without a kernel time: that read itself. Never decreases from one
  // frame of a socket to the next.
  MonotonicClock::time_point receive_time{};
  // Frames the kernel dropped because the socket's receive queue was full (SO_RXQ_OVFL), counted
  // from when the socket was opened up to when this frame was queued; wraps modulo 2^32. CanReceiver
  // replaces it by its own count, which continues across reopened sockets.
  std::uint32_t drops_total = 0;
};

// Why a datagram from the socket was counted but not delivered.
enum class RejectReason : std::uint8_t {
  malformed,    // not a classic CAN frame: wrong datagram size, truncated, or a length field above 8
  fd_frame,     // a CAN FD frame (the PLANS layout is classic CAN only)
  error_frame,  // an error frame from the controller or driver (CAN_ERR_FLAG), e.g. bus-off
};

// "malformed", "fd_frame", "error_frame" (the names of the stats counters).
constexpr std::string_view to_string(RejectReason reason) noexcept {
  switch (reason) {
    case RejectReason::malformed: return "malformed";
    case RejectReason::fd_frame: return "fd_frame";
    case RejectReason::error_frame: return "error_frame";
  }
  return "?";
}

}  // namespace plans::socketcan
