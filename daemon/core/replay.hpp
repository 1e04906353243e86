// A recorded session (DIR/can.log in candump -l format, DIR/nmea.log with the same timestamp prefix)
// run through the same decoders, reorder stage and filter as live traffic, on the recording's own
// clock, as fast as the CPU allows. The same recording gives the same track, byte for byte.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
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
  // After each measurement the core took, with the core: what an operator does at a moment of the
  // session (a calibration drive's start and stop in tests), on the filter's own thread as live.
  std::function<void(FilterCore&)> after_take;
};

// What a replay refused or saw rejected in one log file, by reason, and its lines read.
using LogFindings = bus::LogFindings;

struct ReplayResult {
  std::uint64_t can_lines = 0, nmea_lines = 0;  // timestamped lines read (blank and comment lines not)
  // "can.log:12: ..." — the first kNamedLines refused lines of each file (unreadable, or a timestamp
  // refused), each skipped; every one is counted in `findings`.
  std::vector<std::string> bad_lines;
  // The first kNamedLines lines of each file whose frame or sentence the decoder rejected (bad CRC,
  // length, checksum, syntax): traffic as it was recorded, used as the live daemon would have.
  std::vector<std::string> rejected_lines;
  std::map<std::string, LogFindings> findings;  // by file name ("can.log", "nmea.log")
  std::uint64_t measurements = 0;
  // Recorded time from the first accepted line to the last (refused lines do not count).
  double session_s = 0;
  double wall_s = 0;
  std::shared_ptr<const bus::Snapshot> final_snapshot;
  can::CanStats can_stats;
  nmea::FramerCounters nmea_counters;
};

inline constexpr std::size_t kNamedLines = 5;  // lines named per file and kind; the rest only counted

// A line whose timestamp lies more than the reorder window before the latest accepted line of the
// session is refused ("timestamp goes back"): the live daemon could never have received it so,
// and the filter would drop it as late. Unreadable lines (no timestamp, malformed frame or prefix)
// are refused too. Throws std::runtime_error naming the file when neither log can be opened.
ReplayResult replay(const ReplayOptions& options);

// A recorded session's lines in time order, decoded as live: the merge of can.log and nmea.log,
// refusals and decoder rejections counted in result(). replay() runs on it as fast as it can; plansd's
// paced replay feeds it through the live threads, each line when it is due.
class SessionReader {
 public:
  // Throws std::runtime_error naming the files when neither log exists.
  SessionReader(const std::filesystem::path& dir, can::Layout layout, std::chrono::microseconds reorder_window);
  ~SessionReader();
  SessionReader(const SessionReader&) = delete;
  SessionReader& operator=(const SessionReader&) = delete;
  // The time of the next line that will be accepted (refused lines before it are skipped and
  // counted now); nullopt at the end of both logs.
  std::optional<bus::BusTime> peek();
  // Takes that line and appends its measurements (the ingest's output, rejections included) to out;
  // false at the end.
  bool next(std::vector<bus::Measurement>& out);
  // Counts so far: lines, refusals, rejections, session_s, the decoders' statistics.
  const ReplayResult& result();
  // The first accepted line's time, and the latest (none before the first).
  std::optional<bus::BusTime> first() const { return first_; }
  std::optional<bus::BusTime> last() const { return last_; }

 private:
  class Cursor;
  ReplayResult result_;
  std::chrono::microseconds window_;
  std::unique_ptr<Cursor> can_, nmea_;
  CanIngest can_in_;
  NmeaIngest nmea_in_;
  std::optional<bus::BusTime> first_, last_;
  Cursor* pending_ = nullptr;  // the cursor peek() chose, until next()
};

// One nmea.log line: "(seconds.micro) SENTENCE". nullopt if it has no valid prefix.
struct NmeaLogLine {
  bus::BusTime time;
  std::string sentence;
};
std::optional<NmeaLogLine> parse_nmea_log_line(std::string_view line);
std::string format_nmea_log_line(std::chrono::microseconds since_epoch, std::string_view sentence);

}  // namespace plans::daemon
