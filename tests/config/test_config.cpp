// daemon/config: the shipped /etc/plans/plansd.toml, the defaults, and every table's values as the
// parser converts them (degrees to radians, 1σ to variances). Errors: test_config_errors.cpp; reading
// files: test_config_load.cpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "daemon/config/config.hpp"

namespace plans::config {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double deg = geodesy::deg;

const std::filesystem::path shipped_file =
    std::filesystem::path(PLANS_SOURCE_DATA_DIR) / ".." / "etc" / "plansd.toml";

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ShippedFile, EqualsTheDefaults) {
  const DaemonConfig loaded = load_config(shipped_file);
  // The text comparison names the key that drifted; == also covers fields the file does not set.
  EXPECT_EQ(to_toml(loaded), to_toml(default_config()));
  EXPECT_TRUE(loaded == default_config());
}

// Every key the parser knows appears in the shipped file, as a value or (the optional start table)
// a commented example, in the right table.
TEST(ShippedFile, DocumentsEveryKey) {
  std::istringstream in(read_file(shipped_file));
  std::set<std::string> documented;
  std::string line, table;
  const auto trim = [](std::string s) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  while (std::getline(in, line)) {
    std::string t = trim(line);
    // A commented key or table header is "# key = …" with nothing but the key before '='.
    if (t.rfind("# ", 0) == 0) t = trim(t.substr(2));
    if (t.size() > 2 && t.front() == '[' && t.back() == ']') {
      table = t.substr(1, t.size() - 2);
      continue;
    }
    const auto eq = t.find(" = ");
    if (eq == std::string::npos) continue;
    const std::string key = t.substr(0, eq);
    if (key.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      continue;
    const std::string dotted = table + "." + key;
    const std::string value = t.substr(eq + 3);
    if (value.front() == '{') {  // an inline Markov table: { tau_s = …, sigma_… = … }
      std::istringstream fields(value.substr(1));
      std::string name;
      while (fields >> name) {
        if (name.find_first_of("abcdefghijklmnopqrstuvwxyz") == 0)
          documented.insert(dotted + "." + name);
      }
    } else {
      documented.insert(dotted);
    }
  }
  for (const std::string& key : config_keys()) {
    EXPECT_EQ(documented.count(key), 1U) << key << " is not documented in " << shipped_file;
  }
  // And nothing is documented that the parser does not know.
  const auto keys = config_keys();
  const std::set<std::string> known(keys.begin(), keys.end());
  for (const std::string& key : documented) EXPECT_EQ(known.count(key), 1U) << key;
}

TEST(ShippedFile, StartExampleIsValid) {
  std::string text = read_file(shipped_file);
  for (const char* line : {"# [filter.start]", "# lat_deg", "# lon_deg", "# height_m"}) {
    const auto at = text.find(line);
    ASSERT_NE(at, std::string::npos) << line;
    text.erase(at, 2);
  }
  const DaemonConfig c = parse_config(text, "uncommented");
  ASSERT_TRUE(c.filter.start.has_value());
  EXPECT_NEAR(c.filter.start->lat_rad / deg, 74.6973, 1e-12);
  EXPECT_NEAR(c.filter.start->lon_rad / deg, -94.8297, 1e-12);
  EXPECT_EQ(c.filter.start->height_m, 66.0);
}

TEST(Defaults, EmptyFileAndCommentsOnlyGiveThem) {
  EXPECT_TRUE(parse_config("", "empty.toml") == default_config());
  EXPECT_TRUE(parse_config("# nothing\n\n   \n", "comments.toml") == default_config());
  EXPECT_TRUE(parse_config("[can]\n[filter.gate_sigma]\n", "tables.toml") == default_config());
}

// The values the contract names (docs/interfaces.md, the brief) and the filter's own defaults.
TEST(Defaults, AreTheContractValues) {
  const DaemonConfig c = default_config();
  EXPECT_EQ(c.can.interface, "can0");
  EXPECT_EQ(c.can.base_id, 0x300U);
  EXPECT_TRUE(c.can.enabled);
  EXPECT_EQ(c.can.reopen_backoff_initial_ms, 100);
  EXPECT_EQ(c.can.reopen_backoff_max_ms, 5000);
  EXPECT_EQ(c.receiver.device, "/dev/ttyUSB0");
  EXPECT_EQ(c.receiver.baud, 9600);
  EXPECT_TRUE(c.receiver.aiding);
  EXPECT_EQ(c.filter.magnetic_model, "wmm2025");
  EXPECT_FALSE(c.filter.start.has_value());
  EXPECT_EQ(c.filter.navigator.initial_mode, nav::GyroMode::gyrocompass);
  EXPECT_EQ(c.filter.late_fix.checkpoint_interval_s, 30.0);
  EXPECT_EQ(c.bus.queue_capacity, 4096U);
  EXPECT_EQ(c.bus.reorder_window_s, 0.5);
  EXPECT_TRUE(c.api.enabled);
  EXPECT_EQ(format_listen_address(c.api.listen), "127.0.0.1:8947");
  EXPECT_EQ(c.api.max_stream_clients, 16);
  EXPECT_EQ(c.storage.database, "/var/lib/plans/plans.db");
  EXPECT_EQ(c.storage.track_interval_s, 1.0);
  EXPECT_EQ(c.storage.snapshot_interval_s, 60.0);
  EXPECT_EQ(c.storage.resume_max_age_s, 3600.0);
  EXPECT_EQ(c.storage.retention_days, 30);
  EXPECT_EQ(c.storage.retention_max_mb, 512);
  EXPECT_FALSE(c.storage.create_fresh_if_unusable);
  EXPECT_EQ(c.log.level, LogLevel::info);
  EXPECT_TRUE(c.record.dir.empty());
  EXPECT_FALSE(c.gpsd_out.enabled);
  EXPECT_EQ(format_listen_address(c.gpsd_out.listen), "127.0.0.1:2948");
  EXPECT_EQ(c.gpsd_out.max_clients, 32);
  EXPECT_FALSE(c.nmea_out.enabled);
  EXPECT_EQ(format_listen_address(c.nmea_out.listen), "127.0.0.1:10110");
  EXPECT_EQ(c.nmea_out.max_clients, 32);
  FilterConfig filter_defaults;
  filter_defaults.navigator = nav::NavigatorConfig{};
  EXPECT_TRUE(c.filter == filter_defaults);
}

TEST(Sections, CanReceiverBusApiStorageLogRecord) {
  const DaemonConfig c = parse_config(R"(
[can]
interface = "vcan1"
base_id = 0x7FA
enabled = false
reopen_backoff_initial_ms = 50
reopen_backoff_max_ms = 50
[receiver]
device = ""
baud = 460800
aiding = false
[bus]
queue_capacity = 16
reorder_window_s = 0
[api]
enabled = false
listen = "[::1]:9000"
max_stream_clients = 3
[storage]
database = "/tmp/x.db"
track_interval_s = 0.25
snapshot_interval_s = 10
resume_max_age_s = 7200
retention_days = 7
retention_max_mb = 64
create_fresh_if_unusable = true
[log]
level = "debug"
[record]
dir = "/var/lib/plans/sessions/1"
)",
                                      "sections.toml");
  EXPECT_EQ(c.can.interface, "vcan1");
  EXPECT_EQ(c.can.base_id, 0x7FAU);
  EXPECT_FALSE(c.can.enabled);
  EXPECT_EQ(c.can.reopen_backoff_initial_ms, 50);
  EXPECT_EQ(c.can.reopen_backoff_max_ms, 50);
  EXPECT_EQ(c.receiver.device, "");
  EXPECT_EQ(c.receiver.baud, 460800);
  EXPECT_FALSE(c.receiver.aiding);
  EXPECT_EQ(c.bus.queue_capacity, 16U);
  EXPECT_EQ(c.bus.reorder_window_s, 0.0);
  EXPECT_FALSE(c.api.enabled);
  EXPECT_EQ(c.api.listen.host, "::1");
  EXPECT_EQ(c.api.listen.port, 9000);
  EXPECT_EQ(c.api.max_stream_clients, 3);
  EXPECT_EQ(c.storage.database, "/tmp/x.db");
  EXPECT_EQ(c.storage.track_interval_s, 0.25);
  EXPECT_EQ(c.storage.snapshot_interval_s, 10.0);
  EXPECT_EQ(c.storage.resume_max_age_s, 7200.0);
  EXPECT_EQ(c.storage.retention_days, 7);
  EXPECT_EQ(c.storage.retention_max_mb, 64);
  EXPECT_TRUE(c.storage.create_fresh_if_unusable);
  EXPECT_EQ(c.log.level, LogLevel::debug);
  EXPECT_EQ(c.record.dir, "/var/lib/plans/sessions/1");
  // The keys given replace only themselves.
  EXPECT_TRUE(c.filter == default_config().filter);
}

