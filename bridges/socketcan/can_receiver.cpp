#include "bridges/socketcan/can_receiver.hpp"

#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <variant>

namespace plans::socketcan {
namespace {

// Frames still queued when the socket reports an error: the kernel reports the error first, but
// these were received before the loss and are delivered before the socket is closed.
constexpr std::size_t kDrainFrames = 1024;
// Starts the backoff's error messages, so they say which setting is wrong.
constexpr std::string_view kBackoffSetting = "CAN reopen backoff";

[[noreturn]] void fail_system(const char* what) {
  throw std::system_error(errno, std::generic_category(), std::string("CAN receiver: ") + what);
}

ReceiverStatus status_of(LinkState state) {
  ReceiverStatus status;
  status.state = state;
  return status;
}

std::uint32_t socket_drops(const Receipt& receipt) {
  if (const auto* f = std::get_if<ReceivedFrame>(&receipt)) return f->drops_total;
  if (const auto* r = std::get_if<Rejected>(&receipt)) return r->drops_total;
  return 0;
}

}  // namespace

std::string_view to_string(LinkState state) noexcept {
  switch (state) {
    case LinkState::stopped: return "stopped";
    case LinkState::up: return "up";
    case LinkState::down: return "down";
    case LinkState::reopening: return "reopening";
  }
  return "?";
}

void check_receiver_config(const ReceiverConfig& config) {
  check_socket_config(config.socket);
  io::check_backoff(config.backoff, kBackoffSetting);
  if (config.coalesce < std::chrono::milliseconds(0) || config.coalesce > kMaxCoalesce)
    throw std::invalid_argument("CAN receive coalescing wait is " + std::to_string(config.coalesce.count()) +
                                " ms; expected 0 (off) to " + std::to_string(kMaxCoalesce.count()) + " ms");
}

CanReceiver::CanReceiver(ReceiverConfig config, FrameHandler on_frame, StatusHandler on_status)
    : config_(std::move(config)), on_frame_(std::move(on_frame)), on_status_(std::move(on_status)) {
  check_receiver_config(config_);
  if (!on_frame_) throw std::invalid_argument("CAN receiver: a frame callback is required");
  wake_fd_.reset(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK));
  if (!wake_fd_) fail_system("eventfd");
  status_.interface = config_.socket.interface;
}

CanReceiver::~CanReceiver() { stop(); }

void CanReceiver::start() {
  if (thread_.joinable()) return;
  thread_ = std::jthread([this](std::stop_token stop) { run(std::move(stop)); });
}

void CanReceiver::stop() {
  if (!thread_.joinable()) return;
  thread_.request_stop();
  thread_.join();
}

void CanReceiver::run(std::stop_token stop) {
  if (running_.exchange(true)) throw std::logic_error("CAN receiver: run() is already running");
  struct Running {
    std::atomic<bool>& flag;
    ~Running() { flag = false; }
  } running{running_};

  io::UniqueFd epoll(::epoll_create1(EPOLL_CLOEXEC));
  if (!epoll) fail_system("epoll_create1");
  epoll_event wake_event{};
  wake_event.events = EPOLLIN;
  wake_event.data.fd = wake_fd_.get();
  if (::epoll_ctl(epoll.get(), EPOLL_CTL_ADD, wake_fd_.get(), &wake_event) != 0)
    fail_system("epoll_ctl(eventfd)");
  // The coalescing wait sleeps on the wake eventfd alone, so that queued frames do not end it.
  io::UniqueFd pause(::epoll_create1(EPOLL_CLOEXEC));
  if (!pause) fail_system("epoll_create1");
  if (::epoll_ctl(pause.get(), EPOLL_CTL_ADD, wake_fd_.get(), &wake_event) != 0)
    fail_system("epoll_ctl(eventfd)");
  drain_wake();  // a wake-up left over from an earlier stop
  const std::stop_callback on_stop(stop, [this] { wake(); });

  io::Backoff backoff(config_.backoff, kBackoffSetting);
  std::uint64_t attempt = 0;
  while (!stop.stop_requested()) {
    Loss loss;
    std::optional<CanSocket> socket;
    try {
      socket.emplace(config_.socket);
    } catch (const SocketError& e) {
      loss = {e.what(), e.code().value()};
    }
    if (socket) {
      ++connects_;
      attempt = 0;
      backoff.reset();
      socket_drops_ = 0;
      report(status_of(LinkState::up));
      std::optional<Loss> lost = serve(*socket, epoll.get(), pause.get(), stop);
      socket.reset();
      if (!lost) break;
      ++losses_;
      loss = std::move(*lost);
    }
    ++attempt;
    const std::chrono::milliseconds wait = backoff.next();
    ReceiverStatus down = status_of(LinkState::down);
    down.reason = loss.reason;
    down.error_number = loss.error_number;
    down.attempt = attempt;
    down.retry_in = wait;
    report(std::move(down));
    if (!sleep_for(wait, epoll.get(), stop)) break;
    ++reopens_;
    ReceiverStatus reopening = status_of(LinkState::reopening);
    reopening.attempt = attempt;
    report(std::move(reopening));
  }
  report(status_of(LinkState::stopped));
}

