// A raw SocketCAN socket bound to one interface, set up the way can-utils' candump does it: a
// kernel-side filter on the configured IDs, software receive timestamps, the drop counter, and
// recvmsg() to read a frame with its control messages — or recvmmsg() to read up to
// kReceiveBatchFrames of them in one system call, which is what keeps a saturated bus cheap.
//
// Errors a user can cause are exceptions with a message that names the interface and says what was
// expected: std::invalid_argument for a bad configuration (name too long, ID out of range), and
// SocketError (a std::system_error, code = the errno) for what the kernel refused: no CAN support
// (EAFNOSUPPORT), no such interface (ENODEV), not a CAN interface (ENODEV), interface down (ENETDOWN).
#pragma once

#include "bridges/io/unique_fd.hpp"
#include "bridges/socketcan/frame_decode.hpp"
#include "bridges/socketcan/received_frame.hpp"

#include <linux/can.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <variant>
#include <vector>

namespace plans::socketcan {

// One identifier the kernel filter lets through: an exact match on the ID and on its format, so a
// filter for standard 0x300 passes neither extended 0x300 nor standard 0x301. Data and remote frames
// both pass.
struct FilterId {
  std::uint32_t id = 0;   // 0x000–0x7FF (11-bit), or with `extended` 0x00000000–0x1FFFFFFF (29-bit)
  bool extended = false;

  friend bool operator==(const FilterId&, const FilterId&) = default;
};

// The kernel accepts at most this many filters on one raw socket (CAN_RAW_FILTER_MAX).
inline constexpr std::size_t kMaxFilterIds = 512;

// What a socket asks for unless configured otherwise: more than the usual rmem_max (208 KiB), so
// that the kernel grants the most it allows an unprivileged socket, twice its default queue
// (≈ 560 frames, 70 ms of a saturated bus, to ride out a stalled receiving thread); raising
// net.core.rmem_max to 1 MiB gives the whole request (≈ 2 700 frames, 0.3 s).
inline constexpr int kDefaultReceiveBufferBytes = 1 << 20;

struct SocketConfig {
  std::string interface;       // e.g. "can0", "vcan0": 1–15 characters, no '/', ':' or whitespace
  std::vector<FilterId> ids;   // the frames to deliver; empty = every frame; at most kMaxFilterIds
  // SO_RCVBUF request in bytes; 0 keeps the kernel default (net.core.rmem_default, typically
  // 208 KiB: about 280 queued frames, 35 ms of a saturated 1 Mbit/s bus). The kernel caps the
  // request at net.core.rmem_max, doubles it, and enforces a minimum of a few kilobytes (a handful
  // of frames). The default asks for kDefaultReceiveBufferBytes.
  int receive_buffer_bytes = kDefaultReceiveBufferBytes;
};

// Throws std::invalid_argument naming the name and the rule it breaks (what Linux's
// dev_valid_name() requires).
void check_interface_name(std::string_view name);
// check_interface_name(), plus the IDs (range, count) and a non-negative buffer size.
void check_socket_config(const SocketConfig& config);

// The CAN_RAW_FILTER entries for `ids`: each an exact-match mask on the ID bits and CAN_EFF_FLAG.
// Precondition: the IDs passed check_socket_config().
[[nodiscard]] std::vector<can_filter> kernel_filters(std::span<const FilterId> ids);

// What the socket was doing when the kernel refused.
enum class SocketStep : std::uint8_t {
  create,          // socket(PF_CAN, SOCK_RAW, CAN_RAW)
  find_interface,  // if_nametoindex()
  configure,       // setsockopt(): filter, timestamps, drop counter, buffer size
  bind,            // bind() to the interface
  check_up,        // the interface's IFF_UP flag
  receive,         // recvmsg() or recvmmsg()
};

// "CAN interface 'vcan0': <what failed, what it means here and what to do>: <strerror> (<ENAME>)".
// EAFNOSUPPORT at `create` says "this kernel has no CAN support (try the UML harness:
// tests/uml/run-in-uml)"; ENODEV at `find_interface` says there is no such interface, at `bind` that
// it is not a CAN interface; ENETDOWN says the interface is down or went down.
[[nodiscard]] std::string socket_error_message(SocketStep step, int error_number,
                                               std::string_view interface);

// A failure the kernel reported: code() is the errno (std::generic_category), what() the message of
// socket_error_message().
class SocketError : public std::system_error {
 public:
  SocketError(SocketStep step, int error_number, std::string_view interface);
  [[nodiscard]] const char* what() const noexcept override { return message_.c_str(); }
  [[nodiscard]] SocketStep step() const noexcept { return step_; }