TEST(Sections, FilterConvertsDegreesAndSigmas) {
  const DaemonConfig c = parse_config(R"(
[filter]
magnetic_model = "igrf14"
initial_mode = "directional"
heading_known_at_start = false
late_fix_checkpoint_s = 15
dg_fallback_latitude_deg = 70.5
gyrocompass_error_deg = 2
settle_spread_deg = 0.5
initial_heading_sigma_deg = 10
initial_drift_sigma_deg_per_h = 3
drift_rate_sigma_deg_per_h = 0.36
magnetic_prefilter_samples = 30
atmosphere = "report_1986"
decimal_year = 2027.5
[filter.start]
lat_deg = -45.5
lon_deg = 170.25
height_m = 120
[filter.dr]
metres_per_pulse = 0.0027
ellipsoid = "wgs72"
[filter.process]
map_height = { tau_s = 1000, sigma_m = 30 }
gyro_heading = { tau_s = 7200, sigma_deg = 2 }
gyro_drift = { tau_s = 100, sigma_deg_per_h = 0.5 }
speed_factor = { sigma = 0.02 }
[filter.process.baro_height]
tau_s = 86400
[filter.magnetic_noise]
low_latitude_noise_deg = 0.2
gimbal_coefficient_nt_s_per_m = 3
[filter.transit_model]
min_fix_elevation_deg = 15
max_fix_elevation_deg = 70
min_intervals = 6
[filter.gate_sigma]
gnss_position = 3
transit = 0
[filter.sensor_timeout_s]
baro = 300
gnss = 2.5
)",
                                      "filter.toml");
  const FilterConfig& f = c.filter;
  const nav::NavigatorConfig& n = f.navigator;
  EXPECT_EQ(f.magnetic_model, "igrf14");
  EXPECT_EQ(n.initial_mode, nav::GyroMode::directional);
  EXPECT_FALSE(n.heading_known_at_start);
  EXPECT_EQ(f.late_fix.checkpoint_interval_s, 15.0);
  EXPECT_EQ(n.dg_fallback_latitude_deg, 70.5);  // held in degrees, as its name says
  EXPECT_EQ(n.gyrocompass_error_rad, 2 * deg);
  EXPECT_EQ(n.settle_spread_rad, 0.5 * deg);
  EXPECT_EQ(n.initial_heading_sigma_rad, 10 * deg);
  EXPECT_DOUBLE_EQ(n.initial_drift_sigma_rad_per_s, 3 * deg / 3600);
  EXPECT_DOUBLE_EQ(n.drift_rate_sigma_rad_per_s, 1e-4 * deg);
  EXPECT_EQ(n.magnetic_prefilter_samples, 30);
  EXPECT_EQ(n.atmosphere.b, atmosphere::StandardAtmosphere::report_1986().b);
  EXPECT_EQ(n.decimal_year, 2027.5);
  ASSERT_TRUE(f.start.has_value());
  EXPECT_EQ(f.start->lat_rad, -45.5 * deg);
  EXPECT_EQ(f.start->lon_rad, 170.25 * deg);
  EXPECT_EQ(f.start->height_m, 120.0);
  EXPECT_EQ(n.dr.metres_per_pulse, 0.0027);
  EXPECT_EQ(n.dr.ellipsoid.f, geodesy::Ellipsoid::wgs72().f);
  EXPECT_EQ(n.process.map_height.tau_s, 1000.0);
  EXPECT_EQ(n.process.map_height.variance, 900.0);
  EXPECT_EQ(n.process.gyro_heading.tau_s, 7200.0);
  EXPECT_DOUBLE_EQ(n.process.gyro_heading.variance, (2 * deg) * (2 * deg));
  EXPECT_DOUBLE_EQ(n.process.gyro_drift.variance, std::pow(0.5 * deg / 3600, 2));
  // A key left out of a Markov table keeps its default.
  EXPECT_EQ(n.process.speed_factor.tau_s, nav::ProcessModel{}.speed_factor.tau_s);
  EXPECT_DOUBLE_EQ(n.process.speed_factor.variance, 0.02 * 0.02);
  EXPECT_EQ(n.process.baro_height.tau_s, 86400.0);
  EXPECT_EQ(n.process.baro_height.variance, nav::ProcessModel{}.baro_height.variance);
  EXPECT_EQ(n.magnetic_noise.low_latitude_noise_rad, 0.2 * deg);
  EXPECT_EQ(n.magnetic_noise.gimbal_coefficient_nt_s_per_m, 3.0);
  EXPECT_EQ(n.transit_model.min_fix_elevation_rad, 15 * deg);
  EXPECT_EQ(n.transit_model.max_fix_elevation_rad, 70 * deg);
  EXPECT_EQ(n.transit_model.min_intervals, 6);
  EXPECT_EQ(n.gate_sigma[static_cast<int>(nav::Fusion::gnss_position)], 3.0);
  EXPECT_EQ(n.gate_sigma[static_cast<int>(nav::Fusion::transit)], 0.0);
  EXPECT_EQ(n.gate_sigma[static_cast<int>(nav::Fusion::magnetic)], 5.0);
  EXPECT_EQ(n.sensor_timeout_s[static_cast<int>(nav::Sensor::baro)], 300.0);
  EXPECT_EQ(n.sensor_timeout_s[static_cast<int>(nav::Sensor::gnss)], 2.5);
  EXPECT_EQ(n.sensor_timeout_s[static_cast<int>(nav::Sensor::odometer)], 1.0);
}

