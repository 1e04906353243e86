// plansctl geomag / convert, run as a separate process exactly as a user runs them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run_plansctl.hpp"

namespace {

using plans::tools_test::Result;



Result run(const std::vector<std::string>& args, const std::string& env = "") {
  return plans::tools_test::run_plansctl(args, env);
}

nlohmann::json json_of(const Result& r) {
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(PlansctlGeomag, JsonHasTheContractKeysAndNoaaValues) {
  // WMM2025 test value row: 2025.0, 28 km, 89°N, 121°W → D −99.77°, I 88.47°, H 1504.298 nT ...
  const auto j = json_of(run({"geomag", "--lat", "89", "--lon", "-121", "--height-km", "28",
                              "--date", "2025.0", "--json"}));
  for (const char* key : {"model", "date", "declination_deg", "inclination_deg", "h_nt", "x_nt",
                          "y_nt", "z_nt", "f_nt", "declination_rate_deg_per_yr",
                          "inclination_rate_deg_per_yr", "h_rate_nt_per_yr"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["model"], "wmm2025");
  EXPECT_DOUBLE_EQ(j["date"].get<double>(), 2025.0);
  EXPECT_NEAR(j["declination_deg"].get<double>(), -99.77, 0.01);
  EXPECT_NEAR(j["inclination_deg"].get<double>(), 88.47, 0.01);
  EXPECT_NEAR(j["h_nt"].get<double>(), 1504.298146, 1.0);
  EXPECT_NEAR(j["z_nt"].get<double>(), 56194.288771, 1.0);
  EXPECT_NEAR(j["declination_rate_deg_per_yr"].get<double>(), 2.491706, 0.01);
}

TEST(PlansctlGeomag, CalendarDateAndIgrfAt1985) {
  const auto j = json_of(run({"geomag", "--lat", "75", "--lon", "-99", "--date", "1985-07-02",
                              "--model", "igrf14", "--json"}));
  EXPECT_EQ(j["model"], "igrf14");
  EXPECT_NEAR(j["date"].get<double>(), 1985.5, 0.002);
  EXPECT_LT(j["h_nt"].get<double>(), 3000.0);  // close to the 1985 dip pole
  EXPECT_GT(j["inclination_deg"].get<double>(), 87.0);
}

TEST(PlansctlGeomag, HumanTableNamesTheModelAndComponents) {
  const auto r = run({"geomag", "--lat", "45.4", "--lon", "-75.7", "--date", "2026.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("WMM-2025"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("declination"), std::string::npos);
  EXPECT_NE(r.out.find("Z (down)"), std::string::npos);
}

TEST(PlansctlGeomag, BadArgumentsFailWithAMessageNamingThem) {
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{"geomag", "--lat", "91", "--lon", "0"}, "--lat: 91 is outside [-90, 90]"},
      {{"geomag", "--lat", "abc", "--lon", "0"}, "--lat: 'abc' is not a number"},
      {{"geomag", "--lat", "45", "--lon", "12x"}, "--lon: '12x' is not a number"},
      {{"geomag", "--lat", "nan", "--lon", "0"}, "'nan' is not a number"},
      {{"geomag", "--lon", "0"}, "--lat is required"},
      {{"geomag", "--lat", "45", "--lon", "0", "--date", "2031.5"}, "2031.5"},
      {{"geomag", "--lat", "45", "--lon", "0", "--date", "1985.5"}, "try --model igrf14"},
      {{"geomag", "--lat", "45", "--lon", "0", "--date", "1899.5", "--model", "igrf14"}, "1899.5"},
      {{"geomag", "--lat", "45", "--lon", "0", "--date", "2026-02-30"}, "not a calendar date"},
      {{"geomag", "--lat", "45", "--lon", "0", "--date", "July"}, "neither a decimal year"},
      {{"geomag", "--lat", "45", "--lon", "0", "--model", "igrf13"}, "'igrf13' is not one of"},
      {{"geomag", "--lat", "45", "--lon", "0", "--height-km", "5000"}, "--height-km"},
      {{"geomag", "--lat", "45", "--lon", "0", "--colour"}, "unknown option '--colour'"},
      {{"geomag", "--lat"}, "--lat needs a value"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.needle;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << "stderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(PlansctlGeomag, AWrongDataDirOnlyAddsAPlaceToLook) {
  // The program still finds the data shipped beside it.
  const auto r = run({"geomag", "--lat", "45", "--lon", "0", "--date", "2026.0"},
                     "PLANS_DATA_DIR=/nonexistent");
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(PlansctlGeomag, AMissingModelFileIsAFailureThatNamesIt) {
  const auto dir = std::filesystem::temp_directory_path() / ("plans-empty-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "geomag");
  const auto r = run({"geomag", "--lat", "45", "--lon", "0", "--date", "2026.0"},
                     "PLANS_DATA_DIR='" + dir.string() + "'");
  std::filesystem::remove_all(dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("geomag/WMM2025.COF is missing"), std::string::npos) << r.err;
}

TEST(PlansctlConvert, UtmJson) {
  const auto j = json_of(run({"convert", "--lat", "45.4236", "--lon", "-75.7009", "--json"}));
  ASSERT_TRUE(j.contains("utm"));
  EXPECT_FALSE(j.contains("ups"));
  EXPECT_EQ(j["utm"]["zone"], 18);
  EXPECT_EQ(j["utm"]["hemisphere"], "N");
  EXPECT_NEAR(j["utm"]["easting_m"].get<double>(), 445166.0, 10.0);
  EXPECT_NEAR(j["utm"]["northing_m"].get<double>(), 5030300.0, 100.0);
  EXPECT_EQ(j["mgrs"].get<std::string>().substr(0, 5), "18TVR");
}

TEST(PlansctlConvert, UpsBeyond84NorthAnd80South) {
  auto j = json_of(run({"convert", "--lat", "90", "--lon", "0", "--json"}));
  ASSERT_TRUE(j.contains("ups"));
  EXPECT_FALSE(j.contains("utm"));
  EXPECT_FALSE(j["ups"].contains("zone"));
  EXPECT_EQ(j["ups"]["hemisphere"], "N");
  EXPECT_NEAR(j["ups"]["easting_m"].get<double>(), 2000000.0, 1e-6);
  EXPECT_EQ(j["mgrs"], "ZAH0000000000");
  j = json_of(run({"convert", "--lat", "-85", "--lon", "100", "--json"}));
  ASSERT_TRUE(j.contains("ups"));
  EXPECT_EQ(j["ups"]["hemisphere"], "S");
  j = json_of(run({"convert", "--lat", "83.99", "--lon", "100", "--json"}));
  EXPECT_TRUE(j.contains("utm"));
}

TEST(PlansctlConvert, BadArguments) {
  auto r = run({"convert", "--lat", "91", "--lon", "0", "--json"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--lat: 91 is outside [-90, 90]"), std::string::npos) << r.err;
  r = run({"convert", "--lat", "45"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--lon is required"), std::string::npos) << r.err;
  r = run({"convert", "--lat", "4S", "--lon", "0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'4S' is not a number"), std::string::npos) << r.err;
}

TEST(Plansctl, HelpAndUnknownCommand) {
  auto r = run({"--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("geomag"), std::string::npos);
  r = run({"geomag", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--height-km"), std::string::npos);
  r = run({"frobnicate"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown command 'frobnicate'"), std::string::npos);
  r = run({});
  EXPECT_EQ(r.status, 2);
}

}  // namespace
