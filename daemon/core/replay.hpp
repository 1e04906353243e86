// A recorded session (DIR/can.log in candump -l format, DIR/nmea.log with the same timestamp prefix)
// run through the same decoders, reorder stage and filter as live traffic, on the recording's own
// clock, as fast as the CPU allows. The same recording gives the same track, byte for byte.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "daemon/core/filter_core.hpp"
#include "daemon/core/ingest.hpp"

namespace plans::daemon {

struct ReplayOptions {
  std::filesystem::path dir;
  CoreConfig core;
  can::Layout layout;
  std::chrono::microseconds reorder_window{500000};
  const geomag::MagneticModel* model = nullptr;
  const terrain::ElevationMap* map = nullptr;
  FilterCore::TrackSink on_track;
  FilterCore::SnapshotSink on_snapshot;
  FilterCore::StateSink on_state;  // the full state every core.state_interval_s and at the end
  FilterCore::FixSink on_fix;      // every fix's outcome
  FilterCore::EventSink on_event;  // mode changes, DG resets, sensor faults and recoveries
  FilterCore::StepSink on_step;    // the smoother's record
};

struct ReplayResult {
  std::uint64_t can_lines = 0, nmea_lines = 0;
  std::vector<std::string> bad_lines;  // "can.log:12: ..." — unreadable lines, skipped
  std::uint64_t measurements = 0;
  double session_s = 0;  // recorded time from the first line to the last
  double wall_s = 0;
  std::shared_ptr<const bus::Snapshot> final_snapshot;
  can::CanStats can_stats;
  nmea::FramerCounters nmea_counters;
};

// Throws std::runtime_error naming the file when neither log can be opened.
ReplayResult replay(const ReplayOptions& options);

// One nmea.log line: "(seconds.micro) SENTENCE". nullopt if it has no valid prefix.
struct NmeaLogLine {
  bus::BusTime time;
  std::string sentence;
};
std::optional<NmeaLogLine> parse_nmea_log_line(std::string_view line);
std::string format_nmea_log_line(std::chrono::microseconds since_epoch, std::string_view sentence);

}  // namespace plans::daemon
