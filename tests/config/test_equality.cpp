// Exact comparison of the filter's configuration (daemon/config/equality.cpp) and FilterConfig's
// ==.
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "daemon/config/config.hpp"
#include "daemon/config/equality.hpp"

namespace plans::config::detail {
namespace {

using Change = std::function<void(nav::NavigatorConfig&)>;

// One change per field of NavigatorConfig and of the structs inside it.
const std::vector<Change>& changes() {
  static const std::vector<Change> all{
      [](auto& c) { c.dr.metres_per_pulse *= 2; },
      [](auto& c) { c.dr.ellipsoid = geodesy::Ellipsoid::wgs72(); },
      [](auto& c) { c.dr.ellipsoid.f *= 2; },
      [](auto& c) { c.dr.max_interval_s += 1; },
      [](auto& c) { c.dr.max_speed_mps += 1; },
      [](auto& c) { c.process.map_height.tau_s += 1; },
      [](auto& c) { c.process.map_height.variance += 1; },
      [](auto& c) { c.process.baro_height.tau_s += 1; },
      [](auto& c) { c.process.baro_height.variance += 1; },
      [](auto& c) { c.process.mag_heading.variance *= 2; },
      [](auto& c) { c.process.mag_heading.tau_s += 1; },
      [](auto& c) { c.process.gyro_drift.variance *= 2; },
      [](auto& c) { c.process.gyro_drift.tau_s += 1; },
      [](auto& c) { c.process.gyro_heading.variance *= 2; },
      [](auto& c) { c.process.gyro_heading.tau_s += 1; },
      [](auto& c) { c.process.speed_factor.variance *= 2; },
      [](auto& c) { c.process.speed_factor.tau_s += 1; },
      [](auto& c) { c.process.position_walk_m2_per_s += 1; },
      [](auto& c) { c.initial_mode = nav::GyroMode::directional; },
      [](auto& c) { c.dg_fallback_latitude_deg += 1; },
      [](auto& c) { c.dg_reset_interval_s += 1; },
      [](auto& c) { c.gyrocompass_error_rad *= 2; },
      [](auto& c) { c.heading_known_at_start = !c.heading_known_at_start; },
      [](auto& c) { c.settle_window_s += 1; },
      [](auto& c) { c.settle_spread_rad *= 2; },
      [](auto& c) { c.odometer_invalid_walk_m2_per_s += 1; },
      [](auto& c) { c.sensor_timeout_s[4] += 1; },
      [](auto& c) { c.initial_position_sigma_m += 1; },
      [](auto& c) { c.initial_heading_sigma_rad *= 2; },
      [](auto& c) { c.initial_scale_sigma *= 2; },
      [](auto& c) { c.initial_drift_sigma_rad_per_s *= 2; },
      [](auto& c) { c.magnetic_noise.low_latitude_field_nt += 1; },
      [](auto& c) { c.magnetic_noise.low_latitude_noise_rad *= 2; },
      [](auto& c) { c.magnetic_noise.gimbal_coefficient_nt_s_per_m += 1; },
      [](auto& c) { c.magnetic_prefilter_samples += 1; },
      [](auto& c) { c.min_horizontal_field_nt += 1; },
      [](auto& c) { c.field_variation_nt += 1; },
      [](auto& c) { c.decimal_year += 1; },
      [](auto& c) { c.field_refresh_m += 1; },
      [](auto& c) { c.field_refresh_s += 1; },
      [](auto& c) { c.atmosphere = atmosphere::StandardAtmosphere::report_1986(); },
      [](auto& c) { c.atmosphere.p0_pa += 1; },
      [](auto& c) { c.map_baro_interval_s += 1; },
      [](auto& c) { c.map_baro_white_sigma_m += 1; },
      [](auto& c) { c.map_floor_msl_m += 1; },
      [](auto& c) { c.gnss_sigma_per_vdop_m += 1; },
      [](auto& c) { c.drift_interval_s += 1; },
      [](auto& c) { c.drift_rate_sigma_rad_per_s *= 2; },
      [](auto& c) { c.gnss_sigma_per_hdop_m += 1; },
      [](auto& c) { c.gnss_velocity_sigma_mps += 1; },
      [](auto& c) { c.speed_window_s += 1; },
      [](auto& c) { c.transit_static_sigma_m += 1; },
      [](auto& c) { c.transit_model.earth = transit::EarthModel::flat; },
      [](auto& c) { c.transit_model.earth_rotation = false; },
      [](auto& c) { c.transit_model.ellipsoid.a_m += 1; },
      [](auto& c) { c.transit_model.inclination_rad *= 0.9; },
      [](auto& c) { c.transit_model.orbit_altitude_m += 1; },
      [](auto& c) { c.transit_model.orbit_sphere_radius_m += 1; },
      [](auto& c) { c.transit_model.mu_m3ps2 *= 1.01; },
      [](auto& c) { c.transit_model.earth_rate_radps *= 1.01; },
      [](auto& c) { c.transit_model.interval_s += 1; },
      [](auto& c) { c.transit_model.interval_phase_s += 1; },
      [](auto& c) { c.transit_model.elevation_mask_rad *= 2; },
      [](auto& c) { c.transit_model.max_half_window_s += 1; },
      [](auto& c) { c.transit_model.min_fix_elevation_rad *= 2; },
      [](auto& c) { c.transit_model.max_fix_elevation_rad *= 0.5; },
      [](auto& c) { c.transit_model.min_intervals += 1; },
      [](auto& c) { c.transit_model.max_position_dop += 1; },
      [](auto& c) { c.transit_max_age_s += 1; },
      [](auto& c) { c.gate_sigma[6] += 1; },
      [](auto& c) { c.deviation_residual_rad += 0.01; },
      [](auto& c) { c.smoother_interval_s += 1; },
  };
  return all;
}

TEST(Same, NoticesAChangeInAnyNavigatorField) {
  const nav::NavigatorConfig base;
  EXPECT_TRUE(same(base, nav::NavigatorConfig{}));
  for (std::size_t i = 0; i < changes().size(); ++i) {
    nav::NavigatorConfig changed = base;
    changes()[i](changed);
    EXPECT_FALSE(same(base, changed)) << "change " << i;
    EXPECT_TRUE(same(changed, changed)) << "change " << i;
  }
}

// equality.cpp names every field of these structs. A new field there must be added to same() (and,
// if users should set it, to the schema and etc/plansd.toml); this fails to say so. Sizes on LP64.
TEST(Same, KnowsEveryNavigatorField) {
  // 728 with the calibrations (magnetic_deviation, gyro_misalignment_rad), which are compared but
  // come from the database, not from keys, and deviation_residual_rad and smoother_interval_s, which
  // are compared but have no key yet (their defaults: docs/filter-tuning.md).
  EXPECT_EQ(sizeof(nav::NavigatorConfig), 736U) << "NavigatorConfig changed: update daemon/config";
  EXPECT_EQ(sizeof(nav::ProcessModel), 104U) << "ProcessModel changed: update daemon/config";
  EXPECT_EQ(sizeof(transit::TransitModel), 128U) << "TransitModel changed: update daemon/config";
  EXPECT_EQ(sizeof(nav::DeadReckoningConfig), 40U) << "DeadReckoningConfig changed";
  EXPECT_EQ(sizeof(nav::MagneticNoise), 24U) << "MagneticNoise changed: update daemon/config";
}

TEST(FilterConfigEquality, ComparesStartModelAndCheckpoint) {
  const FilterConfig base;
  FilterConfig other = base;
  EXPECT_TRUE(base == other);
  other.start = geodesy::Position{0.1, 0.2, 3.0};
  EXPECT_FALSE(base == other);
  FilterConfig moved = other;
  moved.start->height_m += 1;
  EXPECT_FALSE(moved == other);
  other = base;
  other.magnetic_model = "igrf14";
  EXPECT_FALSE(base == other);
  other = base;
  other.late_fix.checkpoint_interval_s += 1;
  EXPECT_FALSE(base == other);
  other = base;
  other.navigator.gate_sigma[0] = 1;
  EXPECT_FALSE(base == other);
  other = base;
  other.navigator.magnetic_deviation = calibration::MagneticDeviation{};
  EXPECT_FALSE(base == other);
  FilterConfig calibrated = other;
  EXPECT_TRUE(calibrated == other);
  calibrated.navigator.magnetic_deviation->b2_rad = 0.01;
  EXPECT_FALSE(calibrated == other);
  other = base;
  other.navigator.gyro_misalignment_rad = 0.01;
  EXPECT_FALSE(base == other);
}

}  // namespace
}  // namespace plans::config::detail
