// The lines waiting to go out on the serial port, shared between the threads that produce them (the
// filter's once-a-second aiding sentence) and the link thread that writes them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

namespace plans::serial {

// A bounded, thread-safe FIFO of whole lines. When full, push() drops the OLDEST waiting line: the
// queue only fills while the receiver is stalled or unplugged, and then the newest aiding data is
// the one worth sending when it comes back. Drops are counted.
class WriteQueue {
 public:
  // capacity_lines >= 1 (asserted: the link validates the configured value).
  explicit WriteQueue(std::size_t capacity_lines);

  // Appends `line`. Returns false when the queue was full and the oldest line was dropped for it.
  bool push(std::string line);
  // Removes and returns the oldest line, or nothing when empty.
  [[nodiscard]] std::optional<std::string> pop();

  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] std::uint64_t drops() const;
  // Counts a line that left the queue but was not written in full (the link lost the device in the
  // middle of it), so every line pushed ends up either written or in drops().
  void count_drop();

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<std::string> lines_;
  std::uint64_t drops_ = 0;
};

}  // namespace plans::serial
