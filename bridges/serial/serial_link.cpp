#include "bridges/serial/serial_link.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace plans::serial {
namespace {

// Starts the backoff's error messages, so they say which setting is wrong.
constexpr std::string_view kBackoffSetting = "serial backoff";

std::string errno_text(int error_number) { return std::system_category().message(error_number); }

io::UniqueFd make_eventfd() {
  io::UniqueFd fd(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC));
  if (!fd) throw std::system_error(errno, std::system_category(), "serial link: eventfd");
  return fd;
}

LinkConfig validated(LinkConfig config) {
  check_link_config(config);
  return config;
}

}  // namespace

std::string_view to_string(LinkState state) noexcept {
  switch (state) {
    case LinkState::stopped:
      return "stopped";
    case LinkState::connected:
      return "connected";
    case LinkState::disconnected:
      return "disconnected";
    case LinkState::reopening:
      return "reopening";
  }
  return "unknown";
}

void check_link_config(const LinkConfig& config) {
  check_baud(config.port.baud_bps);
  if (config.port.device.empty()) {
    throw SerialError("serial device path is empty; expected e.g. /dev/ttyUSB0");
  }
  io::check_backoff(config.backoff, kBackoffSetting);
  if (config.write_queue_lines == 0) {
    throw std::invalid_argument("serial write_queue_lines must be >= 1, got 0");
  }
  if (config.read_buffer_bytes == 0) {
    throw std::invalid_argument("serial read_buffer_bytes must be >= 1, got 0");
  }
}

SerialLink::SerialLink(LinkConfig config, BytesHandler on_bytes, StatusHandler on_status)
    : config_(validated(std::move(config))),
      on_bytes_(std::move(on_bytes)),
      on_status_(std::move(on_status)),
      wake_fd_(make_eventfd()),
      queue_(config_.write_queue_lines),
      read_buffer_(config_.read_buffer_bytes) {}

SerialLink::~SerialLink() { stop(); }

void SerialLink::start() {
  if (thread_.joinable()) return;
  thread_ = std::jthread([this](const std::stop_token& stop) { run(stop); });
}

void SerialLink::stop() {
  if (!thread_.joinable()) return;
  thread_.request_stop();
  wake();
  thread_.join();
}

bool SerialLink::write_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  std::string framed;
  framed.reserve(line.size() + 2);
  framed.append(line).append("\r\n");
  const bool kept_all = queue_.push(std::move(framed));
  wake();
  return kept_all;
}

LinkStats SerialLink::stats() const noexcept {
  LinkStats stats;
  stats.bytes_in = bytes_in_.load(std::memory_order_relaxed);
  stats.bytes_out = bytes_out_.load(std::memory_order_relaxed);
  stats.lines_out = lines_out_.load(std::memory_order_relaxed);
  stats.read_errors = read_errors_.load(std::memory_order_relaxed);
  stats.write_errors = write_errors_.load(std::memory_order_relaxed);
  stats.reopens = reopens_.load(std::memory_order_relaxed);
  stats.connects = connects_.load(std::memory_order_relaxed);
  stats.write_drops = queue_.drops();
  return stats;
}

void SerialLink::run(const std::stop_token& stop) {
  io::Backoff backoff(config_.backoff, kBackoffSetting);
  std::uint64_t attempt = 0;  // reopen attempts in the current outage
  while (!stop.stop_requested()) {
    if (attempt > 0) {
      reopens_.fetch_add(1, std::memory_order_relaxed);
      report({LinkState::reopening, config_.port.device, {}, 0, attempt, {}});
    }
    Loss loss;
    std::optional<SerialPort> port;
    try {
      port.emplace(config_.port);
    } catch (const SerialError& e) {
      loss = {e.what(), e.error_number()};
    }
    if (port) {
      connects_.fetch_add(1, std::memory_order_relaxed);
      attempt = 0;
      report({LinkState::connected, config_.port.device, {}, 0, 0, {}});
      std::optional<Loss> lost = serve(*port, stop, backoff);
      abandon_partial_line();
      port.reset();
      if (!lost) break;  // stop requested
      loss = std::move(*lost);
    }
    // The port is closed here, before anyone hears it is gone.
    ++attempt;
    const std::chrono::milliseconds wait = backoff.next();
    report({LinkState::disconnected, config_.port.device, std::move(loss.reason), loss.error_number,
            0, wait});
    if (!sleep_for(wait, stop)) break;
  }
  report({LinkState::stopped, config_.port.device, {}, 0, 0, {}});
}

