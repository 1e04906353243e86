#include "daemon/config/equality.hpp"

namespace plans::config::detail {

// Floating-point fields compare with ==: a round trip must reproduce every bit, and a NaN (which no
// valid configuration holds) is rightly unequal to everything.

bool same(const geodesy::Ellipsoid& a, const geodesy::Ellipsoid& b) {
  return a.a_m == b.a_m && a.f == b.f;
}

bool same(const atmosphere::StandardAtmosphere& a, const atmosphere::StandardAtmosphere& b) {
  return a.p0_pa == b.p0_pa && a.a_per_m == b.a_per_m && a.b == b.b;
}

bool same(const geodesy::Position& a, const geodesy::Position& b) {
  return a.lat_rad == b.lat_rad && a.lon_rad == b.lon_rad && a.height_m == b.height_m;
}

bool same(const nav::Markov& a, const nav::Markov& b) {
  return a.tau_s == b.tau_s && a.variance == b.variance;
}

bool same(const nav::ProcessModel& a, const nav::ProcessModel& b) {
  return same(a.map_height, b.map_height) && same(a.baro_height, b.baro_height) &&
         same(a.mag_heading, b.mag_heading) && same(a.gyro_drift, b.gyro_drift) &&
         same(a.gyro_heading, b.gyro_heading) && same(a.speed_factor, b.speed_factor) &&
         a.position_walk_m2_per_s == b.position_walk_m2_per_s;
}

bool same(const nav::DeadReckoningConfig& a, const nav::DeadReckoningConfig& b) {
  return a.metres_per_pulse == b.metres_per_pulse && same(a.ellipsoid, b.ellipsoid) &&
         a.max_interval_s == b.max_interval_s && a.max_speed_mps == b.max_speed_mps;
}

bool same(const nav::MagneticNoise& a, const nav::MagneticNoise& b) {
  return a.low_latitude_field_nt == b.low_latitude_field_nt &&
         a.low_latitude_noise_rad == b.low_latitude_noise_rad &&
         a.gimbal_coefficient_nt_s_per_m == b.gimbal_coefficient_nt_s_per_m;
}

bool same(const transit::TransitModel& a, const transit::TransitModel& b) {
  return a.earth == b.earth && a.earth_rotation == b.earth_rotation &&
         same(a.ellipsoid, b.ellipsoid) && a.inclination_rad == b.inclination_rad &&
         a.orbit_altitude_m == b.orbit_altitude_m &&
         a.orbit_sphere_radius_m == b.orbit_sphere_radius_m && a.mu_m3ps2 == b.mu_m3ps2 &&
         a.earth_rate_radps == b.earth_rate_radps && a.interval_s == b.interval_s &&
         a.interval_phase_s == b.interval_phase_s && a.elevation_mask_rad == b.elevation_mask_rad &&
         a.max_half_window_s == b.max_half_window_s &&
         a.min_fix_elevation_rad == b.min_fix_elevation_rad &&
         a.max_fix_elevation_rad == b.max_fix_elevation_rad && a.min_intervals == b.min_intervals &&
         a.max_position_dop == b.max_position_dop;
}

// The calibrations are no configuration keys (plansd takes them from its database), but a
// configuration carrying one is not the same as one without.
bool same(const std::optional<calibration::MagneticDeviation>& a,
          const std::optional<calibration::MagneticDeviation>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || (a->c0_rad == b->c0_rad && a->a1_rad == b->a1_rad && a->b1_rad == b->b1_rad &&
                a->a2_rad == b->a2_rad && a->b2_rad == b->b2_rad &&
                a->site_declination_rad == b->site_declination_rad);
}

bool same(const nav::NavigatorConfig& a, const nav::NavigatorConfig& b) {
  return same(a.dr, b.dr) && same(a.process, b.process) && a.initial_mode == b.initial_mode &&
         a.dg_fallback_latitude_deg == b.dg_fallback_latitude_deg &&
         a.dg_reset_interval_s == b.dg_reset_interval_s &&
         a.gyrocompass_error_rad == b.gyrocompass_error_rad &&
         a.heading_known_at_start == b.heading_known_at_start &&
         a.settle_window_s == b.settle_window_s && a.settle_spread_rad == b.settle_spread_rad &&
         a.odometer_invalid_walk_m2_per_s == b.odometer_invalid_walk_m2_per_s &&
         a.sensor_timeout_s == b.sensor_timeout_s &&
         a.initial_position_sigma_m == b.initial_position_sigma_m &&
         a.initial_heading_sigma_rad == b.initial_heading_sigma_rad &&
         a.initial_scale_sigma == b.initial_scale_sigma &&
         a.initial_drift_sigma_rad_per_s == b.initial_drift_sigma_rad_per_s &&
         same(a.magnetic_noise, b.magnetic_noise) &&
         a.magnetic_prefilter_samples == b.magnetic_prefilter_samples &&
         a.min_horizontal_field_nt == b.min_horizontal_field_nt &&
         a.field_variation_nt == b.field_variation_nt && a.deviation_residual_rad == b.deviation_residual_rad &&
         a.decimal_year == b.decimal_year &&
         a.field_refresh_m == b.field_refresh_m && a.field_refresh_s == b.field_refresh_s &&
         same(a.atmosphere, b.atmosphere) && a.map_baro_interval_s == b.map_baro_interval_s &&
         a.map_baro_white_sigma_m == b.map_baro_white_sigma_m &&
         a.map_floor_msl_m == b.map_floor_msl_m &&
         a.gnss_sigma_per_vdop_m == b.gnss_sigma_per_vdop_m &&
         a.drift_interval_s == b.drift_interval_s &&
         a.drift_rate_sigma_rad_per_s == b.drift_rate_sigma_rad_per_s &&
         a.gnss_sigma_per_hdop_m == b.gnss_sigma_per_hdop_m &&
         a.gnss_velocity_sigma_mps == b.gnss_velocity_sigma_mps &&
         a.speed_window_s == b.speed_window_s &&
         a.transit_static_sigma_m == b.transit_static_sigma_m &&
         same(a.transit_model, b.transit_model) && a.transit_max_age_s == b.transit_max_age_s &&
         a.gate_sigma == b.gate_sigma && a.gyro_misalignment_rad == b.gyro_misalignment_rad &&
         same(a.magnetic_deviation, b.magnetic_deviation) && a.smoother_interval_s == b.smoother_interval_s;
}

}  // namespace plans::config::detail
