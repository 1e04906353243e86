// plansctl nmea, run as a separate process exactly as a user runs it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_plansctl.hpp"

namespace {

using plans::tools_test::Result;
using plans::tools_test::slurp;

namespace fs = std::filesystem;

const fs::path kData = fs::path(PLANS_TEST_DATA_DIR) / "nmea";
const std::string kSession = (kData / "session_with_errors.log").string();
const std::string kAc12 = (kData / "gpsd-3.22" / "ac12.log").string();



// Runs plansctl with `args`, standard input from `stdin_file` (or /dev/null).
Result run(const std::vector<std::string>& args, const std::string& stdin_file = "/dev/null") {
  return plans::tools_test::run_plansctl(args, "", stdin_file);
}

std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) v.push_back(nlohmann::json::parse(line));  // throws if not JSON
  return v;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) v.push_back(line);
  return v;
}

// Every key plansctl nmea may print (the contract's and the documented additions).
const std::set<std::string> kKeys = {
    "talker", "sentence", "time", "lat_deg", "lon_deg", "alt_msl_m", "geoid_sep_m", "speed_mps",
    "track_deg", "fix_quality", "hdop", "vdop", "pdop", "satellites", "sigma_lat_m", "sigma_lon_m",
    "dgps_age_s", "dgps_station", "valid", "date", "magvar_deg", "mode", "nav_status",
    "track_mag_deg", "rms_m", "sigma_major_m", "sigma_minor_m", "orientation_deg", "sigma_alt_m",
    "selection", "fix_type", "satellite_ids", "system_id", "zone_hours", "zone_minutes",
    "max_elevation_deg", "direction", "side", "sigma_m", "vn_mps", "ve_mps"};

