#include "sim/transit_sky.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace plans::sim {

Constellation::Constellation(std::vector<Satellite> satellites, const transit::TransitModel& model)
    : satellites_(std::move(satellites)), model_(model) {
  if (satellites_.empty()) throw std::invalid_argument("a constellation needs at least one satellite");
}

Constellation Constellation::random(int n, const transit::TransitModel& model, Gaussian& rng) {
  if (n < 1) throw std::invalid_argument("satellites must be at least 1, got " + std::to_string(n));
  std::vector<Satellite> s;
  const double spacing = geodesy::pi / n, offset = 2 * geodesy::pi * rng.uniform();
  for (int k = 0; k < n; ++k) {
    const double jitter = 0.4 * spacing * (2 * rng.uniform() - 1);
    s.push_back({offset + k * spacing + jitter, 2 * geodesy::pi * rng.uniform()});
  }
  return Constellation(std::move(s), model);
}

Eigen::Vector3d Constellation::ecef_m(int k, double t_s) const {
  const auto& s = satellites_.at(static_cast<std::size_t>(k));
  const double u = s.u0_rad + model_.mean_motion_radps() * t_s;
  const double r = model_.orbit_radius_m(), ci = std::cos(model_.inclination_rad),
               si = std::sin(model_.inclination_rad);
  // Orbit plane: node direction (cos Ω, sin Ω, 0), in-plane normal to it rotated by the inclination.
  const double cn = std::cos(s.node_rad), sn = std::sin(s.node_rad);
  const Eigen::Vector3d inertial =
      r * (std::cos(u) * Eigen::Vector3d(cn, sn, 0) + std::sin(u) * Eigen::Vector3d(-sn * ci, cn * ci, si));
  const double g = model_.earth_rotation ? model_.earth_rate_radps * t_s : 0.0;
  const double cg = std::cos(g), sg = std::sin(g);
  return {cg * inertial.x() + sg * inertial.y(), -sg * inertial.x() + cg * inertial.y(), inertial.z()};
}

bool Constellation::northbound(int k, double t_s) const {
  const auto& s = satellites_.at(static_cast<std::size_t>(k));
  return std::cos(s.u0_rad + model_.mean_motion_radps() * t_s) > 0;  // d(sin u)/dt = n·cos u
}

Eigen::Vector3d ecef_m(const geodesy::Ellipsoid& e, const geodesy::Position& p) {
  const double sl = std::sin(p.lat_rad), cl = std::cos(p.lat_rad);
  const double n = e.prime_vertical_radius_m(p.lat_rad);
  const double e2 = e.e2();
  return {(n + p.height_m) * cl * std::cos(p.lon_rad), (n + p.height_m) * cl * std::sin(p.lon_rad),
          (n * (1 - e2) + p.height_m) * sl};
}

double elevation_rad(const geodesy::Ellipsoid& e, const geodesy::Position& from,
                     const Eigen::Vector3d& target_ecef_m) {
  const Eigen::Vector3d up(std::cos(from.lat_rad) * std::cos(from.lon_rad),
                           std::cos(from.lat_rad) * std::sin(from.lon_rad), std::sin(from.lat_rad));
  const Eigen::Vector3d los = target_ecef_m - ecef_m(e, from);
  return std::asin(std::clamp(los.dot(up) / los.norm(), -1.0, 1.0));
}

namespace {

struct Peak {
  double t_s, elevation_rad;
};
// The maximum of a unimodal elevation(t) in [lo, hi], by golden-section search (a parabola through
// the samples is off by a degree for passes near the zenith, where the peak is sharp).
template <class Elevation>
Peak golden_peak(const Elevation& elevation, double lo, double hi) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo), ea = elevation(a), eb = elevation(b);
  while (hi - lo > 0.05) {
    if (ea < eb) {
      lo = a, a = b, ea = eb, b = lo + g * (hi - lo), eb = elevation(b);
    } else {
      hi = b, b = a, eb = ea, a = hi - g * (hi - lo), ea = elevation(a);
    }
  }
  const double t = 0.5 * (lo + hi);
  return {t, elevation(t)};
}

}  // namespace

