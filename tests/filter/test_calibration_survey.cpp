#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "filter/calibration.hpp"
#include "filter/geodesy.hpp"

namespace plans::calibration {
namespace {

using geodesy::deg;
using geodesy::pi;
using ::testing::HasSubstr;

constexpr double kNominalScale = 0.0027;  // m/pulse, the Lear Siegler DMU pickoff (report §3.1.1)

struct Leg {
  double heading_deg;
  double length_m;
};

struct Errors {
  double odometer_over_read = 0;    // the odometer counts (1 + this) times the true distance
  double gyro_cw_of_true_deg = 0;   // gyro heading − true heading
  double height_m = 0;
  double heading_noise_deg = 0;     // white, per 1 s sample
  std::uint64_t seed = 1;
};

// A drive at 10 m/s, 1 Hz samples, turning at 3°/s between legs. The truth is integrated with
// dr_step from the start; the odometer counts whole pulses of a pickoff whose true pulse length is
// nominal/(1 + over_read), reported at the nominal scale; the gyro reads the true heading turned by
// the misalignment, plus noise.
struct Synthetic {
  double start_lat_deg, start_lon_deg, end_lat_deg, end_lon_deg, height_m;
  std::vector<OdometerSample> track;

  SurveyDrive drive() const {
    return {start_lat_deg, start_lon_deg, end_lat_deg, end_lon_deg, height_m, track};
  }
};

Synthetic synthesise(double lat_deg, double lon_deg, const std::vector<Leg>& legs,
                     const Errors& e) {
  std::mt19937_64 rng(e.seed);
  std::normal_distribution<double> noise(0.0, e.heading_noise_deg * deg);
  const auto ellipsoid = geodesy::Ellipsoid::wgs84();
  const double true_pulse_m = kNominalScale / (1 + e.odometer_over_read);
  Synthetic s{lat_deg, lon_deg, 0, 0, e.height_m, {}};
  geodesy::Position p{lat_deg * deg, lon_deg * deg, e.height_m};
  double heading = legs.front().heading_deg;
  double travelled = 0;
  long pulses = 0;
  for (const auto& leg : legs) {
    double done = 0;
    while (done < leg.length_m) {
      const double turn = std::remainder(leg.heading_deg - heading, 360.0);
      heading += std::clamp(turn, -3.0, 3.0);
      constexpr double step = 10.0;
      p = geodesy::dr_step(ellipsoid, p, step * std::cos(heading * deg),
                           step * std::sin(heading * deg), 1.0);
      travelled += step;
      done += step;
      const long now = static_cast<long>(std::floor(travelled / true_pulse_m));
      s.track.push_back({static_cast<double>(now - pulses) * kNominalScale,
                         (heading + e.gyro_cw_of_true_deg) * deg + noise(rng)});
      pulses = now;
    }
  }
  s.end_lat_deg = p.lat_rad / deg;
  s.end_lon_deg = p.lon_rad / deg;
  return s;
}

// Several km with two turns (north-east, east, north).
const std::vector<Leg> kDrive = {{30, 3000}, {75, 2000}, {10, 2000}};

// The brief's drive: 1.5% scale error, 0.8° misalignment, 0.05° of gyro noise, at 65°N, 100°W.
TEST(SurveyCalibration, RecoversScaleAndMisalignment) {
  const auto s = synthesise(65, -100, kDrive, {0.015, -0.8, 0, 0.05, 948});
  const auto cal = calibrate_survey(s.drive());
  ASSERT_TRUE(cal.accepted()) << cal.error;
  ASSERT_TRUE(cal.correction);
  const double k = cal.correction->scale_ratio, mu = cal.correction->misalignment_rad;
  EXPECT_NEAR(k / (1 / 1.015) - 1, 0, 0.0005);
  EXPECT_NEAR(mu / deg, 0.8, 0.02);

  EXPECT_GT(cal.surveyed_distance_m, 6000);
  EXPECT_NEAR(cal.dr_distance_m / cal.surveyed_distance_m, 1.015, 0.0005);
  EXPECT_NEAR(cal.dr_path_length_m, 1.015 * 7000, 1.0);
  EXPECT_GT(cal.misclosure_m, 100);              // 1.5% and 0.8° of ~6.5 km
  EXPECT_LT(cal.corrected_misclosure_m, 1e-3);   // the corrected DR lands on the survey point
  EXPECT_GE(cal.iterations, 2);
  EXPECT_LE(cal.iterations, 6);

  RecordProperty("scale_ratio", std::to_string(k));
  RecordProperty("scale_error_vs_truth_pct", std::to_string((k * 1.015 - 1) * 100));
  RecordProperty("misalignment_deg", std::to_string(mu / deg));
  RecordProperty("misclosure_m", std::to_string(cal.misclosure_m));
  RecordProperty("iterations", std::to_string(cal.iterations));
}

// Edge table: high Arctic, across the antimeridian, in the southern hemisphere, next to the pole,
// on a plateau. No noise: what is left is the method's own error.
TEST(SurveyCalibration, ExactAtAnyLatitudeAndAcrossTheAntimeridian) {
  const std::vector<std::pair<double, double>> places = {
      {65, -100}, {82.5, -62.3}, {74.7, 179.98}, {-77.8, 166.7}, {89.85, 45}, {0, 0}};
  for (const auto& [lat, lon] : places) {
    for (double height : {0.0, 2500.0}) {
      const auto s = synthesise(lat, lon, kDrive, {0.015, -0.8, height, 0, 1});
      const auto cal = calibrate_survey(s.drive());
      ASSERT_TRUE(cal.accepted()) << lat << " " << lon << ": " << cal.error;
      EXPECT_NEAR(cal.correction->scale_ratio * 1.015, 1, 2e-6) << lat << " " << lon;
      EXPECT_NEAR(cal.correction->misalignment_rad / deg, 0.8, 1e-4) << lat << " " << lon;
      EXPECT_LT(cal.corrected_misclosure_m, 1e-3) << lat << " " << lon;
      // 3-4 iterations; ~10 within 20 km of the pole, where the closed form alone is 0.009° off.
      EXPECT_LE(cal.iterations, 12) << lat << " " << lon;
    }
  }
}

// The brief's sign checks: an odometer that under-reads needs k > 1; a gyro reading 1° clockwise of
// the truth has misalignment −1° (true − gyro), the sign of the filter's x5.
TEST(SurveyCalibration, SignConventions) {
  const auto under = calibrate_survey(synthesise(65, -100, kDrive, {-0.02, 0, 0, 0, 1}).drive());
  ASSERT_TRUE(under.accepted()) << under.error;
  EXPECT_GT(under.correction->scale_ratio, 1);
  EXPECT_NEAR(under.correction->scale_ratio, 1 / 0.98, 1e-6);
  EXPECT_NEAR(under.correction->misalignment_rad, 0, 1e-7);

  const auto cw = calibrate_survey(synthesise(65, -100, kDrive, {0, 1.0, 0, 0, 1}).drive());
  ASSERT_TRUE(cw.accepted()) << cw.error;
  EXPECT_NEAR(cw.correction->misalignment_rad / deg, -1.0, 1e-5);
  EXPECT_NEAR(cw.correction->scale_ratio, 1, 1e-6);
  // The DR track is turned clockwise of the truth: its azimuth is larger. (By 0.9992°, not 1°: on
  // the ellipsoid the closed form is off by ~1e-3° over 6 km at 65°N; the refinement removes that.)
  EXPECT_NEAR((cw.dr_azimuth_rad - cw.surveyed_azimuth_rad) / deg, 1.0, 0.002);
}

// Applying the correction to the DR inputs removes the error: the corrected track closes.
TEST(SurveyCalibration, CorrectionAppliedToTheTrackCloses) {
  const auto s = synthesise(70, -120, kDrive, {0.01, 0.5, 0, 0, 3});
  const auto cal = calibrate_survey(s.drive());
  ASSERT_TRUE(cal.accepted()) << cal.error;
  std::vector<OdometerSample> corrected = s.track;
  for (auto& x : corrected) {
    x.distance_m *= cal.correction->scale_ratio;
    x.heading_rad += cal.correction->misalignment_rad;
  }
  auto again = s;
  again.track = corrected;
  const auto second = calibrate_survey(again.drive());
  ASSERT_TRUE(second.accepted()) << second.error;
  EXPECT_NEAR(second.correction->scale_ratio, 1, 1e-9);
  EXPECT_NEAR(second.correction->misalignment_rad, 0, 1e-9);
  EXPECT_LT(second.misclosure_m, 1e-3);
}

TEST(SurveyCalibration, TooShortDriveIsRefusedNamingTheDistance) {
  const auto cal = calibrate_survey(synthesise(65, -100, {{30, 600}}, {0.015, 0, 0, 0, 1}).drive());
  EXPECT_FALSE(cal.accepted());
  EXPECT_FALSE(cal.correction);
  EXPECT_THAT(cal.error, HasSubstr("surveyed distance 600.0 m is shorter than the 1000 m minimum"));
  EXPECT_NEAR(cal.surveyed_distance_m, 600, 0.01);  // diagnostics are still there

  SurveyCalibrationOptions relaxed;
  relaxed.min_surveyed_distance_m = 500;
  EXPECT_TRUE(
      calibrate_survey(synthesise(65, -100, {{30, 600}}, {0.015, 0, 0, 0, 1}).drive(), relaxed)
          .accepted());
}

TEST(SurveyCalibration, ClosedLoopIsRefused) {
  auto s = synthesise(65, -100, {{0, 2000}, {90, 2000}, {180, 2000}, {270, 2000}, {0, 1}}, {});
  s.end_lat_deg = s.start_lat_deg;
  s.end_lon_deg = s.start_lon_deg;
  const auto cal = calibrate_survey(s.drive());
  EXPECT_FALSE(cal.accepted());
  EXPECT_THAT(cal.error, HasSubstr("surveyed distance 0.0 m"));
  EXPECT_THAT(cal.error, HasSubstr("closed loop"));
}

TEST(SurveyCalibration, OutAndBackIsRefusedOnStraightness) {
  const auto cal =
      calibrate_survey(synthesise(65, -100, {{0, 4000}, {180, 2500}}, {0.01, 0, 0, 0, 1}).drive());
  EXPECT_FALSE(cal.accepted());
  EXPECT_THAT(cal.error, HasSubstr("not straight enough"));
  EXPECT_THAT(cal.error, HasSubstr("at least 0.500 needed"));
  EXPECT_LT(cal.dr_distance_m / cal.dr_path_length_m, 0.4);
}

TEST(SurveyCalibration, ImplausibleAnswersAreRefused) {
  auto swapped = synthesise(65, -100, kDrive, {0.01, 0.5, 0, 0, 1});
  std::swap(swapped.start_lat_deg, swapped.end_lat_deg);
  std::swap(swapped.start_lon_deg, swapped.end_lon_deg);
  const auto cal = calibrate_survey(swapped.drive());
  EXPECT_FALSE(cal.accepted());
  EXPECT_THAT(cal.error, HasSubstr("swapped"));

  // The Masstech scale factor (0.2094 m/pulse) configured for a DMU pickoff: 77 times too long.
  auto wrong = synthesise(65, -100, kDrive, {0, 0, 0, 0, 1});
  for (auto& x : wrong.track) x.distance_m *= 0.2094 / kNominalScale;
  EXPECT_THAT(calibrate_survey(wrong.drive()).error, HasSubstr("scale ratio 0.0129"));
}

// The DR integrates at Rn + h: ignoring a 2500 m plateau biases k by h/R (4e-4), most of the 0.05%.
TEST(SurveyCalibration, HeightOfTheDriveMatters) {
  auto s = synthesise(65, -100, kDrive, {0.015, 0, 2500, 0, 1});
  const double right = calibrate_survey(s.drive()).correction->scale_ratio;
  s.height_m = 0;
  const double wrong = calibrate_survey(s.drive()).correction->scale_ratio;
  EXPECT_NEAR(right * 1.015, 1, 1e-6);
  EXPECT_NEAR(wrong / right - 1, -2500 / 6.38e6, 2e-5);
}

TEST(SurveyCalibration, BadInputIsRefusedNamingIt) {
  auto s = synthesise(65, -100, kDrive, {});
  s.track[3].heading_rad = std::nan("");
  EXPECT_THAT(calibrate_survey(s.drive()).error, HasSubstr("sample 3 is not a finite number"));
  s = synthesise(65, -100, kDrive, {});
  s.start_lat_deg = 91;
  EXPECT_THAT(calibrate_survey(s.drive()).error, HasSubstr("start point (91.000000"));
  s.start_lat_deg = 65;
  s.track.clear();
  EXPECT_THAT(calibrate_survey(s.drive()).error, HasSubstr("no samples"));
}

}  // namespace
}  // namespace plans::calibration
