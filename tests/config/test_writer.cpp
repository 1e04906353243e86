// to_toml and config_keys (daemon/config/writer.cpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "daemon/config/config.hpp"

namespace plans::config {
namespace {

using ::testing::HasSubstr;

constexpr double deg = geodesy::deg;

TEST(ToToml, DefaultsRoundTrip) {
  const DaemonConfig d = default_config();
  EXPECT_TRUE(parse_config(to_toml(d), "defaults") == d);
}

TEST(ToToml, EveryKeyIsWrittenOnceInSchemaOrder) {
  const std::string text = to_toml(default_config());
  // The optional start table is written only when set.
  EXPECT_THAT(text, ::testing::Not(HasSubstr("[filter.start]")));
  EXPECT_THAT(text, HasSubstr("base_id = 0x300\n"));
  EXPECT_THAT(text, HasSubstr("listen = \"127.0.0.1:8947\"\n"));
  // Degrees come out as the short decimals a person writes.
  EXPECT_THAT(text, HasSubstr("gyrocompass_error_deg = 1.0\n"));
  EXPECT_THAT(text, HasSubstr("settle_spread_deg = 0.2\n"));
  EXPECT_THAT(text, HasSubstr("min_fix_elevation_deg = 10.0\n"));
  EXPECT_THAT(text, HasSubstr("map_height = { tau_s = 6000.0, sigma_m = 50.0 }\n"));
  EXPECT_THAT(text, HasSubstr("speed_factor = { tau_s = 3600.0, sigma = 0.01 }\n"));
  EXPECT_LT(text.find("[can]"), text.find("[receiver]"));
  EXPECT_LT(text.find("[filter]"), text.find("[filter.dr]"));
  EXPECT_LT(text.find("[storage]"), text.find("[record]"));
}

TEST(ToToml, ChangedValuesRoundTrip) {
  DaemonConfig c = parse_config(R"(
[can]
interface = "vcan0"
base_id = 0x123
[receiver]
device = "/dev/pts/7"
baud = 115200
[filter]
initial_mode = "directional"
gyrocompass_error_deg = 0.7
initial_drift_sigma_deg_per_h = 0.3
[filter.start]
lat_deg = 82.5
lon_deg = -62.3
height_m = 30.5
[filter.process]
gyro_heading = { tau_s = 1800, sigma_deg = 0.3 }
[api]
listen = "[fe80::1]:8080"
[log]
level = "warning"
[record]
dir = "/tmp/a \"quoted\" dir\\"
)",
                                "changed");
  c.storage.database = "/data/plans.db";
  c.bus.queue_capacity = 123456;
  c.filter.navigator.gate_sigma[3] = 2.5;
  const DaemonConfig back = parse_config(to_toml(c), "round trip");
  EXPECT_TRUE(back == c) << to_toml(c) << "\n----\n" << to_toml(back);
  EXPECT_EQ(back.record.dir, "/tmp/a \"quoted\" dir\\");
  ASSERT_TRUE(back.filter.start.has_value());
  EXPECT_EQ(back.filter.start->lat_rad, 82.5 * deg);
  EXPECT_EQ(back.api.listen.host, "fe80::1");
}

// Every value a file can give survives to_toml and back to the last bit, including angles the file
// writes in degrees and Markov 1σ held as variances.
TEST(ToToml, RandomFileValuesRoundTripExactly) {
  std::mt19937_64 rng(20240607);
  std::uniform_real_distribution<double> angle(0.001, 89.0), lat(-90, 90), lon(-180, 180),
      sigma(1e-4, 30.0), rate(1e-3, 10.0);
  for (int i = 0; i < 300; ++i) {
    std::ostringstream t;
    t.precision(17);
    t << "[filter]\ngyrocompass_error_deg = " << angle(rng)
      << "\nsettle_spread_deg = " << angle(rng) << "\ninitial_heading_sigma_deg = " << angle(rng)
      << "\ninitial_drift_sigma_deg_per_h = " << rate(rng)
      << "\ndrift_rate_sigma_deg_per_h = " << rate(rng)
      << "\n[filter.start]\nlat_deg = " << lat(rng) << "\nlon_deg = " << lon(rng)
      << "\n[filter.process]\nmag_heading = { sigma_deg = " << sigma(rng)
      << " }\ngyro_drift = { sigma_deg_per_h = " << rate(rng)
      << " }\nmap_height = { sigma_m = " << sigma(rng) << " }\n[filter.magnetic_noise]\n"
      << "low_latitude_noise_deg = " << angle(rng) << "\n";
    const DaemonConfig c = parse_config(t.str(), "random");
    const DaemonConfig back = parse_config(to_toml(c), "back");
    ASSERT_TRUE(back == c) << t.str() << "\n----\n" << to_toml(c);
  }
}

TEST(ToToml, AValueWithoutANameIsRefused) {
  DaemonConfig c = default_config();
  c.filter.navigator.dr.ellipsoid = geodesy::Ellipsoid{6378000.0, 0.0};  // a sphere: no name
  try {
    (void)to_toml(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("filter.dr.ellipsoid"));
  }
}

TEST(ConfigKeys, AreUniqueDottedAndCoverTheNavigator) {
  const auto keys = config_keys();
  const std::set<std::string> unique(keys.begin(), keys.end());
  EXPECT_EQ(unique.size(), keys.size());
  EXPECT_EQ(keys.front(), "can.interface");
  EXPECT_EQ(keys.back(), "nmea_out.max_clients");
  for (const std::string_view k :
       {"filter.gate_sigma.gnss_velocity", "filter.sensor_timeout_s.gnss", "filter.start.lat_deg",
        "filter.process.gyro_drift.sigma_deg_per_h", "filter.transit_model.max_fix_elevation_deg",
        "filter.late_fix_checkpoint_s", "api.listen", "storage.create_fresh_if_unusable",
        "gpsd_out.enabled", "gpsd_out.listen", "nmea_out.listen"}) {
    EXPECT_EQ(unique.count(std::string(k)), 1U) << k;
  }
  // One key per gate and per sensor timeout, named as the navigator names them.
  int gates = 0, timeouts = 0;
  for (const std::string& k : keys) {
    gates += k.rfind("filter.gate_sigma.", 0) == 0;
    timeouts += k.rfind("filter.sensor_timeout_s.", 0) == 0;
  }
  EXPECT_EQ(gates, nav::kFusionTypes);
  EXPECT_EQ(timeouts, nav::kSensors);
}

// Each key, set to a value other than its default in a file of its own, changes the configuration:
// no key is read into the wrong field or dropped.
TEST(ConfigKeys, EachKeyChangesTheConfiguration) {
  const DaemonConfig d = default_config();
  std::istringstream text(to_toml(d));
  std::string line, table;
  int tried = 0;
  while (std::getline(text, line)) {
    if (line.empty()) continue;
    if (line.front() == '[') {
      table = line;
      continue;
    }
    const std::string key = line.substr(0, line.find(" = "));
    std::string value = line.substr(key.size() + 3);
    if (value == "true" || value == "false") {
      value = value == "true" ? "false" : "true";
    } else if (value.front() == '{') {
      value = "{ tau_s = 77.0, " + value.substr(value.find(',') + 2);
    } else if (value.front() == '"') {
      static const std::map<std::string, std::string> other{{"interface", "\"can5\""},
                                                            {"device", "\"\""},
                                                            {"magnetic_model", "\"igrf14\""},
                                                            {"initial_mode", "\"directional\""},
                                                            {"atmosphere", "\"report_1986\""},
                                                            {"ellipsoid", "\"wgs72\""},
                                                            {"listen", "\"[::]:1\""},
                                                            {"database", "\"/x.db\""},
                                                            {"level", "\"err\""},
                                                            {"dir", "\"/rec\""},
                                                            {"token_file", "\"/t\""}};
      ASSERT_EQ(other.count(key), 1U) << key;
      value = other.at(key);
    } else {
      // 3 is in range and not the default for all numbers but these.
      static const std::map<std::string, std::string> special{{"baud", "4800"},
                                                              {"base_id", "0x301"},
                                                              {"decimal_year", "2030"},
                                                              {"initial_scale_sigma", "0.5"},
                                                              {"reopen_backoff_max_ms", "3000"},
                                                              {"max_fix_elevation_deg", "60"}};
      value = special.count(key) != 0 ? special.at(key) : "3";
    }
    const std::string file = table + "\n" + key + " = " + value + "\n";
    const DaemonConfig c = parse_config(file, "one key");
    EXPECT_FALSE(c == d) << file;
    ++tried;
  }
  // Every key but the three of the start table (written only when a start is set); a Markov
  // process is one line for its two keys.
  constexpr int start_keys = 3, markov_processes = 6;
  EXPECT_EQ(tried, static_cast<int>(config_keys().size()) - start_keys - markov_processes);
}

}  // namespace
}  // namespace plans::config
