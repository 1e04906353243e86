#include "bridges/serial/backoff.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace plans::serial {

void check_backoff(const BackoffConfig& config) {
  if (config.initial.count() <= 0) {
    throw std::invalid_argument("serial backoff initial must be > 0 ms, got " +
                                std::to_string(config.initial.count()) + " ms");
  }
  if (config.max < config.initial) {
    throw std::invalid_argument("serial backoff max (" + std::to_string(config.max.count()) +
                                " ms) must be >= initial (" +
                                std::to_string(config.initial.count()) + " ms)");
  }
  // `!(x >= 1)` also rejects NaN.
  if (!(config.multiplier >= 1.0)) {
    throw std::invalid_argument("serial backoff multiplier must be >= 1, got " +
                                std::to_string(config.multiplier));
  }
}

Backoff::Backoff(const BackoffConfig& config) : config_(config), current_(config.initial) {
  check_backoff(config);
}

std::chrono::milliseconds Backoff::next() noexcept {
  const std::chrono::milliseconds wait = current_;
  // In double so a huge multiplier saturates at max instead of overflowing the integer count.
  const double grown_ms = std::round(static_cast<double>(current_.count()) * config_.multiplier);
  if (grown_ms >= static_cast<double>(config_.max.count())) {
    current_ = config_.max;
  } else {
    const auto grown =
        std::chrono::milliseconds(static_cast<std::chrono::milliseconds::rep>(grown_ms));
    // Rounding must not stall the growth of a small wait with a multiplier just above 1.
    current_ = config_.multiplier > 1.0 && grown <= current_
                   ? current_ + std::chrono::milliseconds(1)
                   : grown;
  }
  return wait;
}

}  // namespace plans::serial
