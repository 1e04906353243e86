// systemd's service protocol (sd_notify): READY, STATUS lines, STOPPING and the watchdog. Outside
// systemd (no $NOTIFY_SOCKET) every call does nothing.
#pragma once

#include <chrono>
#include <optional>
#include <string_view>

namespace plans::daemon {

class Notifier {
 public:
  Notifier();
  bool active() const { return active_; }
  // The watchdog interval systemd asks for (WatchdogSec=), if any: ping at least twice as often.
  std::optional<std::chrono::microseconds> watchdog_interval() const { return watchdog_; }
  void ready(std::string_view status);
  void status(std::string_view status);
  void reloading();
  void stopping();
  void watchdog();

 private:
  void send(std::string_view state);
  bool active_ = false;
  std::optional<std::chrono::microseconds> watchdog_;
};

}  // namespace plans::daemon
