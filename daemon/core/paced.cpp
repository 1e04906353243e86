#include "daemon/core/paced.hpp"

#include <algorithm>
#include <cmath>

namespace plans::daemon {

PacedClock::PacedClock(bus::BusTime first, double pace, std::chrono::microseconds window, Wall wall)
    : first_(first), pace_(pace), floor_(first + window), wall_(std::move(wall)), cap_(first), last_(floor_) {}

void PacedClock::start() {
  std::lock_guard lock(mutex_);
  started_ = wall_();
}

bus::BusTime PacedClock::now() const {
  std::lock_guard lock(mutex_);
  bus::BusTime paced = first_;
  if (started_) {
    const double elapsed_s = std::chrono::duration<double>(wall_() - *started_).count();
    paced = first_ + std::chrono::microseconds(std::llround(elapsed_s * pace_ * 1e6));
  }
  last_ = std::max(last_, std::max(floor_, std::min(paced, cap_)));
  return last_;
}

std::chrono::steady_clock::time_point PacedClock::due(bus::BusTime t) const {
  std::lock_guard lock(mutex_);
  const double after_s = bus::seconds(t) - bus::seconds(first_);
  return started_.value_or(wall_()) +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(after_s / pace_));
}

void PacedClock::pending(bus::BusTime t) {
  std::lock_guard lock(mutex_);
  cap_ = t;
}

void PacedClock::finish(bus::BusTime end) {
  std::lock_guard lock(mutex_);
  cap_ = end;
}

PacedFeeder::PacedFeeder(SessionReader& reader, PacedClock& clock, std::chrono::microseconds reorder_window,
                         std::string dir, Push push)
    : reader_(reader), clock_(clock), window_(reorder_window), dir_(std::move(dir)), push_(std::move(push)) {}

PacedFeeder::~PacedFeeder() { stop(); }

void PacedFeeder::start() {
  if (thread_.joinable()) return;
  clock_.start();
  started_ = std::chrono::steady_clock::now();
  thread_ = std::jthread([this](std::stop_token s) { run(s); });
}

void PacedFeeder::stop() {
  if (!thread_.joinable()) return;
  thread_.request_stop();
  thread_.join();
}

bool PacedFeeder::finished() const {
  std::lock_guard lock(mutex_);
  return finished_;
}

bus::ReplayStatus PacedFeeder::status() const {
  std::lock_guard lock(mutex_);
  bus::ReplayStatus s;
  s.dir = dir_;
  s.pace = clock_.pace();
  s.finished = finished_;
  const auto& r = reader_.result();
  s.session_s = r.session_s;
  s.files = r.findings;
  return s;
}

ReplayResult PacedFeeder::result() const {
  std::lock_guard lock(mutex_);
  ReplayResult r = reader_.result();
  r.wall_s = std::chrono::duration<double>((finished_ ? finished_at_ : std::chrono::steady_clock::now()) - started_).count();
  return r;
}

void PacedFeeder::run(std::stop_token stop) {
  std::vector<bus::Measurement> decoded;
  std::unique_lock lock(mutex_);
  for (;;) {
    const auto t = reader_.peek();
    if (!t) break;
    clock_.pending(*t);
    // Asleep without the lock: status() reads the counts meanwhile. Nothing notifies: only the
    // deadline or a stop ends the wait.
    wake_.wait_until(lock, stop, clock_.due(*t), [] { return false; });
    if (stop.stop_requested()) return;
    reader_.next(decoded);
    for (auto& m : decoded) push_(std::move(m));
    decoded.clear();
  }
  // What is held in the reorder stage is released once the clock is a window past the last line.
  const auto last = reader_.last();
  clock_.finish(last ? *last + window_ : clock_.now());
  finished_at_ = std::chrono::steady_clock::now();
  finished_ = true;
}

}  // namespace plans::daemon
