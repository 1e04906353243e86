// Pass reconstruction: the satellite's orbit (or flat-earth track) placed so that the receiver sees
// the reported maximum elevation, direction and side at t = 0; the usable window and count
// boundaries.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "filter/transit.hpp"
#include "filter/transit_detail.hpp"

namespace plans::transit {

namespace detail {

[[noreturn]] void bad(const std::string& field, double value, const std::string& expected) {
  std::ostringstream os;
  os.precision(10);
  os << "transit: " << field << " = " << value << " (expected " << expected << ")";
  throw std::invalid_argument(os.str());
}

}  // namespace detail

using detail::bad;

using geodesy::deg;
using geodesy::pi;

double TransitModel::mean_motion_radps() const {
  const double r = orbit_radius_m();
  return std::sqrt(mu_m3ps2 / (r * r * r));
}

double TransitModel::period_s() const { return 2.0 * pi / mean_motion_radps(); }

std::string_view name(PassStatus status) {
  switch (status) {
    case PassStatus::usable:
      return "usable";
    case PassStatus::no_such_pass:
      return "no_such_pass";
    case PassStatus::too_low:
      return "too_low";
    case PassStatus::too_high:
      return "too_high";
    case PassStatus::too_few_intervals:
      return "too_few_intervals";
  }
  return "?";
}

namespace {


void require(bool ok, const std::string& field, double value, const std::string& expected) {
  if (!ok) bad(field, value, expected);
}

void validate(const TransitPass& pass, const TransitModel& m) {
  const double a = pass.max_elevation_rad;
  require(std::isfinite(a) && a > 0.0 && a < pi / 2, "TransitPass.max_elevation_rad", a,
          "in (0, pi/2) rad, i.e. (0, 90) deg");
  const double lat = pass.fix.lat_rad;
  require(std::isfinite(lat) && std::abs(lat) < pi / 2, "TransitPass.fix.lat_rad", lat,
          "in (-pi/2, pi/2) rad");
  require(std::isfinite(pass.fix.lon_rad), "TransitPass.fix.lon_rad", pass.fix.lon_rad, "finite");
  require(std::isfinite(pass.fix.height_m) && std::abs(pass.fix.height_m) < 100.0e3,
          "TransitPass.fix.height_m", pass.fix.height_m, "finite, |h| < 100 km");
  require(std::isfinite(m.inclination_rad) && m.inclination_rad > 0 && m.inclination_rad < pi,
          "TransitModel.inclination_rad", m.inclination_rad, "in (0, pi)");
  require(std::isfinite(m.orbit_altitude_m) && m.orbit_altitude_m > 100.0e3,
          "TransitModel.orbit_altitude_m", m.orbit_altitude_m, "> 100 km");
  require(std::isfinite(m.orbit_sphere_radius_m) && m.orbit_sphere_radius_m > 0,
          "TransitModel.orbit_sphere_radius_m", m.orbit_sphere_radius_m, "> 0");
  require(std::isfinite(m.mu_m3ps2) && m.mu_m3ps2 > 0, "TransitModel.mu_m3ps2", m.mu_m3ps2, "> 0");
  require(std::isfinite(m.earth_rate_radps), "TransitModel.earth_rate_radps", m.earth_rate_radps,
          "finite");
  require(std::isfinite(m.interval_s) && m.interval_s > 0, "TransitModel.interval_s", m.interval_s,
          "> 0 s");
  require(std::isfinite(m.interval_phase_s), "TransitModel.interval_phase_s", m.interval_phase_s,
          "finite");
  require(std::isfinite(m.elevation_mask_rad) && m.elevation_mask_rad >= 0 &&
              m.elevation_mask_rad < pi / 2,
          "TransitModel.elevation_mask_rad", m.elevation_mask_rad, "in [0, pi/2)");
  require(std::isfinite(m.max_half_window_s) && m.max_half_window_s > 0,
          "TransitModel.max_half_window_s", m.max_half_window_s, "> 0 s");
  require(std::isfinite(m.min_fix_elevation_rad), "TransitModel.min_fix_elevation_rad",
          m.min_fix_elevation_rad, "finite");
  require(std::isfinite(m.max_fix_elevation_rad), "TransitModel.max_fix_elevation_rad",
          m.max_fix_elevation_rad, "finite");
  require(m.min_intervals >= 3, "TransitModel.min_intervals", m.min_intervals,
          ">= 3 (three unknowns)");
  require(std::isfinite(m.max_position_dop) && m.max_position_dop > 0,
          "TransitModel.max_position_dop", m.max_position_dop, "> 0");
}

Eigen::Vector3d up_of(double lat, double lon) {
  return {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
}

Eigen::Vector3d ecef_of(const geodesy::Ellipsoid& e, double lat, double lon, double h) {
  const double n = e.prime_vertical_radius_m(lat);
  return {(n + h) * std::cos(lat) * std::cos(lon), (n + h) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - e.e2()) + h) * std::sin(lat)};
}

// Orbit basis: P towards the ascending node, Q 90° ahead in the plane, hhat = P × Q the orbit
// normal.
struct Basis {
  Eigen::Vector3d p, q, h;
};
Basis basis(double node, double incl) {
  const double co = std::cos(node), so = std::sin(node), ci = std::cos(incl), si = std::sin(incl);
  return {{co, so, 0.0}, {-so * ci, co * ci, si}, {si * so, -si * co, ci}};
}

// Elevation at the fix and its rate (scaled by 1/|v|, dimensionless), at t = 0.
Eigen::Vector2d placement_residual(const PassGeometry& g, double alpha) {
  const Eigen::Vector3d rho = g.satellite_m(0.0) - g.fix_m();
  const Eigen::Vector3d v = g.satellite_velocity_mps(0.0);
  const Eigen::Vector3d up = g.up();
  const double r = rho.norm();
  const double sin_el = up.dot(rho) / r;
  const double rate = (up.dot(v) - sin_el * rho.dot(v) / r) / v.norm();
  return {std::asin(sin_el) - alpha, rate};
}

double bisect_elevation(const PassGeometry& g, double t_inside, double t_outside, double mask) {
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (t_inside + t_outside);
    (g.elevation_rad(mid) > mask ? t_inside : t_outside) = mid;
  }
  return t_inside;
}

}  // namespace