std::optional<CanReceiver::Loss> CanReceiver::serve(CanSocket& socket, int epoll_fd, int pause_fd,
                                                    const std::stop_token& stop) {
  epoll_event socket_event{};
  socket_event.events = EPOLLIN;  // EPOLLERR is always reported: ENETDOWN/ENODEV wake us too
  socket_event.data.fd = socket.fd();
  if (::epoll_ctl(epoll_fd, EPOLL_CTL_ADD, socket.fd(), &socket_event) != 0)
    fail_system("epoll_ctl(CAN socket)");
  struct Unwatch {
    int epoll_fd, fd;
    ~Unwatch() { ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, fd, nullptr); }
  } unwatch{epoll_fd, socket.fd()};

  const int coalesce_ms = static_cast<int>(config_.coalesce.count());
  while (!stop.stop_requested()) {
    epoll_event events[2];
    const int n = ::epoll_wait(epoll_fd, events, 2, -1);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail_system("epoll_wait");
    }
    for (int i = 0; i < n; ++i) {
      if (events[i].data.fd == wake_fd_.get()) {
        drain_wake();
        continue;
      }
      Read read = read_queued(socket, stop);
      // While frames keep coming, read them once per coalescing wait instead of at each arrival;
      // back to epoll_wait() once a read finds nothing.
      while (!read.loss && read.datagrams > 0 && coalesce_ms > 0 && !stop.stop_requested()) {
        epoll_event wake_event{};
        const int woken = ::epoll_wait(pause_fd, &wake_event, 1, coalesce_ms);
        if (woken < 0 && errno != EINTR) fail_system("epoll_wait");
        if (woken > 0) {
          drain_wake();
          break;  // a stop (the only thing that writes the eventfd)
        }
        read = read_queued(socket, stop);
      }
      if (read.loss) return read.loss;
    }
  }
  return std::nullopt;
}

CanReceiver::Read CanReceiver::read_queued(CanSocket& socket, const std::stop_token& stop) {
  // A full batch means more may be queued: read again at once, without a round through
  // epoll_wait(). A stop is seen between batches (the stop token, no system call needed).
  Read read;
  for (;;) {
    std::span<const Receipt> batch;
    try {
      batch = socket.receive_batch();
    } catch (const SocketError& e) {
      read.loss = Loss{e.what(), e.code().value()};
      drain(socket);
      return read;
    }
    for (const Receipt& receipt : batch) account(receipt);
    read.datagrams += batch.size();
    if (batch.size() < kReceiveBatchFrames || stop.stop_requested()) return read;
  }
}

void CanReceiver::drain(CanSocket& socket) {
  std::size_t drained = 0;
  while (drained < kDrainFrames) {
    std::span<const Receipt> batch;
    try {
      batch = socket.receive_batch();
    } catch (const SocketError&) {
      return;
    }
    if (batch.empty()) return;
    for (const Receipt& receipt : batch) account(receipt);
    drained += batch.size();
  }
}

void CanReceiver::account(const Receipt& receipt) {
  // Socket counts are cumulative per socket; modular subtraction keeps the delta right across
  // their 2^32 wrap, and socket_drops_ restarts at 0 with each new socket.
  const std::uint32_t now = socket_drops(receipt);
  drops_ += static_cast<std::uint32_t>(now - socket_drops_);
  socket_drops_ = now;

  if (const auto* frame = std::get_if<ReceivedFrame>(&receipt)) {
    ReceivedFrame delivered = *frame;
    delivered.drops_total = static_cast<std::uint32_t>(drops_.load());
    on_frame_(delivered);
    ++frames_;
    return;
  }
  if (const auto* rejected = std::get_if<Rejected>(&receipt)) {
    switch (rejected->reason) {
      case RejectReason::malformed: ++rejected_malformed_; break;
      case RejectReason::fd_frame: ++rejected_fd_; break;
      case RejectReason::error_frame: ++rejected_error_frame_; break;
    }
  }
}

bool CanReceiver::sleep_for(std::chrono::milliseconds wait, int epoll_fd, const std::stop_token& stop) {
  const MonotonicClock::time_point deadline = MonotonicClock::now() + wait;
  while (!stop.stop_requested()) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - MonotonicClock::now());
    if (left.count() <= 0) return true;
    epoll_event event{};
    const int n = ::epoll_wait(epoll_fd, &event, 1, static_cast<int>(left.count()));
    if (n < 0 && errno != EINTR) fail_system("epoll_wait");
    if (n > 0) drain_wake();
  }
  return false;
}

void CanReceiver::wake() noexcept {
  const std::uint64_t one = 1;
  if (::write(wake_fd_.get(), &one, sizeof one) < 0) {
    // EAGAIN only: the counter is already non-zero, so the loop will wake anyway.
  }
}

void CanReceiver::drain_wake() noexcept {
  std::uint64_t count = 0;
  if (::read(wake_fd_.get(), &count, sizeof count) < 0) {
    // EAGAIN: nothing to drain.
  }
}

void CanReceiver::report(ReceiverStatus status) {
  status.interface = config_.socket.interface;
  status.reopens = reopens_.load();
  {
    const std::lock_guard lock(status_mutex_);
    status_ = status;
  }
  if (on_status_) on_status_(status);
}

ReceiverStats CanReceiver::stats() const noexcept {
  ReceiverStats s;
  s.frames = frames_.load();
  s.drops = drops_.load();
  s.rejected_malformed = rejected_malformed_.load();
  s.rejected_fd = rejected_fd_.load();
  s.rejected_error_frame = rejected_error_frame_.load();
  s.connects = connects_.load();
  s.losses = losses_.load();
  s.reopens = reopens_.load();
  return s;
}

ReceiverStatus CanReceiver::status() const {
  const std::lock_guard lock(status_mutex_);
  return status_;
}

}  // namespace plans::socketcan
