#include "daemon/core/systemd.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>
#include <cstdlib>
#include <string>

namespace plans::daemon {

Notifier::Notifier() {
  active_ = std::getenv("NOTIFY_SOCKET") != nullptr;
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) watchdog_ = std::chrono::microseconds(usec);
}

void Notifier::send(std::string_view state) {
  if (!active_) return;
  const std::string s(state);
  sd_notify(0, s.c_str());
}

void Notifier::ready(std::string_view status) { send("READY=1\nSTATUS=" + std::string(status)); }
void Notifier::status(std::string_view status) { send("STATUS=" + std::string(status)); }
void Notifier::reloading() { send("RELOADING=1"); }
void Notifier::stopping() { send("STOPPING=1"); }
void Notifier::watchdog() {
  if (watchdog_) send("WATCHDOG=1");  // only when systemd asked for it (WatchdogSec=)
}

}  // namespace plans::daemon