TEST(Sections, StartHeightDefaultsToZero) {
  const DaemonConfig c = parse_config("[filter.start]\nlat_deg = 90\nlon_deg = -180\n", "s.toml");
  ASSERT_TRUE(c.filter.start.has_value());
  EXPECT_EQ(c.filter.start->lat_rad, 90 * deg);
  EXPECT_EQ(c.filter.start->lon_rad, -180 * deg);
  EXPECT_EQ(c.filter.start->height_m, 0.0);
}

}  // namespace
}  // namespace plans::config

namespace plans::config {
namespace {

TEST(Storage, RetentionDaysZeroKeepsEverythingAndIsValid) {
  EXPECT_EQ(parse_config("[storage]\nretention_days = 0\n", "keep.toml").storage.retention_days, 0);
}

}  // namespace
}  // namespace plans::config

namespace plans::config {
namespace {

TEST(Outputs, GpsdAndNmeaOutSectionsAreReadAndChecked) {
  const DaemonConfig c = parse_config(
      "[gpsd_out]\nenabled = true\nlisten = \"[::1]:2949\"\nmax_clients = 4\n"
      "[nmea_out]\nenabled = true\nlisten = \"0.0.0.0:10111\"\n",
      "out.toml");
  EXPECT_TRUE(c.gpsd_out.enabled);
  EXPECT_EQ(c.gpsd_out.listen.host, "::1");
  EXPECT_EQ(c.gpsd_out.listen.port, 2949);
  EXPECT_EQ(c.gpsd_out.max_clients, 4);
  EXPECT_TRUE(c.nmea_out.enabled);
  EXPECT_EQ(format_listen_address(c.nmea_out.listen), "0.0.0.0:10111");
  EXPECT_EQ(parse_config(to_toml(c), "again.toml"), c);
  try {
    (void)parse_config("[gpsd_out]\nlisten = \"\"\n[nmea_out]\nmax_clients = 0\n", "bad.toml");
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.errors().size(), 2u);
    EXPECT_THAT(e.errors()[0], StartsWith("bad.toml:2:1: gpsd_out.listen: expected"));
    EXPECT_THAT(e.errors()[1], StartsWith("bad.toml:4:1: nmea_out.max_clients: expected an integer in [1, 1024]"));
  }
}

}  // namespace
}  // namespace plans::config
