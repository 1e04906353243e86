// plansd's configuration: the typed values of /etc/plans/plansd.toml (docs/interfaces.md "Files").
//
// Every member is a plain value with its unit in its name (or SI). The TOML file uses the same
// names except where a unit is converted: angles are written in degrees (`_deg`, `_deg_per_h`) and
// held here in radians (`_rad`, `_rad_per_s`), and a Markov process is written as its correlation
// time and 1σ ({ tau_s = …, sigma_m|sigma_deg|sigma_deg_per_h|sigma = … }) and held as
// nav::Markov's variance. etc/plansd.toml documents every key with its default, range and source;
// default_config() is the same set of values (a test holds them equal).
//
// Parsing is strict: an unknown key or table, a wrong type or a value out of range is an error, and
// all errors of a file are collected and reported together (ConfigError), one per line, each as
// FILE:LINE:COLUMN: dotted.key: what was expected, what was found.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "filter/geodesy.hpp"
#include "filter/late_fix.hpp"
#include "filter/navigator.hpp"

namespace plans::config {

// [can] The SocketCAN bridge (docs/interfaces.md "CAN").
struct CanConfig {
  std::string interface = "can0";  // a Linux interface name: 1–15 characters, no '/', ':' or space
  // The six sensor frames use base_id … base_id + 5 (11-bit IDs), so base_id ≤ 0x7FA.
  std::uint32_t base_id = 0x300;
  bool enabled = true;
  // When the interface goes down (or does not exist yet) the bridge retries, doubling the wait from
  // the initial value up to the maximum, ms; initial ≤ max.
  int reopen_backoff_initial_ms = 100;
  int reopen_backoff_max_ms = 5000;
  bool operator==(const CanConfig&) const = default;
};

// [receiver] The serial NMEA 0183 receiver (docs/interfaces.md "Receiver"). Any talker is accepted (GP,
// GN, GL, …): there is nothing to configure about it.
struct ReceiverConfig {
  std::string device = "/dev/ttyUSB0";  // an absolute path (tty or pty); "" = no receiver
  int baud = 9600;                      // 4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800
  bool aiding = true;                   // write $PPLVH (velocity and height aiding) once a second
  bool operator==(const ReceiverConfig&) const = default;
};

// [filter] The navigator and what the daemon needs to start it.
struct FilterConfig {
  // Every field of the navigator. initial_mode is gyrocompass or directional. Not configurable (the
  // physics of the Transit constellation, not the receiver's choices): transit_model's earth model,
  // orbit, ellipsoid, count interval, elevation mask and window; they keep nav's defaults.
  nav::NavigatorConfig navigator;
  // The magnetic model by geodata's name: "wmm2025", "wmm2020" or "igrf14".
  std::string magnetic_model = "wmm2025";
  // Where the vehicle starts: geodetic WGS84 lat/lon (rad), height above mean sea level (m).
  // Absent: the daemon waits for the first GNSS or Transit fix.
  std::optional<geodesy::Position> start;
  nav::LateFixConfig late_fix;  // [filter] late_fix_checkpoint_s = late_fix.checkpoint_interval_s
  // Compares every field of the navigator, the fields that are not configurable included.
  friend bool operator==(const FilterConfig& a, const FilterConfig& b);
};

// [bus] The measurement queue between the bridges and the filter thread.
struct BusConfig {
  std::size_t queue_capacity = 4096;  // measurements, in [1, 16777216]; a full queue drops new ones
  double reorder_window_s = 0.5;  // how long a measurement waits for earlier ones, s, in [0, 60]
  bool operator==(const BusConfig&) const = default;
};

// Where the HTTP API listens: an IPv4 address, an IPv6 address (held without brackets) or a host
// name, and a TCP port in [1, 65535].
struct ListenAddress {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8947;
  bool operator==(const ListenAddress&) const = default;
};

// [api] The HTTP/JSON API (docs/interfaces.md "HTTP/JSON API").
struct ApiConfig {
  bool enabled = true;
  ListenAddress listen;  // TOML: listen = "HOST:PORT" or "[IPv6]:PORT"
  int max_stream_clients = 16;  // GET /api/v1/stream clients at once (1..1024); past it 503
  // The API token writes need (its first line); "" = none, writes are refused. A listen address
  // that is not loopback needs it for reads too, and plansd refuses to start there without it.
  std::filesystem::path token_file = "/etc/plans/api-token";
  bool operator==(const ApiConfig&) const = default;
};

// [storage] SQLite persistence (WAL).
struct StorageConfig {
  std::filesystem::path database = "/var/lib/plans/plans.db";  // not empty
  double track_interval_s = 1.0;                               // one track row per this, s, > 0
  double snapshot_interval_s = 60.0;  // state and covariance saved every this, s, > 0
  double resume_max_age_s = 3600.0;   // a saved state older than this at start is not resumed, s
  int retention_days = 30;            // track, fixes, events older than this are deleted; 0 = keep all
  int retention_max_mb = 512;         // the oldest track rows go first beyond this size, MiB, ≥ 1
  // An unreadable or corrupt database: false refuses to start (the operator decides), true moves
  // it aside and starts a fresh one.
  bool create_fresh_if_unusable = false;
  bool operator==(const StorageConfig&) const = default;
};

// syslog's priorities, least severe first; messages below the level are not logged.
enum class LogLevel { debug, info, notice, warning, err };
std::string_view name(LogLevel level);

// [log]
struct LogConfig {
  LogLevel level = LogLevel::info;
  bool operator==(const LogConfig&) const = default;
};

// [record] Recording of the raw inputs as a session plansd --replay reads (docs/interfaces.md
// "Recorded sessions").
struct RecordConfig {
  std::filesystem::path dir;  // DIR/can.log and DIR/nmea.log; "" = no recording
  bool operator==(const RecordConfig&) const = default;
};

// [gpsd_out] The gpsd protocol server other vehicle software reads (docs/integration.md): gpspipe,
// cgps, python3-gps, libgps. Off unless enabled; its own port, gpsd itself keeps 2947.
struct GpsdOutConfig {
  bool enabled = false;
  ListenAddress listen{"127.0.0.1", 2948};
  int max_clients = 32;  // at once (1..1024); one more is closed at once
  bool operator==(const GpsdOutConfig&) const = default;
};

// [nmea_out] NMEA 0183 over TCP (talker IN: GGA, RMC, HDT, VTG, GST, ZDA at 1 Hz): OpenCPN, Signal K.
// Off unless enabled; 10110 is the port those programs expect.
struct NmeaOutConfig {
  bool enabled = false;
  ListenAddress listen{"127.0.0.1", 10110};
  int max_clients = 32;  // at once (1..1024)
  bool operator==(const NmeaOutConfig&) const = default;
};

struct DaemonConfig {
  CanConfig can;
  ReceiverConfig receiver;
  FilterConfig filter;
  BusConfig bus;
  ApiConfig api;
  StorageConfig storage;
  LogConfig log;
  RecordConfig record;
  GpsdOutConfig gpsd_out;
  NmeaOutConfig nmea_out;
  bool operator==(const DaemonConfig&) const = default;
};

// A configuration the user got wrong. what() holds every error, one per line; errors() the same
// lines one by one, in file order.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> errors);
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::vector<std::string> errors_;
};

