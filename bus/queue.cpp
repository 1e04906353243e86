#include "bus/queue.hpp"

#include <stdexcept>
#include <string>

namespace plans::bus {

MeasurementQueue::MeasurementQueue(std::size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("bus queue capacity must be at least 1");
}

bool MeasurementQueue::push(Measurement m) {
  bool was_empty = false;
  {
    std::lock_guard lock(mutex_);
    if (closed_) return false;
    if (items_.size() >= capacity_) {
      ++overflow_;
      return false;
    }
    was_empty = items_.empty();
    items_.push_back(std::move(m));
  }
  // The consumer only waits on an empty queue: waking it once, when it stops being empty, is
  // enough, and saves a system call per measurement on a busy bus.
  if (was_empty) ready_.notify_one();
  return true;
}

bool MeasurementQueue::pop_all(std::vector<Measurement>& out, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [&] { return !items_.empty() || closed_; });
  if (out.empty()) {
    // The two buffers trade places: in steady state neither side allocates.
    std::swap(out, items_);
  } else {
    for (auto& m : items_) out.push_back(std::move(m));
    items_.clear();
  }
  return !closed_;
}

void MeasurementQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

std::size_t MeasurementQueue::depth() const {
  std::lock_guard lock(mutex_);
  return items_.size();
}

std::uint64_t MeasurementQueue::overflow() const {
  std::lock_guard lock(mutex_);
  return overflow_;
}

Reorderer::Reorderer(std::chrono::microseconds window) : window_(window) {
  if (window.count() < 0) throw std::invalid_argument("reorder window must not be negative");
}

void Reorderer::add(Measurement m) {
  if (released_ && m.time < *released_) {
    ++late_;
    return;
  }
  if (newest_ && m.time < *newest_) ++reordered_;
  if (!newest_ || m.time > *newest_) newest_ = m.time;
  heap_.push({std::move(m), seq_++});
}

void Reorderer::pop_into(std::vector<Measurement>& out) {
  // priority_queue::top is const: the item is copied out (a measurement is small).
  Item item = heap_.top();
  heap_.pop();
  released_ = item.m.time;
  out.push_back(std::move(item.m));
}

void Reorderer::release(std::vector<Measurement>& out) {
  if (!newest_) return;
  const BusTime due = *newest_ - window_;
  while (!heap_.empty() && heap_.top().m.time <= due) pop_into(out);
}

void Reorderer::release_until(BusTime t, std::vector<Measurement>& out) {
  while (!heap_.empty() && heap_.top().m.time <= t) pop_into(out);
  // Time itself has been released up to t: anything older that arrives now is late.
  if (!released_ || *released_ < t) released_ = t;
}

void Reorderer::flush(std::vector<Measurement>& out) {
  while (!heap_.empty()) pop_into(out);
}

}  // namespace plans::bus
