#include "filter/measurements.hpp"

#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace plans::nav {
namespace {

double wrap_pi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

ScalarMeasurement scalar(double z, std::initializer_list<std::pair<int, double>> row, double r) {
  ScalarMeasurement m;
  m.z = z;
  for (const auto& [i, v] : row) m.h(i) = v;
  m.r = r;
  return m;
}

// ∂(true − DR velocity)/∂(x5, x6) at the DR speed and heading: the matrix G of the digest.
struct VelocityJacobian {
  double n5, n6, e5, e6;
};
VelocityJacobian velocity_jacobian(double s, double th) {
  return {-s * std::sin(th), s * std::cos(th), s * std::cos(th), s * std::sin(th)};
}

}  // namespace

ScalarMeasurement map_minus_baro(double map_height_m, double baro_height_m, double white_sigma_m) {
  return scalar(map_height_m - baro_height_m, {{kMapHeight, -1.0}, {kBaroHeight, 1.0}},
                white_sigma_m * white_sigma_m);
}

ScalarMeasurement map_minus_gnss_height(double map_height_m, double gnss_height_msl_m, double vdop,
                                        double sigma_per_vdop_m, double map_white_sigma_m) {
  const double sv = sigma_per_vdop_m * vdop;
  return scalar(map_height_m - gnss_height_msl_m, {{kMapHeight, -1.0}},
                sv * sv + map_white_sigma_m * map_white_sigma_m);
}

double magnetic_noise_variance(const MagneticNoise& n, double h_nt, double speed_mps, int samples) {
  if (!(h_nt >= 0.0) || samples < 1) {
    throw std::invalid_argument("magnetic noise needs H >= 0 nT and at least one sample");
  }
  const double fr = n.low_latitude_field_nt * n.low_latitude_noise_rad;
  const double root_n = std::sqrt(static_cast<double>(samples));
  const double rs = fr / ((h_nt + fr / std::numbers::pi) * root_n);
  // With H → 0 the dynamic term has no bound of its own; cap it at π like the static one.
  const double rd = h_nt > 0.0 ? std::min(std::numbers::pi, n.gimbal_coefficient_nt_s_per_m *
                                                                std::abs(speed_mps) / (h_nt * root_n))
                               : (n.gimbal_coefficient_nt_s_per_m > 0.0 ? std::numbers::pi : 0.0);
  return rs * rs + rd * rd;
}

HeadingPrefilter::HeadingPrefilter(int samples) : samples_(samples) {
  if (samples < 1) throw std::invalid_argument("heading prefilter needs at least one sample");
}

void HeadingPrefilter::reset() {
  count_ = 0;
  sum_ = 0;
}

std::optional<double> HeadingPrefilter::add(double magnetic_heading_rad, double gyro_heading_rad) {
  const double d = wrap_pi(magnetic_heading_rad - gyro_heading_rad);
  if (count_ == 0) reference_ = d;
  sum_ += wrap_pi(d - reference_);
  if (++count_ < samples_) return std::nullopt;
  const double mean = wrap_pi(reference_ + sum_ / count_);
  reset();
  return mean;
}

ScalarMeasurement magnetic_minus_gyro(double mean_difference_rad, double variance_rad2) {
  return scalar(wrap_pi(mean_difference_rad), {{kMagHeading, -1.0}, {kGyroHeading, 1.0}},
                variance_rad2);
}

ScalarMeasurement stationary_drift(double then_rad, double now_rad, double dt_s, double sigma) {
  assert(dt_s > 0.0);
  return scalar(wrap_pi(now_rad - then_rad) / dt_s, {{kGyroDrift, -1.0}}, sigma * sigma);
}

TransitMeasurement transit_fix(double north_m, double east_m, const transit::TransitRows& rows,
                               double speed_mps, double heading_rad, double static_sigma_m,
                               const SuppliedEstimate& supplied) {
  const auto g = velocity_jacobian(speed_mps, heading_rad);
  const double h55 = rows.h11 * g.n5 + rows.h12 * g.e5;
  const double h56 = rows.h11 * g.n6 + rows.h12 * g.e6;
  const double h65 = rows.h21 * g.n5 + rows.h22 * g.e5;
  const double h66 = rows.h21 * g.n6 + rows.h22 * g.e6;
  const double r = static_sigma_m * static_sigma_m;
  const auto& e = supplied;
  return {scalar(north_m + rows.h51 * e.x1_m + h55 * e.x5_rad + h56 * e.x6,
                 {{kMapHeight, rows.h51}, {kGyroHeading, h55}, {kSpeedFactor, h56}, {kNorth, 1.0}}, r),
          scalar(east_m + rows.h61 * e.x1_m + h65 * e.x5_rad + h66 * e.x6,
                 {{kMapHeight, rows.h61}, {kGyroHeading, h65}, {kSpeedFactor, h66}, {kEast, 1.0}}, r)};
}

HorizontalPair gnss_position(double north_m, double east_m, double sigma_north_m, double sigma_east_m) {
  return {scalar(north_m, {{kNorth, 1.0}}, sigma_north_m * sigma_north_m),
          scalar(east_m, {{kEast, 1.0}}, sigma_east_m * sigma_east_m)};
}

HorizontalPair gnss_velocity(double gnss_vn_mps, double gnss_ve_mps, double speed_mps,
                             double heading_rad, double sigma_mps) {
  const auto g = velocity_jacobian(speed_mps, heading_rad);
  const double r = sigma_mps * sigma_mps;
  return {scalar(gnss_vn_mps - speed_mps * std::cos(heading_rad),
                 {{kGyroHeading, g.n5}, {kSpeedFactor, g.n6}}, r),
          scalar(gnss_ve_mps - speed_mps * std::sin(heading_rad),
                 {{kGyroHeading, g.e5}, {kSpeedFactor, g.e6}}, r)};
}

}  // namespace plans::nav
