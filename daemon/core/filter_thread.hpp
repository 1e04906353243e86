// The one filter thread: it drains the bus queue, puts measurements in time order and runs the
// FilterCore on them, publishing each snapshot. Live, and in plansd's paced replay (the fast replay
// runs the core directly).
//
// The bus clock live is CLOCK_MONOTONIC (steady_clock): a wall-clock jump changes nothing here. A
// paced replay injects the session's virtual clock (set_clock).
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <mutex>
#include <thread>
#include <tuple>

#include "bus/queue.hpp"
#include "daemon/core/filter_core.hpp"

namespace plans::daemon {

bus::BusTime bus_time_of(std::chrono::steady_clock::time_point t);
bus::BusTime bus_now();

class FilterThread {
 public:
  FilterThread(CoreConfig config, const geomag::MagneticModel* model, const terrain::ElevationMap* map,
               std::size_t queue_capacity, std::chrono::microseconds reorder_window,
               bus::SnapshotPublisher& publisher, FilterCore::TrackSink on_track = {});
  ~FilterThread();
  FilterThread(const FilterThread&) = delete;
  FilterThread& operator=(const FilterThread&) = delete;

  // Before start(): where the full state goes (every state_interval_s and at stop).
  void set_state_sink(FilterCore::StateSink sink) { core_.set_state_sink(std::move(sink)); }
  // Before start(): where every fix's outcome and the filter's events go (on the filter thread).
  void set_fix_sink(FilterCore::FixSink sink) { core_.set_fix_sink(std::move(sink)); }
  void set_event_sink(FilterCore::EventSink sink) { core_.set_event_sink(std::move(sink)); }
  void set_step_sink(FilterCore::StepSink sink) { core_.set_step_sink(std::move(sink)); }
  // Before start(): the bus clock the reorder window and the filter's advance run on, and UTC − bus
  // time until the receiver gives UTC (nullopt: none, times stay null until then). Default: bus_now()
  // and the system clock's idea of UTC at construction.
  using Clock = std::function<bus::BusTime()>;
  void set_clock(Clock clock, std::optional<std::chrono::microseconds> utc_minus_bus);
  // Any thread: the bus time now on the filter's clock (for a command that needs "now").
  bus::BusTime now() const { return clock_ ? clock_() : bus_now(); }
  // Any thread: health from outside the filter (storage, links), taken by the filter at its next round.
  void set_external(bus::External e);
  // Producers push here (any thread). Never blocks; a full queue counts the drop.
  bus::MeasurementQueue& queue() { return queue_; }
  void start();
  // Closes the queue, fuses what is left, publishes the final snapshot and joins.
  void stop();
  std::shared_ptr<const bus::Snapshot> final_snapshot() const { return final_; }
  // Any thread: runs f(core) on the filter thread, between two rounds of fusion (within ~50 ms),
  // and gives its result (or its exception) through the future. This is how operator commands
  // (a manual fix, a mode, a calibration drive) reach the filter without a lock on it. Once the
  // thread has stopped, the future holds std::runtime_error "the filter has stopped".
  template <class F>
  auto call(F f) -> std::future<std::invoke_result_t<F, FilterCore&>> {
    using R = std::invoke_result_t<F, FilterCore&>;
    auto task = std::make_shared<std::packaged_task<R(FilterCore&)>>(std::move(f));
    auto future = task->get_future();
    if (!enqueue([task](FilterCore& core) { (*task)(core); })) {
      std::promise<R> refused;
      refused.set_exception(std::make_exception_ptr(std::runtime_error("the filter has stopped")));
      return refused.get_future();
    }
    return future;
  }
  // Any thread: the time the filter spent fusing measurements (FilterCore::take), for /metrics.
  struct StepStats {
    std::uint64_t steps = 0;     // measurements fused
    double seconds_total = 0;    // wall time in take(), summed
    double seconds_max = 0;      // the longest single take()
  };
  StepStats step_stats() const;

 private:
  void run(std::stop_token stop);
  // Queues a call; false once the thread has stopped taking them. Every call queued is run, the
  // last ones as the thread ends.
  bool enqueue(std::function<void(FilterCore&)> call);
  void run_calls(bool last);

  std::mutex calls_mutex_;
  std::deque<std::function<void(FilterCore&)>> calls_;
  bool calls_closed_ = false;

  bus::MeasurementQueue queue_;
  std::chrono::microseconds window_;
  Clock clock_;  // empty: bus_now()
  bus::SnapshotPublisher& publisher_;
  FilterCore core_;
  bus::Reorderer reorder_;
  std::uint64_t delivered_ = 0;
  std::atomic<std::uint64_t> step_ns_total_{0}, step_ns_max_{0}, steps_{0};
  std::shared_ptr<const bus::Snapshot> final_;
  std::mutex external_mutex_;
  std::optional<bus::External> external_;
  std::jthread thread_;
};

}  // namespace plans::daemon