// The values a file without any keys gives (the same as etc/plansd.toml).
DaemonConfig default_config();

// Reads and checks a configuration; keys that are absent keep their defaults. source_name names
// the text in error messages (usually the file's path). Throws ConfigError.
DaemonConfig parse_config(std::string_view toml_text, std::string_view source_name);
// The same for a file. A file that cannot be read is a ConfigError naming the path and the reason.
DaemonConfig load_config(const std::filesystem::path& file);

// The configuration as TOML that parse_config reads back to an equal DaemonConfig (every
// configurable key, in etc/plansd.toml's order, without comments). Exact for every configuration
// parse_config or default_config gave; a value that no decimal in the file's unit converts to
// exactly comes back as the nearest one. Throws std::invalid_argument for a value the file cannot
// name at all (an ellipsoid or atmosphere other than the named ones).
std::string to_toml(const DaemonConfig& config);

// Every key parse_config knows, dotted from the root ("filter.gate_sigma.transit"), in file order.
std::vector<std::string> config_keys();

// "HOST:PORT" or "[IPv6]:PORT" (the API's listen key, a command-line override). Throws
// std::invalid_argument saying what is wrong. format_listen_address is its inverse.
ListenAddress parse_listen_address(std::string_view text);
std::string format_listen_address(const ListenAddress& address);

}  // namespace plans::config
