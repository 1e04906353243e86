#include "bridges/io/backoff.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace plans::io {
namespace {

// The shortest text that reads back as `value` ("0.5", "nan", "-inf"), not std::to_string's
// "0.500000".
std::string number_text(double value) {
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (error != std::errc{}) return std::to_string(value);
  return {buffer.data(), end};
}

std::string ms_text(std::chrono::milliseconds value) {
  return std::to_string(value.count()) + " ms";
}

}  // namespace

void check_backoff(const BackoffConfig& config, std::string_view what) {
  const std::string prefix = std::string(what) + ": ";
  if (config.initial.count() <= 0) {
    throw std::invalid_argument(prefix + "initial wait is " + ms_text(config.initial) +
                                "; expected > 0 ms");
  }
  if (config.max < config.initial) {
    throw std::invalid_argument(prefix + "max wait " + ms_text(config.max) +
                                " is below the initial wait " + ms_text(config.initial) +
                                "; expected max >= initial");
  }
  // `!(x >= 1)` also rejects NaN; +infinity is allowed (next() saturates it at max).
  if (!(config.multiplier >= 1.0)) {
    throw std::invalid_argument(prefix + "multiplier is " + number_text(config.multiplier) +
                                "; expected a number >= 1");
  }
}

Backoff::Backoff(const BackoffConfig& config, std::string_view what)
    : config_(config), current_(config.initial) {
  check_backoff(config_, what);
}

std::chrono::milliseconds Backoff::next() noexcept {
  const std::chrono::milliseconds wait = current_;
  // In double, compared before converting back, so a long outage or a huge multiplier saturates at
  // max instead of overflowing the integer count.
  const double grown_ms = std::round(static_cast<double>(current_.count()) * config_.multiplier);
  if (grown_ms >= static_cast<double>(config_.max.count())) {
    current_ = config_.max;
  } else {
    const auto grown =
        std::chrono::milliseconds(static_cast<std::chrono::milliseconds::rep>(grown_ms));
    // Rounding must not stall the growth of a small wait with a multiplier just above 1. A stalled
    // product is current_ itself, which is below max here, so 1 ms more never passes max.
    current_ = config_.multiplier > 1.0 && grown <= current_
                   ? current_ + std::chrono::milliseconds(1)
                   : grown;
  }
  return wait;
}

}  // namespace plans::io
