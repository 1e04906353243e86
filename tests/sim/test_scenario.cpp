#include "sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "filter/geodesy.hpp"
#include "sim/sensor_model.hpp"

namespace plans::sim {
namespace {

TEST(Scenarios, TheReportsFourComeFirstWithTheReportsTable) {
  const auto all = all_scenarios();
  ASSERT_GE(all.size(), 4u);
  EXPECT_EQ(all[0].name, "paper-gc-65n");
  EXPECT_EQ(all[1].name, "paper-gc-pole");
  EXPECT_EQ(all[2].name, "paper-dg-65n");
  EXPECT_EQ(all[3].name, "paper-dg-pole");
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(all[i].report) << all[i].name;
    EXPECT_EQ(all[i].magnetic_model, "igrf14");
    EXPECT_DOUBLE_EQ(all[i].decimal_year, 1985.5);
    EXPECT_TRUE(all[i].transit);
    EXPECT_FALSE(all[i].gnss);
    EXPECT_DOUBLE_EQ(all[i].heading_deg, 45.0);  // north-east
  }
  EXPECT_DOUBLE_EQ(all[0].report->plans_position_m, 241);
  EXPECT_DOUBLE_EQ(all[3].report->flux_heading_deg, 10.7);
  EXPECT_EQ(all[0].mode, nav::GyroMode::gyrocompass);
  EXPECT_EQ(all[2].mode, nav::GyroMode::directional);
  EXPECT_EQ(all[1].profile, SpeedProfile::periodic);
  EXPECT_EQ(all[0].profile, SpeedProfile::constant);
}

TEST(Scenarios, NamesAreUniqueAndFindable) {
  std::set<std::string> names;
  for (const auto& s : all_scenarios()) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    ASSERT_TRUE(find_scenario(s.name));
    EXPECT_EQ(find_scenario(s.name)->summary, s.summary);
  }
  EXPECT_FALSE(find_scenario("paper-gc-66n"));
  // Today's: GNSS windows and the 2026 epoch exist.
  bool gnss = false, today = false;
  for (const auto& s : all_scenarios()) gnss |= s.gnss.has_value(), today |= s.decimal_year > 2025;
  EXPECT_TRUE(gnss);
  EXPECT_TRUE(today);
}

TEST(Scenarios, ThePeriodicProfileIsTheReports) {
  const auto s = *find_scenario("paper-gc-pole");
  EXPECT_DOUBLE_EQ(speed_at(s, 0), 0.0);
  EXPECT_DOUBLE_EQ(speed_at(s, 3600), 5.0);
  EXPECT_DOUBLE_EQ(speed_at(s, 7200), 10.0);
  EXPECT_DOUBLE_EQ(speed_at(s, 3 * 3600), 5.0);
  EXPECT_DOUBLE_EQ(speed_at(s, 4 * 3600), 0.0);
  EXPECT_DOUBLE_EQ(speed_at(s, 6 * 3600), 0.0);  // stationary 4 h
  EXPECT_DOUBLE_EQ(speed_at(s, 8 * 3600 + 3600), 5.0);  // repeats every 8 h
  const auto c = *find_scenario("paper-gc-65n");
  EXPECT_DOUBLE_EQ(speed_at(c, 0), 10.0);
  EXPECT_DOUBLE_EQ(speed_at(c, 80000), 10.0);
}

TEST(Scenarios, TheGyrocompassAt65NIsTheTablesAndNearThePoleTheTexts) {
  using geodesy::deg;
  const auto at65 = sensor_model(*find_scenario("paper-gc-65n"));
  EXPECT_NEAR(at65.gyro.gc_sigma_equator_deg / std::cos(65 * deg), 1.0, 1e-12);
  const auto pole = sensor_model(*find_scenario("paper-gc-pole"));
  EXPECT_DOUBLE_EQ(pole.gyro.gc_sigma_equator_deg, 1.0);  // 1°/cos(74.7°) = 3.8°
}

TEST(Scenarios, TheCalibrationSessionStandsDrivesStraightAndCircles) {
  const auto s = *find_scenario("calibration-drives");
  ASSERT_TRUE(s.calibration);
  const auto& c = *s.calibration;
  EXPECT_DOUBLE_EQ(speed_at(s, 30), 0.0);               // at the first surveyed point
  EXPECT_DOUBLE_EQ(speed_at(s, 65), 2.5);               // accelerating: straight lines between points
  EXPECT_DOUBLE_EQ(speed_at(s, 200), 5.0);
  EXPECT_DOUBLE_EQ(speed_at(s, c.survey_end_s + 10), 0.0);  // at the second
  EXPECT_DOUBLE_EQ(speed_at(s, 500), 3.0);              // circling
  EXPECT_DOUBLE_EQ(speed_at(s, 5000), 0.0);             // the last point's speed is held
  // Two full turns at 3°/s: six targets 120° apart, 40 s each, from the swing's start.
  ASSERT_EQ(s.turns.size(), 6u);
  EXPECT_DOUBLE_EQ(s.turns.front().at_s, c.swing_start_s);
  EXPECT_DOUBLE_EQ(s.turns.back().at_s + 40.0, c.swing_end_s);
  EXPECT_DOUBLE_EQ(std::fmod(s.turns.back().heading_deg, 360.0), s.heading_deg);
  // The sensors: the set errors, and the slowly varying ones switched down.
  const auto m = sensor_model(s);
  EXPECT_DOUBLE_EQ(m.flux.hard_iron_deg, c.hard_iron_deg);
  EXPECT_DOUBLE_EQ(m.odometer.bias_sigma, c.odometer_scale_error);
  EXPECT_DOUBLE_EQ(m.odometer.markov_sigma, 0.0);
  EXPECT_LT(m.gyro.gc_sigma_equator_deg, 0.01);
  EXPECT_LT(m.flux.field_variation_nt, 20.0);
  // Every other scenario keeps the drawn errors.
  EXPECT_FALSE(find_scenario("paper-gc-65n")->calibration);
  EXPECT_TRUE(find_scenario("paper-gc-65n")->speed_points.empty());
}

}  // namespace
}  // namespace plans::sim
