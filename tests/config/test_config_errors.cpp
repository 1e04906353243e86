// daemon/config: the errors parse_config reports, each naming the file, line, column and key, what
// was expected and what was found, all of them at once in file order.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "daemon/config/config.hpp"

namespace plans::config {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// The errors parse_config reports for text (none: the test fails).
std::vector<std::string> errors_of(const std::string& text) {
  try {
    parse_config(text, "test.toml");
  } catch (const ConfigError& e) {
    return e.errors();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

std::string error_of(const std::string& text) {
  const auto errors = errors_of(text);
  EXPECT_EQ(errors.size(), 1U) << ::testing::PrintToString(errors);
  return errors.empty() ? "" : errors.front();
}

TEST(Errors, MessageNamesFileLineColumnKeyExpectedAndFound) {
  EXPECT_EQ(error_of("[filter.gate_sigma]\n\ngnss_position = \"five\"\n"),
            "test.toml:3:1: filter.gate_sigma.gnss_position: expected a number >= 0, got \"five\"");
}

TEST(Errors, SyntaxErrorHasItsLine) {
  const std::string e = error_of("[can]\ninterface = \"can0\"\nbase_id = = 3\n");
  EXPECT_THAT(e, StartsWith("test.toml:3:"));
  EXPECT_THAT(e, HasSubstr("TOML syntax error"));
  EXPECT_THAT(error_of("[can]\nenabled = true\nenabled = false\n"), StartsWith("test.toml:3:"));
}

TEST(Errors, WrongType) {
  EXPECT_EQ(
      error_of("[receiver]\nbaud = \"fast\"\n"),
      "test.toml:2:1: receiver.baud: expected one of 4800, 9600, 19200, 38400, 57600, 115200, "
      "230400, 460800, got \"fast\"");
  EXPECT_EQ(error_of("[can]\nenabled = 1\n"),
            "test.toml:2:1: can.enabled: expected true or false, got 1");
  EXPECT_EQ(error_of("[storage]\nretention_days = 1.5\n"),
            "test.toml:2:1: storage.retention_days: expected an integer in [0, 36500], got 1.5");
  EXPECT_EQ(error_of("[api]\nmax_stream_clients = 0\n"),
            "test.toml:2:1: api.max_stream_clients: expected an integer in [1, 1024], got 0");
  EXPECT_EQ(error_of("can = 3\n"), "test.toml:1:1: can: expected a table, got 3");
  EXPECT_EQ(error_of("[filter.process]\nmap_height = 50\n"),
            "test.toml:2:1: filter.process.map_height: expected a table, got 50");
  EXPECT_THAT(error_of("[receiver]\ndevice = 5\n"),
              HasSubstr("receiver.device: expected a string: an absolute device path"));
  EXPECT_EQ(error_of("[filter]\ninitial_mode = \"gyrocompas\"\n"),
            "test.toml:2:1: filter.initial_mode: expected \"gyrocompass\" or \"directional\", got "
            "\"gyrocompas\"; did you mean 'gyrocompass'?");
}

TEST(Errors, OutOfRange) {
  EXPECT_EQ(error_of("[filter.start]\nlat_deg = 91\nlon_deg = 0\n"),
            "test.toml:2:1: filter.start.lat_deg: expected a number in [-90, 90], got 91");
  EXPECT_EQ(error_of("[can]\nbase_id = 0x7FB\n"),
            "test.toml:2:1: can.base_id: expected an integer in [0x0, 0x7FA], got 0x7FB");
  EXPECT_EQ(
      error_of("[receiver]\nbaud = 9601\n"),
      "test.toml:2:1: receiver.baud: expected one of 4800, 9600, 19200, 38400, 57600, 115200, "
      "230400, 460800, got 9601");
  EXPECT_EQ(error_of("[filter.sensor_timeout_s]\ngyro = 0\n"),
            "test.toml:2:1: filter.sensor_timeout_s.gyro: expected a number > 0, got 0");
  EXPECT_EQ(error_of("[filter.process]\nmag_heading = { tau_s = -1 }\n"),
            "test.toml:2:17: filter.process.mag_heading.tau_s: expected a number > 0, got -1");
  EXPECT_EQ(error_of("[bus]\nreorder_window_s = nan\n"),
            "test.toml:2:1: bus.reorder_window_s: expected a number in [0, 60], got nan");
  EXPECT_EQ(error_of("[filter]\ninitial_scale_sigma = 1.5\n"),
            "test.toml:2:1: filter.initial_scale_sigma: expected a number in (0, 1], got 1.5");
  EXPECT_THAT(error_of("[can]\ninterface = \"a/b\"\n"),
              HasSubstr("can.interface: expected a network interface name (1-15 characters, no "
                        "'/', ':' or space), got \"a/b\" (contains '/')"));
  EXPECT_THAT(error_of("[receiver]\ndevice = \"ttyUSB0\"\n"), HasSubstr("(not an absolute path)"));
  EXPECT_THAT(error_of("[api]\nlisten = \"127.0.0.1:70000\"\n"),
              HasSubstr("api.listen: expected \"HOST:PORT\" or \"[IPv6]:PORT\", got "
                        "\"127.0.0.1:70000\" (port '70000' is not in [1, 65535])"));
  EXPECT_THAT(error_of("[storage]\ndatabase = \"\"\n"),
              HasSubstr("storage.database: expected a non-empty path, got \"\""));
}

TEST(Errors, RulesBetweenKeys) {
  EXPECT_EQ(error_of("[can]\nreopen_backoff_initial_ms = 6000\n"),
            "test.toml:2:1: can.reopen_backoff_initial_ms: reopen_backoff_initial_ms must not "
            "exceed reopen_backoff_max_ms");
  EXPECT_EQ(
      error_of("[filter.transit_model]\nmin_fix_elevation_deg = 40\nmax_fix_elevation_deg = 30\n"),
      "test.toml:3:1: filter.transit_model.max_fix_elevation_deg: min_fix_elevation_deg must be "
      "below max_fix_elevation_deg");
  // A key already reported is not reported again by the rule it would break.
  EXPECT_THAT(errors_of("[can]\nreopen_backoff_initial_ms = 0\n"), testing::SizeIs(1));
}

TEST(Errors, StartNeedsLatitudeAndLongitude) {
  EXPECT_EQ(error_of("[filter.start]\nlat_deg = 10\n"),
            "test.toml:1:1: filter.start.lon_deg: missing; expected a number in [-180, 180]");
  EXPECT_EQ(error_of("[filter]\nstart = 5\n"),
            "test.toml:2:1: filter.start: expected a table, got 5");
}

TEST(Errors, UnknownKeyWithDidYouMean) {
  EXPECT_EQ(
      error_of("[filter.gate_sigma]\ngnss_postion = 3\n"),
      "test.toml:2:1: filter.gate_sigma.gnss_postion: unknown key; did you mean 'gnss_position'?");
  EXPECT_EQ(
      error_of("[filter.process]\nmap_height = { tau_s = 10, sigma = 3 }\n"),
      "test.toml:2:28: filter.process.map_height.sigma: unknown key; did you mean 'sigma_m'?");
  // Nothing close: the message lists the keys the table has.
  EXPECT_EQ(error_of("[log]\nverbosity = 3\n"),
            "test.toml:2:1: log.verbosity: unknown key; expected one of: level");
}

TEST(Errors, UnknownTable) {
  EXPECT_EQ(error_of("[filter.proces]\nmap_height = { tau_s = 10 }\n"),
            "test.toml:1:9: filter.proces: unknown table; did you mean 'process'?");
  EXPECT_EQ(error_of("[recever]\nbaud = 4800\n"),
            "test.toml:1:2: recever: unknown table; did you mean 'receiver'?");
}

TEST(Errors, AllReportedAtOnceInFileOrder) {
  const std::string text = R"([can]
base_id = 0x800
intrface = "can1"
[filter]
gyrocompass_error_deg = -1
[filter.gate_sigma]
gnss_position = "five"
[storage]
retention_days = -1
[bogus]
)";
  const auto errors = errors_of(text);
  ASSERT_EQ(errors.size(), 6U) << ::testing::PrintToString(errors);
  EXPECT_THAT(errors[0], StartsWith("test.toml:2:1: can.base_id:"));
  EXPECT_THAT(errors[1],
              StartsWith("test.toml:3:1: can.intrface: unknown key; did you mean 'interface'?"));
  EXPECT_THAT(errors[2], StartsWith("test.toml:5:1: filter.gyrocompass_error_deg:"));
  EXPECT_THAT(errors[3], StartsWith("test.toml:7:1: filter.gate_sigma.gnss_position:"));
  EXPECT_THAT(errors[4], StartsWith("test.toml:9:1: storage.retention_days:"));
  EXPECT_THAT(errors[5], StartsWith("test.toml:10:2: bogus: unknown table"));
  // what() carries them all, one per line.
  try {
    parse_config(text + "[bogus2]\n", "test.toml");
    FAIL();
  } catch (const ConfigError& e) {
    std::istringstream lines(e.what());
    std::string line;
    int n = 0;
    while (std::getline(lines, line)) {
      EXPECT_THAT(line, StartsWith("test.toml:"));
      ++n;
    }
    EXPECT_EQ(n, 7);  // the six above and [bogus2]
  }
}

TEST(Errors, UnknownTopLevelTableListsNone) {
  // No known table is near "bogus": the message says which tables exist.
  EXPECT_THAT(
      error_of("[bogus]\n"),
      HasSubstr("bogus: unknown table; expected one of: can receiver filter bus api storage "
                "log record"));
}

}  // namespace
}  // namespace plans::config
