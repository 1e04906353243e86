// The bridges' last step: decoded CAN frames and NMEA sentences become bus measurements. One class
// per wire protocol; both are single-threaded (each bridge owns one) and take their time stamps
// from the caller (kernel receive time live, the recording's time in a replay).
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "bridges/can/codec.hpp"
#include "bridges/can/counter.hpp"
#include "bridges/can/stats.hpp"
#include "bridges/nmea/clock.hpp"
#include "bridges/nmea/framer.hpp"
#include "bus/measurement.hpp"

namespace plans::daemon {

class CanIngest {
 public:
  explicit CanIngest(can::Layout layout = can::Layout{}) : layout_(layout) {}
  // Decodes one frame into out: the sensor's sample, or a Rejected (bad CRC, length, value; a
  // counter jump adds a counter-only Rejected after the sample). Frames of unknown IDs are counted
  // in stats() only.
  void frame(bus::BusTime t, const can::RawFrame& f, std::vector<bus::Measurement>& out);
  // The interface was reopened: frames were lost, not the sensors' fault.
  void reset_counters() { counters_.reset(); }
  const can::CanStats& stats() const { return stats_; }

 private:
  can::Layout layout_;
  can::CounterChecker counters_;
  can::CanStats stats_;
};

class NmeaIngest {
 public:
  explicit NmeaIngest(std::size_t max_line_length = 256) : framer_(max_line_length) {}
  // Raw bytes from the serial port (framed here) or one complete line (a recording). With `lines`,
  // the text of every framed line is appended to it too (for the session recorder).
  void bytes(bus::BusTime t, std::string_view chunk, std::vector<bus::Measurement>& out,
             std::vector<std::string>* lines = nullptr);
  void line(bus::BusTime t, std::string_view text, std::vector<bus::Measurement>& out);
  const nmea::FramerCounters& counters() const { return framer_.counters(); }

 private:
  void sentence(bus::BusTime t, const nmea::ParseResult& r, std::vector<bus::Measurement>& out);
  void utc(bus::BusTime t, std::optional<double> unix_s, std::vector<bus::Measurement>& out);

  nmea::Framer framer_;
  nmea::DateTracker dates_;
  struct Dop {
    double hdop, vdop, tod;
  };
  std::optional<nmea::Gst> gst_;   // the latest, for the next GGA's σ
  std::optional<Dop> gsa_;
  std::optional<bus::BusTime> last_rmc_;
};

}  // namespace plans::daemon