PassDetector::PassDetector(const Constellation& constellation, double step_s, double mask_rad, bool one_at_a_time)
    : constellation_(&constellation), step_s_(step_s), mask_rad_(mask_rad), one_at_a_time_(one_at_a_time),
      history_(static_cast<std::size_t>(constellation.size())) {}

double PassDetector::predicted_maximum_rad(int k, double t_s, const geodesy::Position& from, double* tca_s) const {
  const auto& e = constellation_->model().ellipsoid;
  const auto elevation = [&](double t) { return elevation_rad(e, from, constellation_->ecef_m(k, t)); };
  // Step forward until the elevation falls (at most half an orbit), then search between.
  double before = t_s - step_s_, at = t_s, el = elevation(at);
  const double limit = t_s + constellation_->model().period_s() / 2;
  for (double next = at + step_s_; next <= limit; next += step_s_) {
    const double en = elevation(next);
    if (en < el) break;
    before = at, at = next, el = en;
  }
  const Peak p = golden_peak(elevation, before, at + step_s_);
  if (tca_s) *tca_s = p.t_s;
  return p.elevation_rad;
}

std::vector<DetectedPass> PassDetector::update(double t_s, const geodesy::Position& receiver) {
  std::vector<DetectedPass> out;
  const auto& e = constellation_->model().ellipsoid;
  for (int k = 0; k < constellation_->size(); ++k) {
    auto& h = history_[static_cast<std::size_t>(k)];
    const double el = elevation_rad(e, receiver, constellation_->ecef_m(k, t_s));
    h.t[0] = h.t[1], h.el[0] = h.el[1];
    h.t[1] = h.t[2], h.el[1] = h.el[2];
    h.t[2] = t_s, h.el[2] = el;
    h.n = std::min(h.n + 1, 3);
  }
  // The tracking loop: a satellite that set frees it; a rising one whose predicted maximum is inside
  // the fix window takes it (at the first call, a satellite already up counts as rising).
  if (tracking_ >= 0 && history_[static_cast<std::size_t>(tracking_)].el[2] < mask_rad_) tracking_ = -1;
  const auto& model = constellation_->model();
  for (int k = 0; k < constellation_->size(); ++k) {
    auto& h = history_[static_cast<std::size_t>(k)];
    if (h.el[2] < mask_rad_ || (h.n > 1 && h.el[1] >= mask_rad_)) continue;  // not rising
    h.tracked = !one_at_a_time_;
    if (!one_at_a_time_ || tracking_ >= 0) continue;
    const double predicted = predicted_maximum_rad(k, t_s, receiver);
    if (predicted >= model.min_fix_elevation_rad && predicted <= model.max_fix_elevation_rad) {
      tracking_ = k;
      h.tracked = true;
    }
  }
  for (int k = 0; k < constellation_->size(); ++k) {
    const auto& h = history_[static_cast<std::size_t>(k)];
    if (h.n < 3 || !(h.el[1] > h.el[0] && h.el[1] >= h.el[2]) || h.el[1] < mask_rad_) continue;
    const auto elevation = [&](double t) { return elevation_rad(e, receiver, constellation_->ecef_m(k, t)); };
    const Peak peak = golden_peak(elevation, h.t[0], h.t[2]);
    DetectedPass p;
    p.satellite = k;
    p.tca_s = peak.t_s;
    p.max_elevation_rad = peak.elevation_rad;
    p.direction = constellation_->northbound(k, p.tca_s) ? transit::Direction::northbound
                                                         : transit::Direction::southbound;
    const Eigen::Vector3d sat = constellation_->ecef_m(k, p.tca_s);
    const double sub_lon = std::atan2(sat.y(), sat.x());
    p.side = geodesy::wrap_lon_rad(sub_lon - receiver.lon_rad) >= 0 ? transit::Side::east
                                                                    : transit::Side::west;
    p.tracked = h.tracked;
    out.push_back(p);
  }
  return out;
}

}  // namespace plans::sim
