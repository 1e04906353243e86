// plansd --record DIR: the raw traffic as it arrives, for a later --replay. can.log in candump -l
// format (kernel receive time), nmea.log with the same "(seconds.micro) " prefix (receive time).
// Thread-safe: the CAN and serial threads write concurrently. Lines are flushed as written, so a
// crash loses at most the line being written; SIGHUP reopens the files (after logrotate).
#pragma once

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <string_view>

#include "bridges/can/raw_frame.hpp"

namespace plans::daemon {

class SessionRecorder {
 public:
  // Creates dir if needed and opens both files for appending. Throws std::runtime_error naming the
  // path when it cannot.
  explicit SessionRecorder(std::filesystem::path dir, std::string can_interface = "can0");
  void can(std::chrono::microseconds utc_since_epoch, const can::RawFrame& frame);
  void nmea(std::chrono::microseconds utc_since_epoch, std::string_view sentence);
  void reopen();
  // Records into another directory from now on (SIGHUP with a changed [record] dir). If it cannot be
  // opened, throws std::runtime_error naming the path and keeps recording where it did.
  void move_to(std::filesystem::path dir);
  std::filesystem::path dir() const;

 private:
  void open();
  std::filesystem::path dir_;
  std::string interface_;
  mutable std::mutex mutex_;
  std::ofstream can_, nmea_;
};

}  // namespace plans::daemon