Eigen::Vector3d PassGeometry::satellite_m(double t_s) const {
  if (model_.earth == EarthModel::flat) return flat_start_m_ + flat_velocity_mps_ * t_s;
  const Basis b = basis(node_rad_, model_.inclination_rad);
  const double u = u0_rad_ + model_.mean_motion_radps() * t_s;
  const Eigen::Vector3d eci = model_.orbit_radius_m() * (std::cos(u) * b.p + std::sin(u) * b.q);
  if (!model_.earth_rotation) return eci;
  const double th = model_.earth_rate_radps * t_s, c = std::cos(th), s = std::sin(th);
  return {c * eci.x() + s * eci.y(), -s * eci.x() + c * eci.y(), eci.z()};
}

Eigen::Vector3d PassGeometry::satellite_velocity_mps(double t_s) const {
  if (model_.earth == EarthModel::flat) return flat_velocity_mps_;
  const Basis b = basis(node_rad_, model_.inclination_rad);
  const double n = model_.mean_motion_radps();
  const double u = u0_rad_ + n * t_s;
  const Eigen::Vector3d v_eci =
      model_.orbit_radius_m() * n * (-std::sin(u) * b.p + std::cos(u) * b.q);
  if (!model_.earth_rotation) return v_eci;
  const double w = model_.earth_rate_radps;
  const double th = w * t_s, c = std::cos(th), s = std::sin(th);
  const Eigen::Vector3d v_rot{c * v_eci.x() + s * v_eci.y(), -s * v_eci.x() + c * v_eci.y(),
                              v_eci.z()};
  const Eigen::Vector3d pos = satellite_m(t_s);
  return v_rot - w * Eigen::Vector3d::UnitZ().cross(pos);
}

