// The ten PLANS measurements (report §6.3–6.4, eq. 31–41; digest §7): each builder turns sensor values
// into a scalar z = H·x + v with its H row and noise variance R, in the error-state sign convention of
// nav_state.hpp (state = true − sensor/DR). The filter applies them with ErrorStateEkf::update.
//
// Heights: all "height" inputs here are above mean sea level (the geoid), as the map and the barometer
// are; convert a GNSS ellipsoidal height with the geoid first.
#pragma once

#include <optional>

#include "filter/nav_state.hpp"
#include "filter/transit.hpp"

namespace plans::nav {

struct ScalarMeasurement {
  double z = 0;
  MeasurementRow h = MeasurementRow::Zero();
  double r = 0;  // variance of v, in z's unit squared
};

// z1 = map height − baro height = −x1 + x2 (once a minute). white_sigma_m: the uncorrelated part of the
// map and baro errors together (map quantisation, transducer noise), 1σ.
ScalarMeasurement map_minus_baro(double map_height_m, double baro_height_m, double white_sigma_m);

// z2 = map height − GNSS height (above MSL) = −x1. R2 = (sigma_per_vdop_m·VDOP)² + map_white_sigma_m².
ScalarMeasurement map_minus_gnss_height(double map_height_m, double gnss_height_msl_m, double vdop,
                                        double sigma_per_vdop_m, double map_white_sigma_m);

// The magnetic-heading noise of eq. 39–41, 1σ in rad:
//   Rs = F·R / ((H + F·R/π)·√N)   static, inversely proportional to the horizontal field H
//   Rd = U·S / (H·√N)             dynamic (gimbal), proportional to speed
//   R3 = Rs² + Rd²                (returned as a variance, rad²)
struct MagneticNoise {
  double low_latitude_field_nt = 60000.0;    // F
  double low_latitude_noise_rad = 140.0 / 60000.0;  // R: F·R ≈ 140 nT of field noise (report §6.4)
  double gimbal_coefficient_nt_s_per_m = 0;  // U, "determined by experiment"; 0 = no dynamic term
};
double magnetic_noise_variance(const MagneticNoise& noise, double horizontal_field_nt, double speed_mps,
                               int samples);

// The prefilter of report §3.2: N samples of (magnetic − gyro) heading averaged into one measurement,
// which removes the vehicle's own turning and reduces white noise by 1/√N. Angles are differenced on
// the circle, so a pair straddling ±180° does not average to nonsense.
class HeadingPrefilter {
 public:
  explicit HeadingPrefilter(int samples = 60);
  // Add one (magnetic heading, gyro heading) pair, rad. Returns the mean difference, wrapped to
  // (−π, π], when `samples` have been collected, and starts over.
  std::optional<double> add(double magnetic_heading_rad, double gyro_heading_rad);
  void reset();
  int samples() const { return samples_; }
  int count() const { return count_; }

 private:
  int samples_;
  int count_ = 0;
  double reference_ = 0;  // the first difference: the others are summed relative to it
  double sum_ = 0;
};

// z3 = prefiltered (magnetic − gyro) heading = −x3 + x5. R3 from magnetic_noise_variance.
ScalarMeasurement magnetic_minus_gyro(double mean_difference_rad, double variance_rad2);

// z4 = (gyro θ(t+dt) − gyro θ(t))/dt while stationary in DG mode = −x4. sigma_rate: 1σ of the
// measured rate, rad/s (gyro resolution and noise over dt).
ScalarMeasurement stationary_drift(double gyro_heading_then_rad, double gyro_heading_now_rad,
                                   double dt_s, double sigma_rate_rad_per_s);

// z5, z6: Transit fix − DR position, metres north and east, with the rows of the sensitivity model:
//   z5 = H51·x1 + H55·x5 + H56·x6 + x7,  z6 = H61·x1 + H65·x5 + H66·x6 + x8
//   [[H55, H56], [H65, H66]] = [[h11, h12], [h21, h22]]·[[−S sin θ, S cos θ], [S cos θ, S sin θ]]
// north_m/east_m: fix − DR in metres; rows from transit::filter_rows of the sensitivity evaluated at
// the supplied velocity (TrueMotion{S cos θ, S sin θ}: the sensitivity depends on the motion itself,
// by about 1 % at 10 m/s, a first-order error if ignored — tested); S, θ the DR speed and heading
// supplied to the receiver during the pass; static_sigma_m the fix's static 1σ (≈50 m dual channel).
// supplied: the filter's estimates when it supplied the height and velocity. The supplied height is
// map + x̂1 and the supplied velocity the DR velocity corrected by x̂5, x̂6, so the fix's error is
// that of (x − x̂): z is shifted by H51·x̂1 + H55·x̂5 + H56·x̂6 (north; likewise east) to stay linear in x.
struct SuppliedEstimate {
  double x1_m = 0, x5_rad = 0, x6 = 0;
};
struct TransitMeasurement {
  ScalarMeasurement north, east;
};
TransitMeasurement transit_fix(double north_m, double east_m, const transit::TransitRows& rows,
                               double speed_mps, double heading_rad, double static_sigma_m,
                               const SuppliedEstimate& supplied = {});

// z7, z8: GNSS position − DR position, metres north and east = x7, x8. sigma_north_m/east_m: 1σ
// (HDOP × the receiver's sigma per unit DOP, or GST's σ).
struct HorizontalPair {
  ScalarMeasurement north, east;
};
HorizontalPair gnss_position(double north_m, double east_m, double sigma_north_m, double sigma_east_m);

// z9, z10: GNSS velocity − DR velocity, m/s:
//   z9 = −S sin θ·x5 + S cos θ·x6,  z10 = S cos θ·x5 + S sin θ·x6
// gnss_vn/ve: the receiver's velocity; S, θ: DR speed and heading at the same time.
HorizontalPair gnss_velocity(double gnss_vn_mps, double gnss_ve_mps, double speed_mps,
                             double heading_rad, double sigma_mps);

}  // namespace plans::nav
