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
  std::string line = "<" + std::to_string(static_cast<int>(l)) + ">";
  line += message;
  line += '\n';
  std::lock_guard lock(mutex_);
  *out_ << line << std::flush;
}

}  // namespace plans::daemon