double PassGeometry::elevation_rad(double t_s) const {
  const Eigen::Vector3d rho = satellite_m(t_s) - fix_m_;
  return std::asin(std::clamp(up_.dot(rho) / rho.norm(), -1.0, 1.0));
}

PassGeometry reconstruct_pass(const TransitPass& pass, const TransitModel& model) {
  validate(pass, model);
  PassGeometry g;
  g.pass_ = pass;
  g.model_ = model;
  const double alpha = pass.max_elevation_rad;
  const double lat = pass.fix.lat_rad, lon = pass.fix.lon_rad, h0 = pass.fix.height_m;
  const double incl = model.inclination_rad;
  const bool want_north = pass.direction == Direction::northbound;
  const bool want_east = pass.side == Side::east;

  if (model.earth == EarthModel::flat) {
    g.fix_m_ = {0.0, 0.0, h0};
    g.up_ = Eigen::Vector3d::UnitZ();
    const double sin_a = std::cos(incl) / std::cos(lat);
    const double height_above = model.orbit_altitude_m - h0;
    if (std::abs(sin_a) > 1.0 || height_above <= 0) {
      g.status_ = PassStatus::no_such_pass;
      return g;
    }
    const double asc = std::asin(sin_a);
    const double heading = want_north ? asc : pi - asc;
    const double psi = ((std::cos(heading) > 0) == want_east) ? heading + pi / 2 : heading - pi / 2;
    const double d = height_above / std::tan(alpha);
    g.flat_start_m_ = {d * std::sin(psi), d * std::cos(psi), model.orbit_altitude_m};
    const double speed = std::sqrt(model.mu_m3ps2 / model.orbit_radius_m());
    g.flat_velocity_mps_ = speed * Eigen::Vector3d(std::sin(heading), std::cos(heading), 0.0);
    g.psi_rad_ = std::fmod(psi + 4 * pi, 2 * pi);
  } else {
    g.fix_m_ = ecef_of(model.ellipsoid, lat, lon, h0);
    g.up_ = up_of(lat, lon);
    const Eigen::Vector3d east{-std::sin(lon), std::cos(lon), 0.0};
    // Spherical, non-rotating start: the orbit plane at cross-track angle gamma from the fix.
    const double big_r = g.fix_m_.norm(), r = model.orbit_radius_m();
    const Eigen::Vector3d rhat = g.fix_m_ / big_r;
    const double gamma = std::acos(big_r * std::cos(alpha) / r) - alpha;
    const double rho_xy = std::hypot(rhat.x(), rhat.y()), lon_c = std::atan2(rhat.y(), rhat.x());
    bool found = false;
    for (const double sigma : {1.0, -1.0}) {
      const double arg =
          (sigma * std::sin(gamma) - rhat.z() * std::cos(incl)) / (std::sin(incl) * rho_xy);
      if (std::abs(arg) > 1.0) continue;
      for (const double theta : {std::asin(arg), pi - std::asin(arg)}) {
        const Basis b = basis(lon_c + theta, incl);
        const Eigen::Vector3d s = (rhat - rhat.dot(b.h) * b.h).normalized();
        const bool north = b.h.cross(s).z() > 0, is_east = east.dot(s) > 0;
        if (north == want_north && is_east == want_east && !found) {
          g.node_rad_ = lon_c + theta;
          g.u0_rad_ = std::atan2(s.dot(b.q), s.dot(b.p));
          found = true;
        }
      }
    }
    if (!found) {
      g.status_ = PassStatus::no_such_pass;
      return g;
    }
    // Newton on (node, u0) with a central-difference Jacobian.
    bool converged = false;
    for (int it = 0; it < 40 && !converged; ++it) {
      const Eigen::Vector2d f = placement_residual(g, alpha);
      Eigen::Matrix2d jac;
      const double step = 1e-6;
      for (int k = 0; k < 2; ++k) {
        PassGeometry gp = g, gm = g;
        (k == 0 ? gp.node_rad_ : gp.u0_rad_) += step;
        (k == 0 ? gm.node_rad_ : gm.u0_rad_) -= step;
        jac.col(k) = (placement_residual(gp, alpha) - placement_residual(gm, alpha)) / (2 * step);
      }
      const Eigen::Vector2d dx = -jac.fullPivLu().solve(f);
      if (!dx.allFinite()) break;
      g.node_rad_ += dx(0);
      g.u0_rad_ += dx(1);
      converged = dx.norm() < 1e-13 || placement_residual(g, alpha).norm() < 1e-14;
    }
    const Eigen::Vector3d sat = g.satellite_m(0.0);
    if (!converged || placement_residual(g, alpha).norm() > 1e-10 ||
        (g.satellite_velocity_mps(0.0).z() > 0) != want_north) {
      g.status_ = PassStatus::no_such_pass;
      return g;
    }
    const auto& e = model.ellipsoid;
    const GeographicLib::Geocentric earth(e.a_m, e.f);
    double sub_lat = 0, sub_lon = 0, sub_h = 0;
    earth.Reverse(sat.x(), sat.y(), sat.z(), sub_lat, sub_lon, sub_h);
    const GeographicLib::Geodesic geod(e.a_m, e.f);
    double s12 = 0, azi1 = 0, azi2 = 0;
    geod.Inverse(lat / deg, lon / deg, sub_lat, sub_lon, s12, azi1, azi2);
    g.psi_rad_ = std::fmod(azi1 * deg + 4 * pi, 2 * pi);
    if ((std::sin(g.psi_rad_) > 0) != want_east) {
      g.status_ = PassStatus::no_such_pass;
      return g;
    }
  }

  // Usable window: elevation above the mask, at most ±max_half_window_s.
  const double mask = model.elevation_mask_rad, half = model.max_half_window_s;
  if (alpha > mask) {
    g.window_end_s_ = g.elevation_rad(half) > mask ? half : bisect_elevation(g, 0.0, half, mask);
    g.window_begin_s_ =
        g.elevation_rad(-half) > mask ? -half : bisect_elevation(g, 0.0, -half, mask);
  }
  const double dt = model.interval_s, ph = model.interval_phase_s;
  const double k_first = std::ceil((g.window_begin_s_ - ph) / dt);
  const double k_last = std::floor((g.window_end_s_ - ph) / dt);
  for (double k = k_first; k <= k_last; k += 1.0) g.boundaries_s_.push_back(ph + k * dt);
  const int intervals = static_cast<int>(g.boundaries_s_.size()) - 1;

  if (alpha < model.min_fix_elevation_rad) {
    g.status_ = PassStatus::too_low;
  } else if (alpha > model.max_fix_elevation_rad) {
    g.status_ = PassStatus::too_high;
  } else if (intervals < model.min_intervals) {
    g.status_ = PassStatus::too_few_intervals;
  } else {
    g.status_ = PassStatus::usable;
  }
  return g;
}

