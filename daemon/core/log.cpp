#include "daemon/core/log.hpp"

namespace plans::daemon {

std::optional<Level> parse_level(std::string_view n) {
  for (Level l : {Level::err, Level::warning, Level::notice, Level::info, Level::debug}) {
    if (n == name(l)) return l;
  }
  return std::nullopt;
}

std::string_view name(Level l) {
  switch (l) {
    case Level::err: return "err";
    case Level::warning: return "warning";
    case Level::notice: return "notice";
    case Level::info: return "info";
    case Level::debug: return "debug";
  }
  return "?";
}

void Logger::log(Level l, std::string_view message) {
  if (!enabled(l)) return;
  // Every line of a multi-line message carries the prefix, so journald gives each its level.
  const std::string prefix = "<" + std::to_string(static_cast<int>(l)) + ">";
  while (!message.empty() && message.back() == '\n') message.remove_suffix(1);
  std::string text;
  for (std::size_t start = 0;;) {
    const std::size_t end = message.find('\n', start);
    text += prefix;
    text += message.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    text += '\n';
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  std::lock_guard lock(mutex_);
  *out_ << text << std::flush;
}

}  // namespace plans::daemon
