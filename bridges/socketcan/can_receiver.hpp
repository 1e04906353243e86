// The SocketCAN receiver: one thread that keeps a CanSocket open on the configured interface, hands
// every frame to a callback, counts what it rejects, and survives the interface going away.
//
// Frames are read in batches (CanSocket::receive_batch, one recvmmsg() for up to 64), so a
// saturated bus costs a few system calls per batch rather than per frame; each frame keeps its own
// kernel timestamp and drop count.
//
// An interface that is set down shows up as ENETDOWN from recvmmsg(), one that is deleted (a USB
// adapter unplugged, `ip link del`) as ENODEV, and one that does not exist yet as if_nametoindex()
// failing. Each of these closes the socket, reports `down` with the reason, and starts reopening
// with exponential backoff until the interface is back and up; then frames flow again.
#pragma once

#include "bridges/io/backoff.hpp"
#include "bridges/io/unique_fd.hpp"
#include "bridges/socketcan/can_socket.hpp"
#include "bridges/socketcan/received_frame.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>
#include <thread>

namespace plans::socketcan {

enum class LinkState : std::uint8_t {
  stopped,    // not running (before run(), after it returned)
  up,         // the socket is open on an interface that is up; frames flow
  down,       // no socket (never opened, or lost); `reason` says why, `retry_in` when it tries again
  reopening,  // about to try opening the socket again
};

// "stopped", "up", "down", "reopening".
[[nodiscard]] std::string_view to_string(LinkState state) noexcept;

// One state change, as reported to the status callback and by status().
struct ReceiverStatus {
  LinkState state = LinkState::stopped;
  std::string interface;  // the configured name
  // down: why, e.g. "CAN interface 'vcan0': the interface went down: Network is down (ENETDOWN)" or
  // "CAN interface 'can1': no such network interface (...): No such device (ENODEV)". Empty otherwise.
  std::string reason;
  int error_number = 0;  // down: the errno behind `reason`
  // reopening and down: 1 for the first try after a loss (or after a failed first open), 2 for the
  // next, ...; 0 once up.
  std::uint64_t attempt = 0;
  std::chrono::milliseconds retry_in{0};  // down: how long until the next attempt
  std::uint64_t reopens = 0;              // ReceiverStats::reopens at the time of the report
};

// Counters since construction; they continue across reopened sockets and across run() calls.
struct ReceiverStats {
  std::uint64_t frames = 0;               // delivered to the frame callback (counted after it returns)
  std::uint64_t drops = 0;                // dropped by the kernel: socket receive queue full (SO_RXQ_OVFL)
  std::uint64_t rejected_malformed = 0;   // RejectReason::malformed
  std::uint64_t rejected_fd = 0;          // RejectReason::fd_frame
  std::uint64_t rejected_error_frame = 0; // RejectReason::error_frame
  std::uint64_t connects = 0;             // successful opens, the first one included
  std::uint64_t losses = 0;               // open sockets lost: interface down or gone, receive errors
  std::uint64_t reopens = 0;              // attempts to open again after a loss or a failed open

