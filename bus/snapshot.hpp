// The filter thread's published state: an immutable snapshot that readers (the HTTP API, storage,
// the systemd status line) take without blocking the filter. Units SI unless the name says so.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "filter/navigator.hpp"

namespace plans::bus {

// UTC as the receiver's clock gives it (or the system clock until a receiver has spoken).
using UtcTime = std::chrono::sys_time<std::chrono::microseconds>;

// The sensors the health API reports, in the contract's order and names.
enum class SensorId { odometer, gyro, fluxvalve, mag3, attitude, baro, receiver };
inline constexpr int kSensorIds = 7;
std::string_view name(SensorId s);

struct SensorHealth {
  std::optional<double> last_age_s;  // since its last good input, s; none if never heard
  double rate_hz = 0;                // good inputs per second over the last 10 s
  std::uint64_t frames = 0;          // frames or sentences received, good or bad
  std::uint64_t errors = 0;          // rejected: CRC, length, checksum, syntax, counter jumps, …
};

enum class Health { ok, degraded, fault };
std::string_view name(Health h);

struct BusStats {
  std::uint64_t delivered = 0;     // measurements the filter took
  std::uint64_t overflow = 0;      // dropped because the queue was full
  std::uint64_t reordered = 0;     // arrived out of order but inside the window: put in order
  std::uint64_t late = 0;          // arrived after the window: rejected
};

// The bridges' own view of their links (live only; "off" when not configured or in a replay).
struct LinkHealth {
  std::string state = "off";       // CAN: "up", "down", "opening"; receiver: "connected", "disconnected", "reopening"
  std::uint64_t connects = 0;      // successful opens, the first included
  std::uint64_t losses = 0;        // the link went away (interface down or gone, device unplugged)
  std::uint64_t kernel_drops = 0;  // CAN: frames the kernel dropped, its socket queue full (SO_RXQ_OVFL)
  std::uint64_t write_drops = 0;   // receiver: aiding lines not written (queue full, cut off by a loss)
};
// An output other vehicle software reads (the gpsd protocol server, NMEA 0183 over TCP): "off" when
// not configured, else "listening".
struct OutputHealth {
  std::string state = "off";
  std::uint16_t port = 0;            // the port it listens on (0 when off)
  std::uint64_t clients = 0;         // connected now
  std::uint64_t connections = 0;     // accepted since start
  std::uint64_t messages_sent = 0;   // objects or sentences queued to clients (written unless dropped)
  std::uint64_t drops = 0;           // clients dropped for not reading (their queue overflowed)
  std::uint64_t refused = 0;         // connections closed at once: max_clients were connected
};
struct Links {
  LinkHealth can, receiver;
  OutputHealth gpsd_out, nmea_out;
};

// What a replay refused or saw rejected in one recorded log file, by reason (daemon/core/replay.hpp).
struct LogFindings {
  std::uint64_t lines = 0;                        // timestamped lines read (blank and comment lines not)
  std::map<std::string, std::uint64_t> refused;   // unreadable lines and refused timestamps, by reason
  std::map<std::string, std::uint64_t> rejected;  // read, but the decoder rejected the frame or sentence
  std::uint64_t refused_total() const;
  std::uint64_t rejected_total() const;
};

// A paced replay's own account (plansd --replay DIR --pace X), for /health's `replay`: the recorded
// lines fed so far and what was refused, per file. Absent live and in the fast replay.
struct ReplayStatus {
  std::string dir;
  double pace = 1;         // recorded seconds per wall second
  bool finished = false;   // every line has been fed
  double session_s = 0;    // recorded time fed so far, from the first accepted line
  std::map<std::string, LogFindings> files;  // by file name ("can.log", "nmea.log")
};

// What the filter is told from outside it (the live daemon's main loop, once a second): storage's
// health and the links'. Its problems count towards the snapshot's health at `health`.
struct External {
  Health health = Health::ok;
  std::vector<std::string> problems;
  std::string storage = "off";  // "ok", "off", or the storage fault
  Links links;
  std::optional<ReplayStatus> replay;  // a paced replay's feeder
};

struct Snapshot {
  std::optional<UtcTime> time;  // UTC of the solution
  double bus_time_s = 0;        // the filter's clock (monotonic, or the replay's virtual clock)
  nav::Solution solution;
  nav::Navigator::Aiding aiding;  // what the receiver is told ($PPLVH): the filter's velocity and height
  bool initialised = false;       // false until the filter has a start position
  nav::GyroMode gyro_mode = nav::GyroMode::off;
  Health health = Health::fault;
  std::vector<std::string> problems;   // why health is not ok, one line each
  std::optional<double> last_fix_age_s;  // since the last accepted position fix (GNSS or Transit)
  // Since the last GNSS position fix the filter took (the one that started it included), s; the
  // outputs' GNSS-aided vs dead-reckoning status (gpsd status 6/5, GGA quality 1/6).
  std::optional<double> last_gnss_fix_age_s;
  Eigen::Matrix<double, 8, 1> x = Eigen::Matrix<double, 8, 1>::Zero();
  Eigen::Matrix<double, 8, 8> P = Eigen::Matrix<double, 8, 8>::Zero();
  std::array<SensorHealth, kSensorIds> sensors{};
  nav::NavigatorStatus navigator;  // per-fusion counts, innovations, test ratios, staleness
  BusStats bus;
  std::string start;    // how the filter started: "resumed …" or "cold start: <why>"
  std::string storage;  // "ok", "off", or the storage fault
  Links links;
  std::optional<ReplayStatus> replay;  // a paced replay only
};

// The state names in x's order (digest §7), as the API lists them.
inline constexpr std::array<const char*, 8> kStateNames{
    "map_height_m", "baro_height_m", "magnetic_heading_rad", "gyro_drift_rad_per_s",
    "gyro_heading_rad", "speed_factor", "north_m", "east_m"};

// One writer (the filter thread), any number of readers; neither blocks the other.
class SnapshotPublisher {
 public:
  void publish(std::shared_ptr<const Snapshot> s) { latest_.store(std::move(s)); }
  std::shared_ptr<const Snapshot> latest() const { return latest_.load(); }  // null before the first

 private:
  std::atomic<std::shared_ptr<const Snapshot>> latest_;
};

}  // namespace plans::bus