std::optional<SerialLink::Loss> SerialLink::serve(SerialPort& port, const std::stop_token& stop,
                                                  io::Backoff& backoff) {
  for (;;) {
    if (std::optional<Loss> loss = flush(port)) return loss;

    std::array<pollfd, 2> fds{};
    fds[0] = {wake_fd_.get(), POLLIN, 0};
    const bool want_out = out_done_ < out_line_.size();
    fds[1] = {port.fd(), static_cast<short>(POLLIN | (want_out ? POLLOUT : 0)), 0};
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      const int error_number = errno;
      if (error_number == EINTR) continue;
      return Loss{"poll: " + errno_text(error_number), error_number};
    }
    if ((fds[0].revents & POLLIN) != 0) drain_wake();
    if (stop.stop_requested()) return std::nullopt;

    const short revents = fds[1].revents;
    if ((revents & POLLNVAL) != 0) {
      read_errors_.fetch_add(1, std::memory_order_relaxed);
      return Loss{"poll: descriptor no longer valid (POLLNVAL)", EBADF};
    }
    if ((revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
      if (std::optional<Loss> loss = read_once(port, revents, backoff)) return loss;
    }
    // POLLOUT needs no handling of its own: flush() at the top of the loop writes.
  }
}

// One read() per wake-up: poll() is level-triggered, so more data just wakes it again, and a fast
// sender cannot keep the loop from noticing a stop or a line to write.
std::optional<SerialLink::Loss> SerialLink::read_once(SerialPort& port, short revents,
                                                      io::Backoff& backoff) {
  const IoResult result = port.read_some(read_buffer_);
  switch (result.status) {
    case IoStatus::ok: {
      const MonotonicClock::time_point received = MonotonicClock::now();
      bytes_in_.fetch_add(result.bytes, std::memory_order_relaxed);
      // Bytes prove the device is really back: the next loss starts backing off from scratch.
      backoff.reset();
      if (on_bytes_) {
        on_bytes_(std::span<const std::byte>(read_buffer_.data(), result.bytes), received);
      }
      return std::nullopt;
    }
    case IoStatus::end_of_file:
      read_errors_.fetch_add(1, std::memory_order_relaxed);
      return Loss{"hang-up: read returned end of file", 0};
    case IoStatus::error:
      read_errors_.fetch_add(1, std::memory_order_relaxed);
      return Loss{"read: " + errno_text(result.error_number), result.error_number};
    case IoStatus::would_block:
      break;
  }
  // Nothing to read, yet poll() flagged the line: the driver says it is gone without an errno.
  if ((revents & (POLLHUP | POLLERR)) != 0) {
    read_errors_.fetch_add(1, std::memory_order_relaxed);
    return Loss{(revents & POLLERR) != 0 ? "device error (POLLERR)" : "hang-up (POLLHUP)", 0};
  }
  return std::nullopt;
}

std::optional<SerialLink::Loss> SerialLink::flush(SerialPort& port) {
  for (;;) {
    if (out_done_ >= out_line_.size()) {
      std::optional<std::string> next = queue_.pop();
      out_line_ = next ? std::move(*next) : std::string();
      out_done_ = 0;
      if (out_line_.empty()) return std::nullopt;
    }
    const auto pending = std::as_bytes(std::span(out_line_)).subspan(out_done_);
    const IoResult result = port.write_some(pending);
    if (result.status == IoStatus::error) {
      write_errors_.fetch_add(1, std::memory_order_relaxed);
      return Loss{"write: " + errno_text(result.error_number), result.error_number};
    }
    if (result.status != IoStatus::ok || result.bytes == 0) return std::nullopt;  // full: POLLOUT
    bytes_out_.fetch_add(result.bytes, std::memory_order_relaxed);
    out_done_ += result.bytes;
    if (out_done_ == out_line_.size()) lines_out_.fetch_add(1, std::memory_order_relaxed);
  }
}

void SerialLink::abandon_partial_line() {
  // The tail of a line cut off by a loss or a stop must not reach whatever device is opened next;
  // a line not yet begun is still whole and goes out there.
  if (out_done_ > 0 && out_done_ < out_line_.size()) queue_.count_drop();
  if (out_done_ > 0) {
    out_line_.clear();
    out_done_ = 0;
  }
}

bool SerialLink::sleep_for(std::chrono::milliseconds wait, const std::stop_token& stop) {
  const MonotonicClock::time_point deadline = MonotonicClock::now() + wait;
  while (!stop.stop_requested()) {
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(deadline - MonotonicClock::now());
    if (left.count() <= 0) return true;
    // Capped so any configured max fits poll()'s int; the loop sleeps again for the rest.
    const auto timeout_ms =
        static_cast<int>(std::min<std::chrono::milliseconds::rep>(left.count(), 60'000));
    pollfd fd{wake_fd_.get(), POLLIN, 0};
    // A new line wakes this too; it just waits for the device like the rest of the queue.
    if (::poll(&fd, 1, timeout_ms) > 0) drain_wake();
  }
  return false;
}

void SerialLink::wake() noexcept {
  const std::uint64_t one = 1;
  // Can only fail with EAGAIN when the counter is already near 2⁶⁴: the loop is awake anyway.
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_.get(), &one, sizeof one);
}

void SerialLink::drain_wake() noexcept {
  std::uint64_t count = 0;
  [[maybe_unused]] const ssize_t n = ::read(wake_fd_.get(), &count, sizeof count);
}

void SerialLink::report(LinkStatus status) {
  state_.store(status.state);
  if (on_status_) on_status_(status);
}

}  // namespace plans::serial
