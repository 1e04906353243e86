// plansd's log: lines on stderr with syslog priority prefixes ("<6>…"), which journald turns into
// levels (sd-daemon(3)). Thread-safe; no global instance — whoever logs is handed the Logger.
#pragma once

#include <atomic>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

namespace plans::daemon {

enum class Level { err = 3, warning = 4, notice = 5, info = 6, debug = 7 };
// "err", "warning", "notice", "info", "debug"; nullopt for anything else.
std::optional<Level> parse_level(std::string_view name);
std::string_view name(Level level);

class Logger {
 public:
  explicit Logger(std::ostream& out, Level threshold = Level::info) : out_(&out), threshold_(threshold) {}
  // Any thread (SIGHUP changes it while the bridges log).
  void set_threshold(Level l) { threshold_.store(l, std::memory_order_relaxed); }
  Level threshold() const { return threshold_.load(std::memory_order_relaxed); }
  bool enabled(Level l) const { return static_cast<int>(l) <= static_cast<int>(threshold()); }
  void log(Level l, std::string_view message);
  void err(std::string_view m) { log(Level::err, m); }
  void warning(std::string_view m) { log(Level::warning, m); }
  void notice(std::string_view m) { log(Level::notice, m); }
  void info(std::string_view m) { log(Level::info, m); }
  void debug(std::string_view m) { log(Level::debug, m); }

 private:
  std::mutex mutex_;
  std::ostream* out_;
  std::atomic<Level> threshold_;
};

}  // namespace plans::daemon