TEST(PlansctlNmea, AGoldenLogAsJsonLines) {
  const auto r = run({"nmea", kAc12, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto objects = json_lines(r.out);
  ASSERT_EQ(objects.size(), 27u);  // the GSVs are counted as unsupported, not printed
  std::map<std::string, int> by_type;
  for (const auto& j : objects) {
    ++by_type[j["sentence"].get<std::string>()];
    EXPECT_EQ(j["talker"], "GP");
    for (const auto& [key, value] : j.items()) EXPECT_TRUE(kKeys.contains(key)) << key;
  }
  EXPECT_EQ(by_type, (std::map<std::string, int>{{"GGA", 7}, {"GSA", 7}, {"RMC", 7}, {"ZDA", 6}}));

  // The first GGA comes before any date: no "time"; its values are gpsd's for the same line.
  const auto& gga = objects[0];
  EXPECT_EQ(gga["sentence"], "GGA");
  EXPECT_FALSE(gga.contains("time"));
  EXPECT_NEAR(gga["lat_deg"].get<double>(), 20.628798667, 5e-10);
  EXPECT_NEAR(gga["lon_deg"].get<double>(), -87.068079667, 5e-10);
  EXPECT_DOUBLE_EQ(gga["alt_msl_m"].get<double>(), -30.4);
  EXPECT_DOUBLE_EQ(gga["geoid_sep_m"].get<double>(), -13.9);
  EXPECT_EQ(gga["fix_quality"], 1);
  EXPECT_EQ(gga["satellites"], 4);
  EXPECT_DOUBLE_EQ(gga["hdop"].get<double>(), 1.7);
  EXPECT_FALSE(gga.contains("speed_mps"));  // only what the sentence carried

  const auto& gsa = objects[1];
  EXPECT_EQ(gsa["sentence"], "GSA");
  EXPECT_DOUBLE_EQ(gsa["pdop"].get<double>(), 3.4);
  EXPECT_DOUBLE_EQ(gsa["vdop"].get<double>(), 3.0);
  EXPECT_EQ(gsa["satellites"], 4);

  const auto& rmc = objects[2];
  EXPECT_EQ(rmc["sentence"], "RMC");
  EXPECT_EQ(rmc["time"], "2007-12-23T19:32:21.000Z");
  EXPECT_NEAR(rmc["speed_mps"].get<double>(), 0.1 * 1852 / 3600, 1e-12);
  EXPECT_DOUBLE_EQ(rmc["track_deg"].get<double>(), 201.8);
  EXPECT_EQ(rmc["valid"], true);

  // The next GGA has a time: the date of the RMC before it.
  EXPECT_EQ(objects[4]["sentence"], "GGA");
  EXPECT_EQ(objects[4]["time"], "2007-12-23T19:32:22.000Z");
  EXPECT_NE(r.err.find("63 lines, 27 decoded, 24 unsupported, 0 invalid"), std::string::npos) << r.err;
}

TEST(PlansctlNmea, InvalidLinesGoToStderrWithLineNumbersAndACount) {
  const auto r = run({"nmea", kSession, "--json"});
  EXPECT_EQ(r.status, 1);  // invalid lines found
  const auto err = lines_of(r.err);
  ASSERT_EQ(err.size(), 5u) << r.err;
  EXPECT_EQ(err[0], kSession + ":6: bad checksum: checksum: the line says *00, its characters give *6B");
  EXPECT_EQ(err[1], kSession + ":7: bad syntax: GGA field 2 (latitude): '74x5.1250' is not ddmm.mmmm");
  EXPECT_EQ(err[2], kSession + ":11: bad syntax: timestamp prefix '(yesterday)' is not (seconds since "
                               "1970), expected e.g. (1733000000.250000)");
  EXPECT_EQ(err[3], kSession + ":15: bad syntax: not a sentence: expected '$' or '!' at the start");
  EXPECT_EQ(err[4], "plansctl nmea: " + kSession +
                        ": 16 lines, 8 decoded, 1 unsupported, 4 invalid (1 bad checksum, 3 bad syntax)");

  // The valid lines are all there, in order, with the session's timestamp prefix skipped.
  const auto objects = json_lines(r.out);
  ASSERT_EQ(objects.size(), 8u);
  std::vector<std::string> types;
  for (const auto& j : objects) types.push_back(j["talker"].get<std::string>() + j["sentence"].get<std::string>());
  EXPECT_EQ(types, (std::vector<std::string>{"GPGGA", "GPRMC", "GNGST", "PPLVH", "PPLTF", "GPVTG",
                                              "GPZDA", "GPGSA"}));
  EXPECT_FALSE(objects[0].contains("time"));  // no date yet
  EXPECT_EQ(objects[1]["time"], "2024-11-30T23:59:59.500Z");
  EXPECT_EQ(objects[2]["time"], "2024-12-01T00:00:01.000Z");  // past midnight: the next day
  EXPECT_DOUBLE_EQ(objects[2]["sigma_lat_m"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(objects[2]["sigma_lon_m"].get<double>(), 3.1);
  EXPECT_DOUBLE_EQ(objects[3]["vn_mps"].get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(objects[3]["ve_mps"].get<double>(), -0.5);
  EXPECT_DOUBLE_EQ(objects[3]["alt_msl_m"].get<double>(), 56.3);
  EXPECT_EQ(objects[4]["direction"], "northbound");
  EXPECT_EQ(objects[4]["side"], "east");
  EXPECT_DOUBLE_EQ(objects[4]["max_elevation_deg"].get<double>(), 45.0);
  EXPECT_FALSE(objects[4].contains("sigma_m"));  // empty: the receiver's default
  EXPECT_FALSE(objects[5].contains("time"));     // VTG carries no time
  EXPECT_EQ(objects[6]["date"], "2024-12-01");
  EXPECT_EQ(objects[7]["satellite_ids"], (std::vector<int>{10, 28, 9, 13}));
}

TEST(PlansctlNmea, StandardInputIsTheSameAsTheFile) {
  const auto file = run({"nmea", kSession, "--json"});
  const auto in = run({"nmea", "-", "--json"}, kSession);
  EXPECT_EQ(in.status, 1);
  EXPECT_EQ(in.out, file.out);
  EXPECT_NE(in.err.find("<stdin>:6: bad checksum"), std::string::npos) << in.err;
  EXPECT_NE(in.err.find("4 invalid"), std::string::npos) << in.err;
}

TEST(PlansctlNmea, HumanTable) {
  const auto r = run({"nmea", kSession});
  EXPECT_EQ(r.status, 1);
  const auto rows = lines_of(r.out);
  ASSERT_EQ(rows.size(), 9u);  // header + 8 sentences
  EXPECT_NE(rows[0].find("sentence"), std::string::npos);
  EXPECT_NE(rows[2].find("GPRMC"), std::string::npos);
  EXPECT_NE(rows[2].find("2024-11-30T23:59:59.500Z"), std::string::npos);
  EXPECT_NE(rows[2].find("lat_deg 74.7520667"), std::string::npos) << rows[2];
  EXPECT_EQ(rows[1].substr(0, 6), "     3");  // the file's line number
  EXPECT_NE(r.err.find("4 invalid"), std::string::npos);
}

TEST(PlansctlNmea, EveryGoldenLogDecodesWithoutCrashing) {
  // The damaged ones report their bad lines and exit 1; none may crash or print non-JSON.
  int clean = 0, damaged = 0;
  for (const auto& e : fs::directory_iterator(kData / "gpsd-3.22")) {
    if (e.path().extension() != ".log") continue;
    const auto r = run({"nmea", e.path().string(), "--json"});
    ASSERT_TRUE(r.status == 0 || r.status == 1) << e.path() << ": " << r.status << " " << r.err;
    EXPECT_NO_THROW(json_lines(r.out)) << e.path();
    EXPECT_NE(r.err.find("plansctl nmea: "), std::string::npos) << e.path();
    (r.status == 0 ? clean : damaged) += 1;
  }
  EXPECT_EQ(clean, 35);
  EXPECT_EQ(damaged, 12);
}

TEST(PlansctlNmea, LinesLongerThanTheBridgesLimitAreInvalid) {
  const auto path = fs::temp_directory_path() / ("plansctl-nmea-long-" + std::to_string(::getpid()) + ".log");
  {
    std::ofstream f(path);
    f << "$GPTXT,01,01,02," << std::string(300 - 16, 'x') << "\n";
  }
  const auto r = run({"nmea", path.string(), "--json"});
  fs::remove(path);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(":1: bad syntax: longer than 256 characters (300)"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(PlansctlNmea, UsageErrors) {
  struct Case {
    std::vector<std::string> args;
    int status;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{"nmea"}, 2, "FILE is required ('-' for standard input)"},
      {{"nmea", kSession, kAc12}, 2, "unexpected argument"},
      {{"nmea", kSession, "--jsn"}, 2, "unknown option '--jsn'"},
      {{"nmea", kSession, "--json=yes"}, 2, "option --json takes no value"},
      {{"nmea", "/nonexistent/nmea.log"}, 1, "cannot open '/nonexistent/nmea.log': No such file"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.status, c.status) << c.needle;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << "stderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(PlansctlNmea, HelpSaysWhenTimeIsOmitted) {
  const auto r = run({"nmea", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("a sentence before any such date has no \"time\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(1733000000.250000)"), std::string::npos);
  const auto top = run({"--help"});
  EXPECT_NE(top.out.find("nmea"), std::string::npos);
}

}  // namespace
