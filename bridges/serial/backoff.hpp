// How long the serial link waits before it tries to reopen a device that went away.
#pragma once

#include <chrono>

namespace plans::serial {

struct BackoffConfig {
  std::chrono::milliseconds initial{100};  // the first wait after a loss, > 0
  std::chrono::milliseconds max{5000};     // waits never grow beyond this, >= initial
  double multiplier = 2.0;                 // each failed attempt multiplies the wait, >= 1
};

// Throws std::invalid_argument naming the field and the expected range.
void check_backoff(const BackoffConfig& config);

// Exponential backoff without jitter (one receiver per link: there is no thundering herd to break
// up, and deterministic waits keep tests and logs readable): initial, initial·m, initial·m², ...,
// capped at max, until reset().
class Backoff {
 public:
  explicit Backoff(const BackoffConfig& config);  // validates with check_backoff()

  // The wait before the next attempt; advances the sequence.
  [[nodiscard]] std::chrono::milliseconds next() noexcept;
  // The wait next() would return, without advancing.
  [[nodiscard]] std::chrono::milliseconds peek() const noexcept { return current_; }
  // Back to `initial`, once the device has proved it is really back.
  void reset() noexcept { current_ = config_.initial; }

 private:
  BackoffConfig config_;
  std::chrono::milliseconds current_;
};

}  // namespace plans::serial
