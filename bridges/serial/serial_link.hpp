// The receiver's serial link: one thread that keeps a SerialPort open, hands every chunk of
// received bytes to the NMEA framer with its monotonic receive time, writes queued lines (the
// once-a-second $PPLVH aiding sentence) when the port is writable, and survives the device going
// away.
//
// A USB receiver that is unplugged or re-enumerates shows up as EIO/ENXIO from read() or write(),
// POLLHUP/POLLERR from poll(), read() returning 0 on a hung-up tty or pty, and then ENOENT when the
// device path is reopened. Each of these closes the port, reports `disconnected` with the reason,
// and starts reopening with exponential backoff until the device (or whatever a symlink such as
// /dev/serial/by-id/... now points at) is back.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <stop_token>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "bridges/io/backoff.hpp"
#include "bridges/io/unique_fd.hpp"
#include "bridges/serial/serial_port.hpp"
#include "bridges/serial/write_queue.hpp"

namespace plans::serial {

// Receive times are CLOCK_MONOTONIC (libstdc++'s steady_clock on Linux): the clock the bus orders
// measurements by, unaffected by the receiver setting the system's UTC.
using MonotonicClock = std::chrono::steady_clock;

enum class LinkState {
  stopped,       // not started, or stop() returned
  connected,     // the port is open and configured; bytes flow
  disconnected,  // the port is closed (never opened, or lost); `reason` says why
  reopening,     // about to try opening the device again
};

[[nodiscard]] std::string_view to_string(LinkState state) noexcept;

// One state change, as reported to the status callback.
struct LinkStatus {
  LinkState state = LinkState::stopped;
  std::string device;  // the configured path
  // disconnected: why, e.g. "read: Input/output error", "hang-up: read returned end of file",
  // "serial device '/dev/ttyUSB0': cannot open: No such file or directory". Empty otherwise.
  std::string reason;
  int error_number = 0;  // disconnected: the errno behind `reason`; 0 when there was none
  // reopening: 1 for the first try after a loss (or after a failed first open), 2 for the next, ...
  std::uint64_t attempt = 0;
  std::chrono::milliseconds retry_in{0};  // disconnected: how long until the next attempt
};

// Counters since construction (they survive stop()/start() and reconnections).
struct LinkStats {
  std::uint64_t bytes_in = 0;      // bytes delivered to on_bytes
  std::uint64_t bytes_out = 0;     // bytes the driver accepted
  std::uint64_t lines_out = 0;     // lines written in full
  std::uint64_t read_errors = 0;   // losses seen while reading: EIO/ENXIO/..., EOF, POLLHUP/POLLERR
  std::uint64_t write_errors = 0;  // losses seen while writing: EIO/ENXIO/...
  std::uint64_t reopens = 0;       // attempts to open the device again after a loss or failure
  std::uint64_t connects = 0;      // successful opens, the first one included
  std::uint64_t write_drops = 0;   // lines dropped: queue overflow, or cut off by a loss or stop
};

struct LinkConfig {
  PortConfig port;
  // The wait before each reopen attempt; it starts again at `initial` once a reopened device has
  // delivered bytes (a device that opens but hangs up at once keeps backing off).
  io::BackoffConfig backoff;
  std::size_t write_queue_lines = 8;     // >= 1; lines waiting beyond this drop the oldest
  std::size_t read_buffer_bytes = 4096;  // >= 1; the largest chunk handed to on_bytes at once
};

// Throws SerialError for a baud outside kSupportedBauds or an empty device path, and
// std::invalid_argument naming the field for a bad backoff (io::check_backoff, with messages that
// start "serial backoff: ") or a zero size.
void check_link_config(const LinkConfig& config);

// Called on the link thread with the bytes one read() returned (valid only during the call) and the
// monotonic time read() returned them. Chunks arrive in order; a sentence may span chunks.
using BytesHandler =
    std::function<void(std::span<const std::byte> bytes, MonotonicClock::time_point received)>;
// Called on the link thread at every state change.
using StatusHandler = std::function<void(const LinkStatus& status)>;

// Owns the link thread (std::jthread, joined by stop() or the destructor) and an eventfd that wakes
// its poll() for a stop or a new line. Callbacks run on the link thread, one at a time; they must
// not throw and must not call start()/stop() (a thread cannot join itself). start() and stop()
// belong to the owner; write_line(), stats() and state() may be called from any thread.
class SerialLink {
 public:
  // Validates `config` (see check_link_config) but does not open the device yet.
  SerialLink(LinkConfig config, BytesHandler on_bytes, StatusHandler on_status = {});
  ~SerialLink();
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;
  SerialLink(SerialLink&&) = delete;
  SerialLink& operator=(SerialLink&&) = delete;

  // Starts the thread, which opens the device at once (reporting connected, or disconnected and
  // retrying). Does nothing if already running.
  void start();
  // Stops and joins the thread, closing the port; reports `stopped`. Does nothing if not running.
  void stop();
  [[nodiscard]] bool running() const noexcept { return thread_.joinable(); }

  // Queues `line` to be written followed by CR LF (a CR/LF already at its end is replaced, so
  // either convention gives one terminator). Written whole and in order, resuming after a short
  // write; waits while the device is away. Returns false if the queue was full and its oldest line
  // was dropped (counted in write_drops).
  bool write_line(std::string_view line);

  [[nodiscard]] LinkStats stats() const noexcept;
  [[nodiscard]] LinkState state() const noexcept { return state_.load(); }
  [[nodiscard]] const LinkConfig& config() const noexcept { return config_; }

 private:
  struct Loss {
    std::string reason;
    int error_number = 0;
  };

  void run(const std::stop_token& stop);
  // Serves one open port until it is lost (returns why) or a stop is requested (returns nothing).
  std::optional<Loss> serve(SerialPort& port, const std::stop_token& stop, io::Backoff& backoff);
  std::optional<Loss> read_once(SerialPort& port, short revents, io::Backoff& backoff);
  std::optional<Loss> flush(SerialPort& port);
  void abandon_partial_line();
  // Sleeps up to `wait`; false if a stop was requested.
  bool sleep_for(std::chrono::milliseconds wait, const std::stop_token& stop);
  void wake() noexcept;
  void drain_wake() noexcept;
  void report(LinkStatus status);

  const LinkConfig config_;
  BytesHandler on_bytes_;
  StatusHandler on_status_;
  io::UniqueFd wake_fd_;
  WriteQueue queue_;
  std::atomic<LinkState> state_{LinkState::stopped};

  // Link thread only.
  std::vector<std::byte> read_buffer_;
  std::string out_line_;      // the line being written
  std::size_t out_done_ = 0;  // how much of it the driver has taken

  std::atomic<std::uint64_t> bytes_in_{0};
  std::atomic<std::uint64_t> bytes_out_{0};
  std::atomic<std::uint64_t> lines_out_{0};
  std::atomic<std::uint64_t> read_errors_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  std::atomic<std::uint64_t> reopens_{0};
  std::atomic<std::uint64_t> connects_{0};

  std::jthread thread_;  // last: nothing it uses is destroyed before it is joined
};

}  // namespace plans::serial
