// The calibration drive procedure on its own (daemon/core/calibration_drive.hpp), fed by hand: the
// command states, the pairing of flux readings with the gyro heading at their time, the survey's
// increments at the scale in force and its refusal of a drive with lost odometer readings; and
// through a FilterCore, the refusals before the filter runs and in directional-gyro mode.
#include "daemon/core/calibration_drive.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "daemon/core/filter_core.hpp"
#include "filter/geodesy.hpp"

namespace plans::daemon {
namespace {

using geodesy::deg;
using geodesy::pi;

// A swing with the flux valve 2° + 3°·sin θ off, the gyro at 4 Hz and the flux at 1 Hz a tenth
// of a second after each gyro reading, turning at 3°/s: a pair taken with the previous gyro reading
// would be 0.3° off; the interpolation lands on the heading at the flux's time.
void feed_circle(CalibrationDrive& d, double turns, double t0 = 0.0) {
  const double rate = 3.0 * deg;
  const double end = turns * 2 * pi / rate;
  for (double t = 0; t <= end; t += 0.25) {
    d.on_gyro(t0 + t, std::fmod(rate * t, 2 * pi));
    if (std::fmod(t, 1.0) == 0.0) {
      const double tf = t + 0.1;
      const double truth = rate * tf;
      d.on_flux(t0 + tf, std::fmod(truth + 2 * deg + 3 * deg * std::sin(truth) + 4 * pi, 2 * pi));
    }
  }
}

TEST(CalibrationDrive, CommandsInTheWrongStateAreRefused) {
  CalibrationDrive d;
  EXPECT_THROW(d.stop_magnetic(0), DriveRefused);
  EXPECT_THROW(d.cancel_magnetic(), DriveRefused);
  EXPECT_THROW(d.stop_survey(0, 45, -75, 0), DriveRefused);
  EXPECT_THROW(d.cancel_survey(), DriveRefused);
  d.start_magnetic(0, 45, -75, 0);
  EXPECT_TRUE(d.magnetic_open());
  try {
    d.start_magnetic(1, 45, -75, 0);
    ADD_FAILURE() << "a second start was taken";
  } catch (const DriveRefused& e) {
    EXPECT_NE(std::string(e.what()).find("already collecting"), std::string::npos) << e.what();
  }
  d.start_survey(0, 45, -75, 0, 0.2, 0);  // the two drives are independent
  EXPECT_THROW(d.start_survey(1, 45, -75, 0, 0.2, 0), DriveRefused);
  d.cancel_magnetic();
  d.cancel_survey();
  EXPECT_FALSE(d.magnetic_open());
  EXPECT_FALSE(d.survey_open());
}

TEST(CalibrationDrive, FluxReadingsPairWithTheGyroHeadingAtTheirTime) {
  CalibrationDrive d;
  feed_circle(d, 0.5);  // before the start: nothing kept
  d.start_magnetic(1000, 45, -75, 0);
  EXPECT_EQ(d.magnetic_samples(), 0u);
  feed_circle(d, 2.0, 1000);
  EXPECT_EQ(d.magnetic_samples(), 240u);  // the 241st waits for a gyro reading after it
  const auto r = d.stop_magnetic(1000 + 240);
  ASSERT_TRUE(r.fit.accepted()) << r.fit.error;
  EXPECT_NEAR(r.fit.deviation->c0_rad / deg, 2.0, 1e-6);
  EXPECT_NEAR(r.fit.deviation->a1_rad / deg, 3.0, 1e-6);
  EXPECT_NEAR(r.fit.residual_rms_rad / deg, 0.0, 1e-6);  // exact: the pairs carry no turn error
  EXPECT_EQ(r.bins_filled, 36u);
  EXPECT_DOUBLE_EQ(r.duration_s, 240.0);
  EXPECT_FALSE(d.magnetic_open());
}

TEST(CalibrationDrive, AHalfCircleIsRefusedWithTheCoverage) {
  CalibrationDrive d;
  d.start_magnetic(0, 45, -75, -13 * deg);
  feed_circle(d, 0.5);
  const auto r = d.stop_magnetic(60);
  EXPECT_FALSE(r.fit.accepted());
  EXPECT_FALSE(r.fit.deviation);
  EXPECT_NE(r.fit.error.find("samples"), std::string::npos) << r.fit.error;  // 61 < 72 first
  EXPECT_DOUBLE_EQ(r.declination_rad, -13 * deg);
}

// A straight drive east at 45°N, 1 m a step at the scale in force, heading 90° + 0.5° of gyro error.
nav::DrStepResult step(double distance_m) {
  nav::DrStepResult r;
  r.outcome = nav::DrOutcome::integrated;
  r.distance_m = distance_m;
  return r;
}

// Where `steps` steps of step_m on a constant heading from 45°N 0°E end (the DR's own integration).
geodesy::Position drive_to(double step_m, double heading_rad, int steps) {
  geodesy::Position p{45.0 * deg, 0.0, 0.0};
  for (int i = 0; i < steps; ++i) {
    p = geodesy::dr_step(geodesy::Ellipsoid::wgs84(), p, step_m * std::cos(heading_rad), step_m * std::sin(heading_rad), 1.0);
  }
  return p;
}

TEST(CalibrationDrive, TheSurveyUsesTheScaleInForceAndAddsToWhatIsInForce) {
  CalibrationDrive d;
  d.start_survey(0, 45.0, 0.0, 0.0, 0.2, 0.1 * deg);
  // The DR runs with a refined scale of 0.21 m/pulse; in force is 0.2: each 1.05 m step is 1 m.
  for (int i = 0; i < 1500; ++i) d.on_odometer(step(1.05), 0.2, 0.21, 90.0 * deg);
  // The truth: 1 % further, on an azimuth 0.5° north of the DR's east.
  const auto end = drive_to(1.01, 89.5 * deg, 1500);
  const auto r = d.stop_survey(300, end.lat_rad / deg, end.lon_rad / deg, 0.0);
  ASSERT_TRUE(r.accepted()) << r.fit.error;
  EXPECT_EQ(r.increments, 1500u);
  EXPECT_NEAR(r.fit.correction->scale_ratio, 1.01, 1e-4);
  EXPECT_NEAR(r.new_metres_per_pulse, 0.2 * 1.01, 2e-5);
  EXPECT_NEAR(r.fit.correction->misalignment_rad / deg, -0.5, 0.01);
  EXPECT_NEAR(r.new_misalignment_rad / deg, 0.1 - 0.5, 0.01);
  EXPECT_DOUBLE_EQ(r.old_metres_per_pulse, 0.2);
}

TEST(CalibrationDrive, ASurveyThatLostOdometerReadingsIsRefused) {
  CalibrationDrive d;
  d.start_survey(0, 45.0, 0.0, 0.0, 0.2, 0.0);
  for (int i = 0; i < 1500; ++i) d.on_odometer(step(1.0), 0.2, 0.2, 90.0 * deg);
  nav::DrStepResult gap;
  gap.outcome = nav::DrOutcome::gap;
  d.on_odometer(gap, 0.2, 0.2, 90.0 * deg);
  const auto end = drive_to(1.0, 90.0 * deg, 1500);
  const auto r = d.stop_survey(300, end.lat_rad / deg, end.lon_rad / deg, 0.0);
  EXPECT_FALSE(r.accepted());
  EXPECT_EQ(r.odometer_gaps, 1);
  EXPECT_NE(r.fit.error.find("missed 1 reading"), std::string::npos) << r.fit.error;
  EXPECT_DOUBLE_EQ(r.new_metres_per_pulse, 0.0);
}

TEST(CalibrationDrive, OnAFilterCoreTheDrivesNeedARunningGyrocompassFilter) {
  CoreConfig config;
  FilterCore idle(config, nullptr, nullptr);
  EXPECT_THROW(start_magnetic_drive(idle), DriveRefused);  // not started
  EXPECT_THROW(start_survey_drive(idle, 45, -75), DriveRefused);

  config.start = geodesy::Position{45 * deg, -75 * deg, 0};
  FilterCore no_model(config, nullptr, nullptr);
  no_model.advance(bus::bus_time(10.0));
  try {
    start_magnetic_drive(no_model);
    ADD_FAILURE() << "a swing without a magnetic model was started";
  } catch (const DriveRefused& e) {
    EXPECT_NE(std::string(e.what()).find("magnetic model"), std::string::npos) << e.what();
  }
  start_survey_drive(no_model, 45, -75);  // the survey needs no model
  EXPECT_TRUE(no_model.calibration_drive().survey_open());

  config.filter.initial_mode = nav::GyroMode::directional;
  FilterCore dg(config, nullptr, nullptr);
  dg.advance(bus::bus_time(10.0));
  EXPECT_THROW(start_survey_drive(dg, 45, -75), DriveRefused);
}

TEST(CalibrationDrive, AppliedCalibrationsReachTheRunningNavigatorAndTheConfiguration) {
  CoreConfig config;
  config.start = geodesy::Position{45 * deg, -75 * deg, 0};
  FilterCore core(config, nullptr, nullptr);
  core.advance(bus::bus_time(10.0));
  core.apply_metres_per_pulse(0.2);
  core.apply_gyro_misalignment(0.5 * deg);
  calibration::MagneticDeviation dev;
  dev.c0_rad = 1 * deg;
  core.apply_magnetic_deviation(dev);
  const auto& n = core.navigator()->navigator();
  EXPECT_DOUBLE_EQ(n.dead_reckoner().metres_per_pulse(), 0.2);
  EXPECT_DOUBLE_EQ(n.config().gyro_misalignment_rad, 0.5 * deg);
  ASSERT_TRUE(n.config().magnetic_deviation);
  EXPECT_DOUBLE_EQ(n.config().magnetic_deviation->c0_rad, 1 * deg);
  EXPECT_DOUBLE_EQ(core.filter_config().dr.metres_per_pulse, 0.2);
  EXPECT_DOUBLE_EQ(core.filter_config().gyro_misalignment_rad, 0.5 * deg);
  ASSERT_TRUE(core.filter_config().magnetic_deviation);
}

}  // namespace
}  // namespace plans::daemon
