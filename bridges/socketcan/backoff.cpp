#include "bridges/socketcan/backoff.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace plans::socketcan {

void check_backoff(const BackoffConfig& config) {
  if (config.initial.count() <= 0)
    throw std::invalid_argument("CAN reopen backoff: initial wait is " +
                                std::to_string(config.initial.count()) + " ms; expected > 0 ms");
  if (config.max < config.initial)
    throw std::invalid_argument("CAN reopen backoff: max wait " + std::to_string(config.max.count()) +
                                " ms is below the initial wait " +
                                std::to_string(config.initial.count()) + " ms; expected max >= initial");
  if (!std::isfinite(config.multiplier) || config.multiplier < 1.0)
    throw std::invalid_argument("CAN reopen backoff: multiplier " + std::to_string(config.multiplier) +
                                " is not a finite number >= 1");
}

Backoff::Backoff(const BackoffConfig& config) : config_(config), current_(config.initial) {
  check_backoff(config_);
}

std::chrono::milliseconds Backoff::next() noexcept {
  const std::chrono::milliseconds wait = current_;
  // Computed in double and compared before converting back, so a long outage cannot overflow.
  const double grown = static_cast<double>(current_.count()) * config_.multiplier;
  current_ = grown >= static_cast<double>(config_.max.count())
                 ? config_.max
                 : std::chrono::milliseconds(static_cast<std::chrono::milliseconds::rep>(grown));
  return wait;
}

}  // namespace plans::socketcan