 private:
  SocketStep step_;
  std::string message_;
};

// Which timestamp option the kernel accepted.
enum class TimestampSource : std::uint8_t {
  timestamping,  // SO_TIMESTAMPING with software RX stamps (nanoseconds)
  timestamp,     // the older SO_TIMESTAMP (microseconds)
  none,          // neither: ReceivedFrame::kernel_time stays empty
};

// A datagram that was read and counted but is not delivered.
struct Rejected {
  RejectReason reason = RejectReason::malformed;
  std::uint32_t drops_total = 0;  // as in ReceivedFrame

  friend bool operator==(const Rejected&, const Rejected&) = default;
};
// The receive queue is empty (the socket is non-blocking).
struct NothingQueued {
  friend bool operator==(const NothingQueued&, const NothingQueued&) = default;
};
using Receipt = std::variant<ReceivedFrame, Rejected, NothingQueued>;

// The most datagrams one receive_batch() reads: 64 classic frames are 8 ms of a saturated 1 Mbit/s
// bus, and the buffers for them (frames, control messages, headers, receipts) about 30 KiB.
inline constexpr std::size_t kReceiveBatchFrames = 64;

class CanSocket {
 public:
  // Opens a non-blocking raw CAN socket on config.interface with the filter, CAN FD frames and error
  // frames enabled (so that they are seen and counted, not silently filtered), SO_RXQ_OVFL and a
  // timestamp option, and checks that the interface is up. Throws as described at the top.
  explicit CanSocket(const SocketConfig& config);

  CanSocket(CanSocket&&) noexcept = default;
  CanSocket& operator=(CanSocket&&) noexcept = default;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;
  ~CanSocket() = default;

  [[nodiscard]] int fd() const noexcept { return fd_.get(); }
  [[nodiscard]] const std::string& interface() const noexcept { return interface_; }
  [[nodiscard]] unsigned interface_index() const noexcept { return ifindex_; }
  [[nodiscard]] TimestampSource timestamp_source() const noexcept { return timestamp_source_; }
  // The socket's drop count as of the last datagram read (SO_RXQ_OVFL), modulo 2^32.
  [[nodiscard]] std::uint32_t drops_total() const noexcept { return drops_total_; }

  // Reads one datagram without blocking. Throws SocketError (step receive) when the socket
  // reports an error: ENETDOWN when the interface went down, ENODEV when it was deleted (each is
  // reported once; frames still queued can be read afterwards).
  [[nodiscard]] Receipt receive();
  // Reads what is queued, up to kReceiveBatchFrames datagrams, in one recvmmsg() without blocking:
  // each a ReceivedFrame or a Rejected (never NothingQueued), in queue order, exactly as receive()
  // would have returned them one by one (each with its own kernel stamp and drop count; the clocks
  // are read once for the batch). Empty when nothing is queued. An error the socket reports before
  // the first datagram throws as receive() does; one that comes after a datagram was read is
  // thrown by the next call (the kernel keeps it pending). The span is valid until the next
  // receive_batch() on this socket or its destruction.
  [[nodiscard]] std::span<const Receipt> receive_batch();
  // Waits up to `timeout` for a datagram or an error; true if receive() will not say NothingQueued
  // or will throw.
  [[nodiscard]] bool wait_readable(std::chrono::milliseconds timeout) const;
  // Whether the interface is up now (SIOCGIFFLAGS IFF_UP); false if it is gone.
  [[nodiscard]] bool interface_up() const;

 private:
  struct Batch;  // recvmmsg()'s buffers, allocated once per socket
  struct BatchDeleter {
    void operator()(Batch* batch) const noexcept;
  };

  // Turns one received datagram into a receipt: drop count, decode, receive time.
  Receipt take(std::span<const std::byte> bytes, const msghdr& msg, const ClockReading& now);

  io::UniqueFd fd_;
  std::string interface_;
  unsigned ifindex_ = 0;
  TimestampSource timestamp_source_ = TimestampSource::none;
  std::uint32_t drops_total_ = 0;
  // The receive time of the last frame (at first: when the socket was bound); no later frame was
  // received before it.
  MonotonicClock::time_point last_receive_time_{};
  std::unique_ptr<Batch, BatchDeleter> batch_;
};

}  // namespace plans::socketcan
