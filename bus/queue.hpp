// The bus: a bounded multi-producer queue into the one filter thread, and the reorder stage that
// puts slightly late measurements back in time order.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <queue>
#include <vector>

#include "bus/measurement.hpp"

namespace plans::bus {

// Bounded, many producers (the bridges' threads), one consumer. A full queue drops the new
// measurement and counts it: a producer never blocks on the filter.
class MeasurementQueue {
 public:
  explicit MeasurementQueue(std::size_t capacity);
  bool push(Measurement m);  // false when full (counted) or closed
  // Waits up to timeout for measurements and moves all that are queued into out (appending).
  // Returns false once the queue is closed and drained.
  bool pop_all(std::vector<Measurement>& out, std::chrono::milliseconds timeout);
  void close();
  std::uint64_t overflow() const;
  std::size_t depth() const;  // queued now, not yet taken by the consumer
  std::size_t capacity() const { return capacity_; }

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<Measurement> items_;  // a vector, swapped with the consumer's: no allocation per push
  std::uint64_t overflow_ = 0;
  bool closed_ = false;
};

// Holds measurements for `window` of bus time and releases them in time order (ties in arrival
// order). One that arrives older than what has already been released is rejected and counted.
class Reorderer {
 public:
  explicit Reorderer(std::chrono::microseconds window);
  void add(Measurement m);
  // Appends, in time order, every measurement older than the newest seen by more than the window.
  void release(std::vector<Measurement>& out);
  // Appends, in time order, everything at or before t (live: the clock has moved on even when no
  // newer measurement arrives); from then on a measurement older than t is late.
  void release_until(BusTime t, std::vector<Measurement>& out);
  // Appends everything held (end of a replay, shutdown).
  void flush(std::vector<Measurement>& out);
  std::uint64_t reordered() const { return reordered_; }
  std::uint64_t late() const { return late_; }
  std::size_t held() const { return heap_.size(); }

 private:
  struct Item {
    Measurement m;
    std::uint64_t seq;
  };
  struct Later {
    bool operator()(const Item& a, const Item& b) const {
      return a.m.time != b.m.time ? a.m.time > b.m.time : a.seq > b.seq;
    }
  };
  void pop_into(std::vector<Measurement>& out);

  std::chrono::microseconds window_;
  std::priority_queue<Item, std::vector<Item>, Later> heap_;
  std::uint64_t seq_ = 0;
  std::optional<BusTime> newest_, released_;
  std::uint64_t reordered_ = 0, late_ = 0;
};

}  // namespace plans::bus