  [[nodiscard]] std::uint64_t rejected() const noexcept {
    return rejected_malformed + rejected_fd + rejected_error_frame;
  }
  friend bool operator==(const ReceiverStats&, const ReceiverStats&) = default;
};

// The longest coalescing wait check_receiver_config() accepts.
inline constexpr std::chrono::milliseconds kMaxCoalesce{100};

struct ReceiverConfig {
  SocketConfig socket;
  // The wait before each reopen attempt; back to `initial` once a socket is up again.
  io::BackoffConfig backoff;
  // After reading frames, the receiver waits this long before it reads again, so that what
  // arrives meanwhile is read (and handed on) together: on a busy bus at most one wake-up per
  // `coalesce` — a saturated 1 Mbit/s bus then costs 500 wake-ups a second instead of up to 8 000.
  // A frame is delayed by at most this; its receive_time, the kernel's timestamp, is not. The
  // first frame after a quiet spell is read at once. 0: read whenever frames arrive.
  // [0, kMaxCoalesce].
  std::chrono::milliseconds coalesce{2};
};

// Throws std::invalid_argument naming the field (check_socket_config; io::check_backoff with
// messages that start "CAN reopen backoff: "; the coalescing wait's range).
void check_receiver_config(const ReceiverConfig& config);

// Called on the receiver thread for every delivered frame. `drops_total` is the receiver's own drop
// count (ReceiverStats::drops modulo 2^32), which unlike a socket's does not restart at a reopen.
using FrameHandler = std::function<void(const ReceivedFrame& frame)>;
// Called on the receiver thread at every state change.
using StatusHandler = std::function<void(const ReceiverStatus& status)>;

// Callbacks run on the receiving thread, one at a time; they must not throw and must not call
// start()/stop() (a thread cannot join itself). stats() and status() may be called from any thread.
// Either start()/stop() (the receiver owns a std::jthread) or run(stop_token) on a thread of the
// caller's, e.g. std::jthread t([&](std::stop_token s) { receiver.run(s); }).
class CanReceiver {
 public:
  // Validates `config` (check_receiver_config) and creates the eventfd that wakes the loop for a
  // stop; does not open the socket yet. Throws std::system_error if the eventfd cannot be created.
  CanReceiver(ReceiverConfig config, FrameHandler on_frame, StatusHandler on_status = {});
  ~CanReceiver();
  CanReceiver(const CanReceiver&) = delete;
  CanReceiver& operator=(const CanReceiver&) = delete;
  CanReceiver(CanReceiver&&) = delete;
  CanReceiver& operator=(CanReceiver&&) = delete;

  // Receives until `stop` is requested: opens the socket at once (reporting up, or down and
  // retrying), serves it, reopens it when lost. Reports `stopped` and returns after a stop request
  // within one epoll wake-up, whatever it was waiting for. Throws std::logic_error if the receiver
  // is already running.
  void run(std::stop_token stop);

  // run() on a thread the receiver owns. Does nothing if already running.
  void start();
  // Requests a stop and joins that thread. Does nothing if start() was not called.
  void stop();

  [[nodiscard]] ReceiverStats stats() const noexcept;
  [[nodiscard]] ReceiverStatus status() const;
  [[nodiscard]] const ReceiverConfig& config() const noexcept { return config_; }

 private:
  struct Loss {
    std::string reason;
    int error_number = 0;
  };

  // What read_queued() did: the datagrams it read, and the loss if the socket reported an error.
  struct Read {
    std::size_t datagrams = 0;
    std::optional<Loss> loss;
  };

  // Serves one open socket until it is lost (returns why) or a stop is requested (returns nothing).
  // `pause_fd` is an epoll set holding only the wake eventfd: the coalescing wait.
  std::optional<Loss> serve(CanSocket& socket, int epoll_fd, int pause_fd, const std::stop_token& stop);
  // Reads what is queued, a batch (one recvmmsg) at a time, until a batch is not full or a stop is
  // requested.
  Read read_queued(CanSocket& socket, const std::stop_token& stop);
  // After an error: delivers what was queued before it (up to a bound).
  void drain(CanSocket& socket);
  void account(const Receipt& receipt);
  // Sleeps up to `wait`; false if a stop was requested.
  bool sleep_for(std::chrono::milliseconds wait, int epoll_fd, const std::stop_token& stop);
  void wake() noexcept;
  void drain_wake() noexcept;
  void report(ReceiverStatus status);

  const ReceiverConfig config_;
  FrameHandler on_frame_;
  StatusHandler on_status_;
  io::UniqueFd wake_fd_;
  std::atomic<bool> running_{false};

  mutable std::mutex status_mutex_;
  ReceiverStatus status_;

  // Receiving thread only: the open socket's drop count at its last datagram.
  std::uint32_t socket_drops_ = 0;

  std::atomic<std::uint64_t> frames_{0};
  std::atomic<std::uint64_t> drops_{0};
  std::atomic<std::uint64_t> rejected_malformed_{0};
  std::atomic<std::uint64_t> rejected_fd_{0};
  std::atomic<std::uint64_t> rejected_error_frame_{0};
  std::atomic<std::uint64_t> connects_{0};
  std::atomic<std::uint64_t> losses_{0};
  std::atomic<std::uint64_t> reopens_{0};

  std::jthread thread_;  // last: nothing it uses is destroyed before it is joined
};

}  // namespace plans::socketcan
