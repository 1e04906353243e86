// A recorded session replayed at X × real time through the live threads (plansd --replay DIR
// --pace X): the session's virtual clock, which the filter thread runs on, and the feeder thread
// that hands each recorded line to the bus when that clock reaches it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "bus/snapshot.hpp"
#include "daemon/core/replay.hpp"

namespace plans::daemon {

// The session's virtual time: first + pace × the wall time since start(). It is held back to the
// feed: never past the next recorded line not yet fed (a feeder that overslept, on a busy machine,
// must not see its own lines released late and dropped by the reorder stage: every later line lies
// at most the reorder window before it, which is what the window allows), and after the last line
// it stops at the end (finish), so a held replay shows the session's final state. It never goes
// backwards, and never shows less than first + the reorder window: the filter thread's horizon (the
// clock − the window) starts at the first line, so a configured start position starts the filter at
// the session's first time, as the fast replay does, not a window before it. Any thread.
class PacedClock {
 public:
  using Wall = std::function<std::chrono::steady_clock::time_point()>;
  // pace: recorded seconds per wall second, > 0; window: the filter thread's reorder window.
  PacedClock(bus::BusTime first, double pace, std::chrono::microseconds window,
             Wall wall = std::chrono::steady_clock::now);
  void start();  // the wall time that `first` corresponds to is now
  bus::BusTime now() const;
  // The wall time at which bus time t is due (after start()).
  std::chrono::steady_clock::time_point due(bus::BusTime t) const;
  // The feeder's next line not yet fed lies at t.
  void pending(bus::BusTime t);
  // Every line is fed: the clock runs on to `end` and stops there.
  void finish(bus::BusTime end);
  double pace() const { return pace_; }

 private:
  const bus::BusTime first_;
  const double pace_;
  const bus::BusTime floor_;
  Wall wall_;
  mutable std::mutex mutex_;
  std::optional<std::chrono::steady_clock::time_point> started_;
  bus::BusTime cap_;
  mutable bus::BusTime last_;  // the latest time given: the clock never goes back
};

// The feeder thread: reads the session (SessionReader: the replay's parsing, merge and refusals),
// sleeps until each line is due on the clock and pushes its measurements. The counts so far are
// status() (for /health), the whole account result() once finished().
class PacedFeeder {
 public:
  using Push = std::function<void(bus::Measurement)>;
  // reader and clock must outlive the feeder; dir names the session in status().
  PacedFeeder(SessionReader& reader, PacedClock& clock, std::chrono::microseconds reorder_window, std::string dir,
              Push push);
  ~PacedFeeder();
  PacedFeeder(const PacedFeeder&) = delete;
  PacedFeeder& operator=(const PacedFeeder&) = delete;
  void start();  // starts the clock too
  void stop();   // at once, wherever it is
  bool finished() const;
  bus::ReplayStatus status() const;
  // The reader's account; wall_s the wall time from start() to the last line fed (or to now).
  ReplayResult result() const;

 private:
  void run(std::stop_token stop);

  SessionReader& reader_;
  PacedClock& clock_;
  std::chrono::microseconds window_;
  std::string dir_;
  Push push_;
  mutable std::mutex mutex_;  // the reader's counts, and finished_
  std::condition_variable_any wake_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point started_, finished_at_;
  std::jthread thread_;
};

}  // namespace plans::daemon
