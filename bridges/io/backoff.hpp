// How long a bridge waits before it tries to reopen a device that went away: the CAN receiver a
// socket whose interface went down or disappeared, the serial link a tty that was unplugged.
#pragma once

#include <chrono>
#include <string_view>

namespace plans::io {

struct BackoffConfig {
  std::chrono::milliseconds initial{100};  // the first wait after a loss or a failed open, > 0
  std::chrono::milliseconds max{5000};     // waits never grow beyond this, >= initial
  // Each failed attempt multiplies the wait: >= 1 (1 keeps it constant; +infinity goes straight to
  // max after the first wait); NaN is rejected.
  double multiplier = 2.0;
};

// Throws std::invalid_argument naming the field, its value and the expected range. `what` names the
// setting for the user and starts the message, e.g. "CAN reopen backoff" or "serial backoff":
// "serial backoff: max wait 50 ms is below the initial wait 100 ms; expected max >= initial".
void check_backoff(const BackoffConfig& config, std::string_view what);

// Exponential backoff without jitter (one reopen loop per device, i.e. per CAN interface or serial
// link: there is no herd of clients to spread out, and deterministic waits keep tests and logs
// readable): initial, initial·m, initial·m², ..., capped at max, until reset(). Each product is
// rounded to the millisecond, and with m > 1 a wait always grows by at least 1 ms, so a small wait
// with a multiplier just above 1 still reaches max.
class Backoff {
 public:
  // Validates with check_backoff(config, what).
  Backoff(const BackoffConfig& config, std::string_view what);

  // The wait before the next attempt; advances the sequence.
  [[nodiscard]] std::chrono::milliseconds next() noexcept;
  // The wait next() would return, without advancing.
  [[nodiscard]] std::chrono::milliseconds peek() const noexcept { return current_; }
  // Back to `initial`, once the device is really back; the caller decides when that is (the CAN
  // receiver once a socket is open again, the serial link once a reopened device delivered bytes).
  void reset() noexcept { current_ = config_.initial; }

 private:
  BackoffConfig config_;
  std::chrono::milliseconds current_;
};

}  // namespace plans::io
