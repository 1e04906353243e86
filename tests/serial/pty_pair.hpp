// Test fixtures for the serial tests: a real pseudo-terminal (the test plays the receiver on the
// master side, the code under test opens the slave path) and a recorder for the link's callbacks
// that tests wait on with generous timeouts instead of fixed sleeps.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

#include "bridges/serial/serial_link.hpp"
#include "bridges/io/unique_fd.hpp"

namespace plans::serial::testing {

// Long enough for a loaded 2-core machine under ASan; conditions normally hold within milliseconds.
inline constexpr std::chrono::seconds kTimeout{5};

[[noreturn]] inline void throw_errno(const char* what) {
  throw std::system_error(errno, std::system_category(), what);
}

class PtyPair {
 public:
  // raw = true starts the slave in raw mode, so bytes the test writes can never be echoed or
  // translated by the default cooked mode before the code under test configures the port.
  explicit PtyPair(bool raw = true) {
    termios tio{};
    ::cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    int master = -1;
    int slave = -1;
    std::array<char, 128> name{};
    if (::openpty(&master, &slave, name.data(), raw ? &tio : nullptr, nullptr) != 0) {
      throw_errno("openpty");
    }
    master_.reset(master);
    slave_.reset(slave);
    slave_path_ = name.data();
    const int flags = ::fcntl(master, F_GETFL);
    if (flags < 0 || ::fcntl(master, F_SETFL, flags | O_NONBLOCK) != 0) throw_errno("fcntl");
  }

  [[nodiscard]] int master() const { return master_.get(); }
  // The test's own slave descriptor, kept open so the pty persists and for tcgetattr().
  [[nodiscard]] int slave() const { return slave_.get(); }
  [[nodiscard]] const std::string& slave_path() const { return slave_path_; }

  // Writes all of `bytes` to the master, waiting while the slave's input buffer is full.
  void write_master(std::span<const std::byte> bytes) const {
    const auto deadline = std::chrono::steady_clock::now() + kTimeout;
    while (!bytes.empty()) {
      const ssize_t n = ::write(master_.get(), bytes.data(), bytes.size());
      if (n > 0) {
        bytes = bytes.subspan(static_cast<std::size_t>(n));
        continue;
      }
      if (n < 0 && errno != EAGAIN && errno != EINTR) throw_errno("write to pty master");
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("pty master full");
      pollfd fd{master_.get(), POLLOUT, 0};
      ::poll(&fd, 1, 50);
    }
  }
  void write_master(std::string_view text) const { write_master(std::as_bytes(std::span(text))); }

  // Reads whatever the master has within `wait` (what the code under test wrote to the slave).
  [[nodiscard]] std::string read_master_for(std::chrono::milliseconds wait) const {
    std::string out;
    const auto deadline = std::chrono::steady_clock::now() + wait;
    for (;;) {
      std::array<char, 4096> buffer{};
      const ssize_t n = ::read(master_.get(), buffer.data(), buffer.size());
      if (n > 0) {
        out.append(buffer.data(), static_cast<std::size_t>(n));
        continue;
      }
      if (std::chrono::steady_clock::now() > deadline) return out;
      pollfd fd{master_.get(), POLLIN, 0};
      ::poll(&fd, 1, 20);
    }
  }

  // Reads from the master until `done(text so far)` holds or the timeout passes.
  [[nodiscard]] std::string read_master_until(const std::function<bool(const std::string&)>& done,
                                              std::chrono::milliseconds timeout = kTimeout) const {
    std::string out;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done(out) && std::chrono::steady_clock::now() < deadline) {
      std::array<char, 4096> buffer{};
      const ssize_t n = ::read(master_.get(), buffer.data(), buffer.size());
      if (n > 0) {
        out.append(buffer.data(), static_cast<std::size_t>(n));
      } else {
        pollfd fd{master_.get(), POLLIN, 0};
        ::poll(&fd, 1, 20);
      }
    }
    return out;
  }

  // What unplugging looks like from the slave side: the master goes away, every open slave fd is
  // hung up, and the kernel removes the /dev/pts node (its number may soon belong to a new pty).
  void hang_up() {
    slave_.reset();
    master_.reset();
  }

 private:
  io::UniqueFd master_;
  io::UniqueFd slave_;
  std::string slave_path_;
};

// Collects what a SerialLink reports; tests wait on it through a condition variable.
class Recorder {
 public:
  BytesHandler bytes_handler() {
    return [this](std::span<const std::byte> bytes, MonotonicClock::time_point received) {
      const std::lock_guard lock(mutex_);
      for (const std::byte b : bytes) bytes_.push_back(static_cast<char>(b));
      chunk_sizes_.push_back(bytes.size());
      times_.push_back(received);
      changed_.notify_all();
    };
  }
  StatusHandler status_handler() {
    return [this](const LinkStatus& status) {
      const std::lock_guard lock(mutex_);
      statuses_.push_back(status);
      changed_.notify_all();
    };
  }

  // Each wait returns false on timeout.
  bool wait_bytes(std::size_t n) {
    return wait([this, n] { return bytes_.size() >= n; });
  }
  // Waits for the n-th (1-based) report of `state`.
  bool wait_state(LinkState state, std::size_t n = 1) {
    return wait([this, state, n] { return count_locked(state) >= n; });
  }
  // Waits until pred(every status so far) holds.
  bool wait_statuses(const std::function<bool(const std::vector<LinkStatus>&)>& pred) {
    return wait([this, &pred] { return pred(statuses_); });
  }

  std::string bytes() const {
    const std::lock_guard lock(mutex_);
    return bytes_;
  }
  std::vector<std::size_t> chunk_sizes() const {
    const std::lock_guard lock(mutex_);
    return chunk_sizes_;
  }
  std::vector<MonotonicClock::time_point> times() const {
    const std::lock_guard lock(mutex_);
    return times_;
  }
  std::vector<LinkStatus> statuses() const {
    const std::lock_guard lock(mutex_);
    return statuses_;
  }
  std::size_t count(LinkState state) const {
    const std::lock_guard lock(mutex_);
    return count_locked(state);
  }

 private:
  // pred runs with the lock held.
  bool wait(const std::function<bool()>& pred) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, kTimeout, pred);
  }
  std::size_t count_locked(LinkState state) const {
    std::size_t n = 0;
    for (const LinkStatus& s : statuses_) n += s.state == state ? 1 : 0;
    return n;
  }

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string bytes_;
  std::vector<std::size_t> chunk_sizes_;
  std::vector<MonotonicClock::time_point> times_;
  std::vector<LinkStatus> statuses_;
};

// Polls `pred` (for state only readable by polling, such as link stats) until it holds.
inline bool eventually(const std::function<bool()>& pred,
                       std::chrono::milliseconds timeout = kTimeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace plans::serial::testing
