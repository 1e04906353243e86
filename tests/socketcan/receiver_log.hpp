// Test helpers: what a CanReceiver reported, collected from its thread and waited on from the test.
#pragma once

#include "bridges/socketcan/can_receiver.hpp"

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <utility>
#include <vector>

namespace plans::socketcan::testing {

// Records values of T with the monotonic time they arrived; callable as the receiver's callback.
template <typename T>
class Log {
 public:
  struct Entry {
    T value;
    MonotonicClock::time_point when;
  };
  using Entries = std::vector<Entry>;

  void operator()(const T& value) {
    const std::lock_guard lock(mutex_);
    entries_.push_back({value, MonotonicClock::now()});
    changed_.notify_all();
  }
  // Waits until `done(entries)` holds; false after `timeout`.
  bool wait(const std::function<bool(const Entries&)>& done, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return done(entries_); });
  }
  Entries entries() {
    const std::lock_guard lock(mutex_);
    return entries_;
  }
  std::size_t size() {
    const std::lock_guard lock(mutex_);
    return entries_.size();
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  Entries entries_;
};

using StatusLog = Log<ReceiverStatus>;
using FrameLog = Log<ReceivedFrame>;

inline std::size_t count_state(const StatusLog::Entries& entries, LinkState state) {
  std::size_t n = 0;
  for (const auto& e : entries) n += e.value.state == state ? 1 : 0;
  return n;
}

// A predicate for StatusLog::wait: at least `n` reports of `state`.
inline std::function<bool(const StatusLog::Entries&)> reached(LinkState state, std::size_t n = 1) {
  return [state, n](const StatusLog::Entries& e) { return count_state(e, state) >= n; };
}

}  // namespace plans::socketcan::testing
