// The calibration drives end to end (issue 14 item 7): a session recorded with `plans-sim record`'s
// calibration scenario, whose true deviation, misalignment and odometer scale are known
// (DIR/calibration_truth.json), replayed through the daemon's decoders and FilterCore, with the
// operator's start and stop at chosen moments of the session. Done when the drives recover the
// deviation within 0.2° over all headings, the misalignment within 0.1° and the scale within 0.1 %.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "daemon/core/calibration_drive.hpp"
#include "daemon/core/replay.hpp"
#include "sim/record.hpp"

namespace plans::daemon {
namespace {

namespace fs = std::filesystem;
using geodesy::deg;

// One recorded calibration session for every test of this file (0.4 s to record).
struct Session {
  fs::path dir;
  sim::Scenario scenario;
  sim::Environment env;
  nlohmann::json truth;
  double epoch_s = 0;  // Unix time of the session's t = 0
};

const Session& session() {
  static const Session s = [] {
    const auto scenario = *sim::find_scenario("calibration-drives");
    Session out{fs::temp_directory_path() / ("plans-calibration-session-" + std::to_string(::getpid())), scenario,
                sim::Environment::load(scenario), {}, 0};
    fs::remove_all(out.dir);
    sim::RecordOptions o;
    o.dir = out.dir, o.hours = 0.2, o.seed = 7;
    sim::record_session(out.scenario, sim::sensor_model(out.scenario), out.env, o);
    std::ifstream in(out.dir / "calibration_truth.json");
    out.truth = nlohmann::json::parse(in);
    out.epoch_s = static_cast<double>(sim::session_epoch(out.scenario.decimal_year).time_since_epoch().count());
    return out;
  }();
  return s;
}

// The true position at session time t_s (truth.csv, one row a second), as a surveyor gives it.
std::pair<double, double> truth_at(double t_s) {
  std::ifstream in(session().dir / "truth.csv");
  std::string line;
  std::getline(in, line);
  long row = 0;
  while (std::getline(in, line)) {
    if (++row != std::lround(t_s)) continue;
    std::stringstream ss(line);
    std::string time, lat, lon;
    std::getline(ss, time, ','), std::getline(ss, lat, ','), std::getline(ss, lon, ',');
    return {std::stod(lat), std::stod(lon)};
  }
  ADD_FAILURE() << "no truth row at " << t_s;
  return {0, 0};
}

// The operator's commands at moments of the session (seconds since its start); each runs once,
// after the first measurement at or past its moment.
struct Plan {
  std::optional<double> survey_start_s, survey_stop_s, swing_start_s, swing_stop_s;
};
struct Outcome {
  std::optional<SurveyDriveResult> survey;
  std::optional<MagneticDriveResult> swing;
  nav::NavigatorConfig filter_at_end;  // the configuration the core holds at the end
  std::optional<calibration::MagneticDeviation> navigator_deviation;  // what the running navigator uses
  double navigator_misalignment_rad = 0, navigator_metres_per_pulse = 0;
};

Outcome run(const Plan& plan) {
  const auto& s = session();
  ReplayOptions o;
  o.dir = s.dir;
  o.core.start = geodesy::Position{s.scenario.lat_deg * deg, s.scenario.lon_deg * deg, 90.0};
  o.core.filter.dr.metres_per_pulse = s.scenario.metres_per_pulse;
  o.model = &s.env.model;
  o.map = &s.env.map;
  Plan left = plan;
  Outcome out;
  auto due = [](std::optional<double>& at, double t) {
    if (!at || t < *at) return false;
    at.reset();
    return true;
  };
  o.after_take = [&](FilterCore& core) {
    const double t = bus::seconds(*core.now()) - s.epoch_s;
    if (due(left.survey_start_s, t)) {
      const auto [lat, lon] = truth_at(plan.survey_start_s.value());
      start_survey_drive(core, lat, lon);
    }
    if (due(left.survey_stop_s, t)) {
      const auto [lat, lon] = truth_at(plan.survey_stop_s.value());
      out.survey = stop_survey_drive(core, lat, lon);
    }
    if (due(left.swing_start_s, t)) start_magnetic_drive(core);
    if (due(left.swing_stop_s, t)) out.swing = stop_magnetic_drive(core);
    out.filter_at_end = core.filter_config();
    const auto* late = core.navigator();
    if (late == nullptr) return;
    const auto& n = late->navigator();
    out.navigator_deviation = n.config().magnetic_deviation;
    out.navigator_misalignment_rad = n.config().gyro_misalignment_rad;
    out.navigator_metres_per_pulse = n.dead_reckoner().metres_per_pulse();
  };
  replay(o);
  return out;
}

calibration::MagneticDeviation true_deviation() {
  const auto& d = session().truth["deviation_deg"];
  return {d["c0"].get<double>() * deg, d["a1"].get<double>() * deg, d["b1"].get<double>() * deg,
          d["a2"].get<double>() * deg, d["b2"].get<double>() * deg, d["site_declination_deg"].get<double>() * deg};
}

// The largest difference of two deviation curves over every whole degree of heading, at the site.
double max_curve_difference_deg(const calibration::MagneticDeviation& a, const calibration::MagneticDeviation& b) {
  const double site = b.site_declination_rad;
  double worst = 0;
  for (int h = 0; h < 360; ++h) {
    const double diff = std::remainder(a.deviation_rad(h * deg, site) - b.deviation_rad(h * deg, site), 2 * geodesy::pi);
    worst = std::max(worst, std::abs(diff) / deg);
  }
  return worst;
}

// The standing times: at the first surveyed point until 60 s, at the second from 380 s to 420 s;
// circling from 430 s to 670 s.
const Plan kFullPlan{40.0, 400.0, 425.0, 675.0};

TEST(CalibrationSession, SurveyThenSwingRecoverTheTrueErrors) {
  const auto& truth = session().truth;
  const Outcome r = run(kFullPlan);
  ASSERT_TRUE(r.survey);
  ASSERT_TRUE(r.survey->accepted()) << r.survey->fit.error;
  const double true_mpp = truth["odometer"]["true_metres_per_pulse"].get<double>();
  const double scale_error = r.survey->new_metres_per_pulse / true_mpp - 1.0;
  const double misalignment_error_deg =
      r.survey->new_misalignment_rad / deg - truth["gyro_misalignment_deg"].get<double>();
  std::printf("survey: %.0f m surveyed, scale %.6f m/pulse (true %.6f, error %+.4f %%), misalignment %.4f deg "
              "(true %.4f, error %+.4f deg), misclosure %.2f m -> %.3f m\n",
              r.survey->fit.surveyed_distance_m, r.survey->new_metres_per_pulse, true_mpp, 100 * scale_error,
              r.survey->new_misalignment_rad / deg, truth["gyro_misalignment_deg"].get<double>(), misalignment_error_deg,
              r.survey->fit.misclosure_m, r.survey->fit.corrected_misclosure_m);
  EXPECT_GT(r.survey->fit.surveyed_distance_m, 1000.0);
  EXPECT_LT(std::abs(scale_error), 0.001);
  EXPECT_LT(std::abs(misalignment_error_deg), 0.1);
  EXPECT_EQ(r.survey->odometer_gaps, 0);

  ASSERT_TRUE(r.swing);
  ASSERT_TRUE(r.swing->fit.accepted()) << r.swing->fit.error;
  const auto truth_curve = true_deviation();
  const double curve_error_deg = max_curve_difference_deg(*r.swing->fit.deviation, truth_curve);
  std::printf("swing: %zu samples, %zu/36 bins, largest gap %.1f deg, residual %.3f deg, site declination %.3f deg "
              "(truth %.3f); c0 %.3f a1 %.3f b1 %.3f a2 %.3f b2 %.3f deg; worst heading error %.3f deg\n",
              r.swing->fit.sample_count, r.swing->bins_filled, r.swing->fit.largest_gap_rad / deg,
              r.swing->fit.residual_rms_rad / deg, r.swing->declination_rad / deg,
              truth_curve.site_declination_rad / deg, r.swing->fit.deviation->c0_rad / deg,
              r.swing->fit.deviation->a1_rad / deg, r.swing->fit.deviation->b1_rad / deg,
              r.swing->fit.deviation->a2_rad / deg, r.swing->fit.deviation->b2_rad / deg, curve_error_deg);
  EXPECT_LT(curve_error_deg, 0.2);
  EXPECT_NEAR(r.swing->declination_rad / deg, truth_curve.site_declination_rad / deg, 0.05);
  EXPECT_EQ(r.swing->bins_filled, 36u);

  // Applied at once, to the running navigator and to the configuration a later start uses.
  ASSERT_TRUE(r.navigator_deviation);
  EXPECT_EQ(r.navigator_deviation->c0_rad, r.swing->fit.deviation->c0_rad);
  ASSERT_TRUE(r.filter_at_end.magnetic_deviation);
  EXPECT_DOUBLE_EQ(r.navigator_misalignment_rad, r.survey->new_misalignment_rad);
  EXPECT_DOUBLE_EQ(r.filter_at_end.gyro_misalignment_rad, r.survey->new_misalignment_rad);
  EXPECT_DOUBLE_EQ(r.filter_at_end.dr.metres_per_pulse, r.survey->new_metres_per_pulse);
  // The DR runs with the new scale from the stop on (refined by x̂6 only where fixes come: none here).
  EXPECT_NEAR(r.navigator_metres_per_pulse / r.survey->new_metres_per_pulse, 1.0, 1e-3);
}

TEST(CalibrationSession, ASwingBeforeTheSurveyTakesTheGyrosMisalignmentIntoTheConstantTerm) {
  // Why the survey comes first: the swing's reference is the gyro, so an unknown gyro misalignment
  // μ shifts the whole curve by μ (the report's caveat on c0).
  const Outcome r = run({std::nullopt, std::nullopt, 425.0, 675.0});
  ASSERT_TRUE(r.swing && r.swing->fit.accepted()) << (r.swing ? r.swing->fit.error : "no swing");
  const auto truth_curve = true_deviation();
  const double mu = session().truth["gyro_misalignment_deg"].get<double>();
  EXPECT_NEAR(r.swing->fit.deviation->c0_rad / deg, truth_curve.c0_rad / deg + mu, 0.1);
  EXPECT_GT(max_curve_difference_deg(*r.swing->fit.deviation, truth_curve), 0.4);
}

TEST(CalibrationSession, AnIncompleteCircleIsRefusedAndNothingIsApplied) {
  // From 425 s to 500 s the vehicle turns through 210°: five of the twelve 30° sectors stay empty.
  const Outcome r = run({std::nullopt, std::nullopt, 425.0, 500.0});
  ASSERT_TRUE(r.swing);
  EXPECT_FALSE(r.swing->fit.accepted());
  EXPECT_FALSE(r.swing->fit.deviation);
  EXPECT_NE(r.swing->fit.error.find("sector"), std::string::npos) << r.swing->fit.error;
  EXPECT_LT(r.swing->bins_filled, 30u);
  EXPECT_GT(r.swing->fit.largest_gap_rad / deg, 120.0);
  EXPECT_FALSE(r.navigator_deviation);
  EXPECT_FALSE(r.filter_at_end.magnetic_deviation);
}

TEST(CalibrationSession, ASurveyStoppedShortOfAKilometreIsRefusedAndNothingIsApplied) {
  // Stopped while driving, 200 s into the straight (≈ 700 m).
  const Outcome r = run({40.0, 200.0, std::nullopt, std::nullopt});
  ASSERT_TRUE(r.survey);
  EXPECT_FALSE(r.survey->accepted());
  EXPECT_NE(r.survey->fit.error.find("1000"), std::string::npos) << r.survey->fit.error;
  EXPECT_DOUBLE_EQ(r.filter_at_end.dr.metres_per_pulse, session().scenario.metres_per_pulse);
  EXPECT_DOUBLE_EQ(r.filter_at_end.gyro_misalignment_rad, 0.0);
  EXPECT_DOUBLE_EQ(r.navigator_misalignment_rad, 0.0);
}

}  // namespace
}  // namespace plans::daemon
