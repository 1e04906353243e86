#include "daemon/core/filter_thread.hpp"

namespace plans::daemon {

bus::BusTime bus_time_of(std::chrono::steady_clock::time_point t) {
  return bus::BusTime(std::chrono::duration_cast<std::chrono::microseconds>(t.time_since_epoch()));
}
bus::BusTime bus_now() { return bus_time_of(std::chrono::steady_clock::now()); }

FilterThread::FilterThread(CoreConfig config, const geomag::MagneticModel* model, const terrain::ElevationMap* map,
                           std::size_t queue_capacity, std::chrono::microseconds reorder_window,
                           bus::SnapshotPublisher& publisher, FilterCore::TrackSink on_track)
    : queue_(queue_capacity), window_(reorder_window), publisher_(publisher),
      core_(std::move(config), model, map, [this](auto s) { publisher_.publish(std::move(s)); },
            std::move(on_track)),
      reorder_(reorder_window) {
  // Until the receiver gives UTC, the system clock's idea of it at start (read once: a later jump of
  // the wall clock does not move the filter's times).
  const auto utc = std::chrono::system_clock::now();
  const auto mono = std::chrono::steady_clock::now();
  core_.set_utc_fallback(std::chrono::duration_cast<std::chrono::microseconds>(utc.time_since_epoch()) -
                         std::chrono::duration_cast<std::chrono::microseconds>(mono.time_since_epoch()));
}

FilterThread::~FilterThread() { stop(); }

void FilterThread::set_clock(Clock clock, std::optional<std::chrono::microseconds> utc_minus_bus) {
  clock_ = std::move(clock);
  if (utc_minus_bus) {
    core_.set_utc_fallback(*utc_minus_bus);
  } else {
    core_.clear_utc_fallback();
  }
}

void FilterThread::start() {
  if (thread_.joinable()) return;
  thread_ = std::jthread([this](std::stop_token s) { run(s); });
}

void FilterThread::stop() {
  queue_.close();
  if (thread_.joinable()) thread_.join();
}

FilterThread::StepStats FilterThread::step_stats() const {
  return {steps_.load(std::memory_order_relaxed), static_cast<double>(step_ns_total_.load(std::memory_order_relaxed)) * 1e-9,
          static_cast<double>(step_ns_max_.load(std::memory_order_relaxed)) * 1e-9};
}

void FilterThread::set_external(bus::External e) {
  std::lock_guard lock(external_mutex_);
  external_ = std::move(e);
}

bool FilterThread::enqueue(std::function<void(FilterCore&)> call) {
  std::lock_guard lock(calls_mutex_);
  if (calls_closed_) return false;
  calls_.push_back(std::move(call));
  return true;
}

void FilterThread::run_calls(bool last) {
  std::deque<std::function<void(FilterCore&)>> now;
  {
    std::lock_guard lock(calls_mutex_);
    now.swap(calls_);
    if (last) calls_closed_ = true;
  }
  for (auto& c : now) c(core_);
}

void FilterThread::run(std::stop_token stop) {
  std::vector<bus::Measurement> in, due;
  auto deliver = [&] {
    for (const auto& m : due) {
      const auto t0 = std::chrono::steady_clock::now();
      core_.take(m);
      const auto ns = static_cast<std::uint64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count());
      step_ns_total_.fetch_add(ns, std::memory_order_relaxed);
      if (ns > step_ns_max_.load(std::memory_order_relaxed)) step_ns_max_.store(ns, std::memory_order_relaxed);
      steps_.fetch_add(1, std::memory_order_relaxed);
    }
    delivered_ += due.size();
    due.clear();
    core_.set_bus_stats({delivered_, queue_.overflow(), reorder_.reordered(), reorder_.late()});
  };
  bool open = true;
  while (open && !stop.stop_requested()) {
    open = queue_.pop_all(in, std::chrono::milliseconds(50));
    bool external_changed = false;
    {
      std::lock_guard lock(external_mutex_);
      if (external_) {
        core_.set_external(std::move(*external_));
        external_.reset();
        external_changed = true;
      }
    }
    const auto published = publisher_.latest();
    for (auto& m : in) reorder_.add(std::move(m));
    in.clear();
    reorder_.release(due);
    // The clock moves on even when nothing arrives: what is older than the window is due now. One
    // reading of the clock for both, or a measurement stamped between two readings would be released
    // by the reorder stage after the core had already moved past it (and dropped uncounted).
    const bus::BusTime horizon = now() - window_;
    reorder_.release_until(horizon, due);
    deliver();
    run_calls(false);
    core_.advance(horizon);
    // Nothing published this round (the clock stands still: a held replay, or a round between two
    // measurements): the daemon's view still reaches /health (the replay's end, links, storage).
    if (external_changed && published && publisher_.latest() == published) {
      publisher_.publish(core_.with_external(*published));
    }
  }
  reorder_.flush(due);
  deliver();
  run_calls(true);
  core_.emit_state();
  final_ = core_.snapshot();
  publisher_.publish(final_);
}

}  // namespace plans::daemon
