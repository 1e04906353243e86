#include "daemon/core/recorder.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "bridges/can/candump_log.hpp"
#include "daemon/core/replay.hpp"

namespace plans::daemon {

SessionRecorder::SessionRecorder(std::filesystem::path dir, std::string can_interface)
    : dir_(std::move(dir)), interface_(std::move(can_interface)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("record: cannot create " + dir_.string() + ": " + ec.message());
  open();
}

void SessionRecorder::open() {
  for (auto [file, name] : {std::pair{&can_, "can.log"}, std::pair{&nmea_, "nmea.log"}}) {
    file->close();
    file->clear();
    file->open(dir_ / name, std::ios::app);
    if (!*file) {
      throw std::runtime_error("record: cannot open " + (dir_ / name).string() + ": " + std::strerror(errno));
    }
  }
}

void SessionRecorder::can(std::chrono::microseconds utc, const can::RawFrame& frame) {
  can::LogRecord r;
  r.time = can::LogTime(utc);
  r.interface = interface_;
  r.frame = frame;
  const std::string line = can::format_candump_line(r);
  std::lock_guard lock(mutex_);
  can_ << line << '\n' << std::flush;
}

void SessionRecorder::nmea(std::chrono::microseconds utc, std::string_view sentence) {
  const std::string line = format_nmea_log_line(utc, sentence);
  std::lock_guard lock(mutex_);
  nmea_ << line << '\n' << std::flush;
}

void SessionRecorder::reopen() {
  std::lock_guard lock(mutex_);
  open();
}

void SessionRecorder::move_to(std::filesystem::path dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("record: cannot create " + dir.string() + ": " + ec.message());
  std::ofstream can_file(dir / "can.log", std::ios::app), nmea_file(dir / "nmea.log", std::ios::app);
  for (auto [file, name] : {std::pair{&can_file, "can.log"}, std::pair{&nmea_file, "nmea.log"}}) {
    if (!*file) throw std::runtime_error("record: cannot open " + (dir / name).string() + ": " + std::strerror(errno));
  }
  std::lock_guard lock(mutex_);
  can_ = std::move(can_file);
  nmea_ = std::move(nmea_file);
  dir_ = std::move(dir);
}

std::filesystem::path SessionRecorder::dir() const {
  std::lock_guard lock(mutex_);
  return dir_;
}

}  // namespace plans::daemon
