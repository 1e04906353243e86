// `plans-sim record`: one simulated drive written as a recorded session, the files `plansd --replay`
// reads (docs/interfaces.md "Recorded sessions"):
//   DIR/can.log       candump -l lines on can0, the default layout (base 0x300): ODOMETER and GYRO at
//                     4 Hz, FLUXVALVE at 1 Hz, BARO every 10 s; one rolling counter per message ID
//   DIR/nmea.log      "(seconds.micro) $..." lines: $GPZDA once a second (also while GNSS is jammed);
//                     $GPGGA, $GPRMC, $GPGST, $GPGSA at each GNSS fix; $PPLTF when the Doppler
//                     receiver reports a Transit-type fix (its closest approach lies before that)
//   DIR/truth.csv     the true trajectory, one row a second
//   DIR/session.toml  what an operator would enter for this drive (start position, gyro mode, ...)
//   DIR/calibration_truth.json  a calibration session only: the errors its calibrations should find
//
// Time: the session's UTC starts at the scenario's epoch (the day its decimal year falls on, at
// 00:00:00 UTC) and the simulation's clock (seconds since the start of the run) is added to it. Both
// logs stamp their lines with that time as seconds since 1970-01-01 UTC (POSIX, no leap seconds) with
// 6 decimals, the candump convention; the receiver's sentences carry the same UTC in their fields.
// The files depend only on the scenario, the seed and the hours: the same three give the same bytes.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "bridges/can/codec.hpp"
#include "sim/simulation.hpp"

namespace plans::sim {

// 00:00:00 UTC of the day a decimal year falls on: year + (day_of_year − 1) / days_in_year, the
// inverse of geomag::decimal_year (1985.5 → 1985-07-02, day 183 of 365). Throws
// std::invalid_argument for a non-finite year or one outside 1980–2079 (the years an RMC can carry).
std::chrono::sys_seconds session_epoch(double decimal_year);

// How much a session holds: lines written per file and bytes in all four files.
struct SessionCounts {
  long frames = 0;      // can.log lines
  long sentences = 0;   // nmea.log lines, $PPLTF included
  long fixes = 0;       // $PPLTF lines
  long truth_rows = 0;  // truth.csv rows, header excluded
  long long bytes = 0;  // can.log + nmea.log + truth.csv + session.toml
};

// Writes can.log, nmea.log and truth.csv of DIR (which must exist; existing files are replaced) from
// what the simulation's sensors emit. The simulation calls it in time order, so each file is in time
// order. Throws std::runtime_error naming the file when one cannot be opened or written (at the
// write or at finish()); std::invalid_argument from the encoders for a value the wire cannot hold.
class SessionRecorder final : public SensorSink {
 public:
  // epoch: UTC of simulation time 0 (session_epoch()); before 1970 is std::invalid_argument.
  SessionRecorder(const std::filesystem::path& dir, std::chrono::sys_seconds epoch);

  void odometer(double t_s, const nav::OdometerReading& reading) override;
  void gyro(double t_s, double heading_rad, nav::GyroMode mode, bool settled) override;
  void fluxvalve(double t_s, double magnetic_heading_rad) override;
  void baro(double t_s, double pressure_pa, double temperature_c) override;
  void gnss(double t_s, const GnssReading& fix) override;
  void transit(double t_s, const TransitReport& fix) override;
  void truth(double t_s, const geodesy::Position& position, double heading_rad, double speed_mps) override;

  // Flushes and closes the files; throws std::runtime_error naming a file whose writing failed.
  // The counts' bytes are those of the three files written here.
  SessionCounts finish();

 private:
  struct File {
    std::filesystem::path path;
    std::ofstream out;
    long long bytes = 0;
  };
  static File open(const std::filesystem::path& path);
  void write(File& f, const std::string& line);  // line + "\n"
  void can_frame(double t_s, const can::RawFrame& frame);
  std::uint8_t next_counter(can::MessageKind kind);
  // "(0489110400.250000) ": the session time of t_s, candump's format.
  std::string stamp(double t_s) const;
  // Session time of t_s, µs since 1970 (t_s is rounded to the µs).
  std::int64_t unix_us(double t_s) const;

  std::int64_t epoch_us_;
  File can_, nmea_, truth_;
  can::Layout layout_;  // the contract's default, base 0x300
  std::array<std::uint8_t, can::kMessageCount> counters_{};  // next rolling counter per message
                                                              // kind (the codec takes it mod 16)
  SessionCounts counts_;
};

// What session.toml says beyond the scenario: the run's seed and length, and the start's height.
struct SessionInfo {
  std::uint64_t seed = 1;
  double hours = 1.0;
  double start_height_m = 0;  // height above the geoid at the start, as an operator reads it off a map
};

// The text of session.toml: the keys the daemon's replay needs to start the filter as the simulated
// one started (its gyro mode, the magnetic model, the start position and the odometer's pickoff),
// taken from filter_config(scenario, sensors). Every key's meaning lives here, in one place, so the
// names can follow the daemon's configuration.
std::string session_toml(const Scenario& scenario, const SensorModel& sensors, const SessionInfo& info);

// The start's height as an operator enters it: the elevation map at the scenario's start, the sea
// floor read as the surface (as the filter reads it), 0 off the map. Metres above the geoid.
double start_height_m(const Scenario& scenario, const SensorModel& sensors, const Environment& env);

// The text of DIR/calibration_truth.json for a calibration session (Scenario::calibration): the
// errors set, the deviation curve they make as the filter's five coefficients at the site (degrees,
// calibration::MagneticDeviation's convention: d = raw + D − true, θ the true heading), the site's
// declination from the scenario's model, the scale a perfect survey finds, and when the parts of the
// drive happen (s since the start and UTC). Throws std::invalid_argument for a scenario without one.
std::string calibration_truth_json(const Scenario& scenario, const SensorModel& sensors, const Environment& env);

struct RecordOptions {
  std::filesystem::path dir;  // created if missing; its can.log, nmea.log, truth.csv and
                              // session.toml are replaced
  double hours = 1.0;         // simulated hours, > 0
  std::uint64_t seed = 1;
};

struct RecordResult {
  SessionCounts counts;
  RunResult run;
};

// Runs one simulation (simulate() with RunOptions{hours, seed}) and writes the session into dir.
// Throws std::runtime_error naming the directory or file that cannot be created or written.
RecordResult record_session(const Scenario& scenario, const SensorModel& sensors, const Environment& env,
                            const RecordOptions& options);

}  // namespace plans::sim
