#include "filter/geodesy.hpp"

#include <cmath>

namespace plans::geodesy {

double Ellipsoid::meridional_radius_m(double lat_rad) const {
  const double s = std::sin(lat_rad);
  const double w2 = 1.0 - e2() * s * s;
  return a_m * (1.0 - e2()) / (w2 * std::sqrt(w2));
}

double Ellipsoid::prime_vertical_radius_m(double lat_rad) const {
  const double s = std::sin(lat_rad);
  return a_m / std::sqrt(1.0 - e2() * s * s);
}

double wrap_lon_rad(double lon_rad) {
  double w = std::fmod(lon_rad + pi, 2.0 * pi);
  if (w < 0) w += 2.0 * pi;
  return w - pi;
}

namespace {

// The step in the tangent plane of the nearer pole. The plane's x/y axes are the ECEF x/y axes; the
// vehicle sits at distance rho from the pole along its meridian. Horizontal north there is −(cos λ,
// sin λ) near the north pole and +(cos λ, sin λ) near the south pole; east is (−sin λ, cos λ) at both.
Position polar_plane_step(const Position& from, double vn, double ve, double dt,
                          double radius_m) {
  const double pole_sign = from.lat_rad >= 0 ? 1.0 : -1.0;
  const double rho = radius_m * (pi / 2 - pole_sign * from.lat_rad);
  const double c = std::cos(from.lon_rad);
  const double s = std::sin(from.lon_rad);
  const double px = rho * c - dt * (pole_sign * vn * c + ve * s);
  const double py = rho * s - dt * (pole_sign * vn * s - ve * c);
  const double rho_new = std::hypot(px, py);
  Position to = from;
  to.lat_rad = pole_sign * (pi / 2 - rho_new / radius_m);
  to.lon_rad = rho_new > 0 ? std::atan2(py, px) : from.lon_rad;
  to.lon_rad = wrap_lon_rad(to.lon_rad);
  return to;
}

}  // namespace

Position dr_step(const Ellipsoid& ellipsoid, const Position& from, double vn_mps, double ve_mps,
                 double dt_s, std::optional<double> pitch_rad) {
  if (pitch_rad) {
    const double cp = std::cos(*pitch_rad);
    vn_mps *= cp;
    ve_mps *= cp;
  }
  const double rn = ellipsoid.meridional_radius_m(from.lat_rad) + from.height_m;
  const double re = ellipsoid.prime_vertical_radius_m(from.lat_rad) + from.height_m;

  const double to_pole_m = rn * (pi / 2 - std::abs(from.lat_rad));
  const double step_m = std::hypot(vn_mps, ve_mps) * std::abs(dt_s);
  if (to_pole_m < polar_plane_radius_m || to_pole_m < 10.0 * step_m) {
    return polar_plane_step(from, vn_mps, ve_mps, dt_s, rn);
  }
  Position to = from;
  to.lat_rad = from.lat_rad + vn_mps * dt_s / rn;
  to.lon_rad = wrap_lon_rad(from.lon_rad + ve_mps * dt_s / (re * std::cos(from.lat_rad)));
  return to;
}

}  // namespace plans::geodesy