ReceiverPoint receiver_point(const PassGeometry& g, const ReceiverTrack& track, double t_s) {
  const double north = track.north_m + track.vn_mps * t_s;
  const double east = track.east_m + track.ve_mps * t_s;
  const double h = track.height_m;
  if (g.model().earth == EarthModel::flat) {
    return {{east, north, h},
            Eigen::Vector3d::UnitY(),
            Eigen::Vector3d::UnitX(),
            Eigen::Vector3d::UnitZ()};
  }
  const auto& e = g.model().ellipsoid;
  const auto& fix = g.pass().fix;
  const double m0 = e.meridional_radius_m(fix.lat_rad) + fix.height_m;
  const double n0 = (e.prime_vertical_radius_m(fix.lat_rad) + fix.height_m) * std::cos(fix.lat_rad);
  const double lat = fix.lat_rad + north / m0, lon = fix.lon_rad + east / n0;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  const Eigen::Vector3d nhat{-sl * co, -sl * so, cl}, ehat{-so, co, 0.0};
  return {ecef_of(e, lat, lon, h), (e.meridional_radius_m(lat) + h) / m0 * nhat,
          (e.prime_vertical_radius_m(lat) + h) * cl / n0 * ehat, up_of(lat, lon)};
}

}  // namespace plans::transit
