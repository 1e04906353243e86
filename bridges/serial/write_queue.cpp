#include "bridges/serial/write_queue.hpp"

#include <cassert>
#include <utility>

namespace plans::serial {

WriteQueue::WriteQueue(std::size_t capacity_lines) : capacity_(capacity_lines) {
  assert(capacity_lines >= 1);
}

bool WriteQueue::push(std::string line) {
  const std::lock_guard lock(mutex_);
  bool kept_all = true;
  if (lines_.size() >= capacity_) {
    lines_.pop_front();
    ++drops_;
    kept_all = false;
  }
  lines_.push_back(std::move(line));
  return kept_all;
}

std::optional<std::string> WriteQueue::pop() {
  const std::lock_guard lock(mutex_);
  if (lines_.empty()) return std::nullopt;
  std::string line = std::move(lines_.front());
  lines_.pop_front();
  return line;
}

std::size_t WriteQueue::size() const {
  const std::lock_guard lock(mutex_);
  return lines_.size();
}

std::uint64_t WriteQueue::drops() const {
  const std::lock_guard lock(mutex_);
  return drops_;
}

void WriteQueue::count_drop() {
  const std::lock_guard lock(mutex_);
  ++drops_;
}

}  // namespace plans::serial
