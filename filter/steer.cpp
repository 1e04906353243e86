#include "filter/steer.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/GeodesicLine.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "filter/gridref.hpp"

namespace plans::steer {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// The step of the foot iteration is exact on a sphere of this radius (IUGG mean radius R1); on the
// ellipsoid it is a Newton-like step whose error shrinks with each iteration.
constexpr double kMeanRadiusM = 6371008.8;
constexpr double kFootToleranceM = 1e-4;
constexpr int kFootMaxIterations = 50;

const GeographicLib::Geodesic& wgs84() { return GeographicLib::Geodesic::WGS84(); }

void check(GeoPoint p, const char* what) {
  if (!std::isfinite(p.lat_deg) || p.lat_deg < -90.0 || p.lat_deg > 90.0 || !std::isfinite(p.lon_deg)) {
    throw std::invalid_argument(std::string(what) + ": (" + std::to_string(p.lat_deg) + ", " +
                                std::to_string(p.lon_deg) + ") is not a latitude in [-90, 90] and a finite longitude");
  }
}

GeographicLib::GeodesicLine leg_line(GeoPoint from, GeoPoint to) {
  check(from, "leg start");
  check(to, "leg end");
  const GeographicLib::GeodesicLine line = wgs84().InverseLine(from.lat_deg, from.lon_deg, to.lat_deg, to.lon_deg);
  if (!(line.Distance() > 1e-6)) throw std::invalid_argument("the leg's start and end are the same point");
  return line;
}

Foot foot_on(const GeographicLib::GeodesicLine& line, GeoPoint from, GeoPoint at) {
  check(at, "position");
  Foot f;
  f.leg_length_m = line.Distance();
  // First estimate: the spherical along-track distance from the start.
  const Inverse start = inverse(from, at);
  const double gamma0 = (start.azimuth_deg - line.Azimuth()) * kDeg;
  const double sigma0 = start.distance_m / kMeanRadiusM;
  double s = kMeanRadiusM * std::atan2(std::sin(sigma0) * std::cos(gamma0), std::cos(sigma0));
  for (f.iterations = 1;; ++f.iterations) {
    double lat = 0, lon = 0, azi = 0;
    line.Position(s, lat, lon, azi);
    double d = 0, a1 = 0, a2 = 0;
    wgs84().Inverse(lat, lon, at.lat_deg, at.lon_deg, d, a1, a2);
    const double gamma = (a1 - azi) * kDeg;
    const double sigma = d / kMeanRadiusM;
    const double step = kMeanRadiusM * std::atan2(std::sin(sigma) * std::cos(gamma), std::cos(sigma));
    if (std::abs(step) < kFootToleranceM || f.iterations >= kFootMaxIterations) {
      f.along_track_m = s;
      f.cross_track_m = std::sin(gamma) >= 0 ? d : -d;
      f.track_azimuth_deg = wrap_0_360(azi);
      return f;
    }
    s += step;
  }
}

}  // namespace

double wrap_pm180(double deg) {
  double r = std::fmod(deg, 360.0);
  if (r <= -180.0) r += 360.0;
  if (r > 180.0) r -= 360.0;
  return r;
}

double wrap_0_360(double deg) {
  double r = std::fmod(deg, 360.0);
  if (r < 0) r += 360.0;
  if (r >= 360.0) r = 0.0;  // −ε + 360 rounds to 360
  return r;
}

Inverse inverse(GeoPoint a, GeoPoint b) {
  const gridref::Geodesic g = gridref::geodesic_inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg);
  Inverse r;
  r.distance_m = g.distance_m;
  r.azimuth_deg = wrap_0_360(g.initial_azimuth_deg);
  r.final_azimuth_deg = wrap_0_360(g.final_azimuth_deg);
  return r;
}

Foot foot_on_leg(GeoPoint from, GeoPoint to, GeoPoint at) { return foot_on(leg_line(from, to), from, at); }

std::string_view name(Turn t) {
  switch (t) {
    case Turn::on_course: return "on_course";
    case Turn::left: return "left";
    case Turn::right: return "right";
  }
  return "on_course";
}

BowTie bow_tie(double course_deviation_deg) {
  BowTie b;
  if (!std::isfinite(course_deviation_deg)) return b;
  const double magnitude = std::abs(course_deviation_deg);
  while (b.level < 5 && magnitude >= kBowTieLevelsDeg[b.level]) ++b.level;
  if (b.level > 0) b.steer = course_deviation_deg > 0 ? Turn::left : Turn::right;
  return b;
}

Guidance guide(GeoPoint from, GeoPoint to, GeoPoint at, double heading_deg, double speed_mps,
               const GuidanceConfig& config) {
  const GeographicLib::GeodesicLine line = leg_line(from, to);
  const Foot foot = foot_on(line, from, at);
  Guidance g;
  const Inverse direct = inverse(at, to);
  g.distance_m = direct.distance_m;
  g.bearing_deg = direct.azimuth_deg;
  g.cross_track_m = foot.cross_track_m;
  g.along_track_m = foot.along_track_m;
  g.leg_length_m = foot.leg_length_m;
  const double ahead_m = foot.along_track_m + config.lookahead_m;
  if (ahead_m >= foot.leg_length_m) {
    // The look-ahead point would be past the waypoint: aim at the waypoint itself.
    g.desired_heading_deg = direct.distance_m > 0 ? direct.azimuth_deg : foot.track_azimuth_deg;
  } else {
    double lat = 0, lon = 0, azi = 0;
    line.Position(ahead_m, lat, lon, azi);
    g.desired_heading_deg = inverse(at, GeoPoint(lat, lon)).azimuth_deg;
  }
  g.course_deviation_deg = std::isfinite(heading_deg) ? wrap_pm180(heading_deg - g.desired_heading_deg) : NAN;
  g.bow_tie = bow_tie(g.course_deviation_deg);
  if (std::isfinite(speed_mps) && std::abs(speed_mps) >= config.min_speed_for_eta_mps) {
    g.eta_s = g.distance_m / std::abs(speed_mps);
  }
  return g;
}

std::string_view name(Arrival a) {
  switch (a) {
    case Arrival::none: return "none";
    case Arrival::radius: return "radius";
    case Arrival::bisector: return "bisector";
  }
  return "none";
}

Arrival arrival(GeoPoint from, GeoPoint to, std::optional<GeoPoint> next, GeoPoint at, double arrival_radius_m) {
  const Inverse to_at = inverse(to, at);
  if (to_at.distance_m <= arrival_radius_m) return Arrival::radius;
  const double inbound = inverse(from, to).final_azimuth_deg * kDeg;
  double normal = inbound;
  if (next) {
    const Inverse out = inverse(to, *next);
    if (out.distance_m > 1e-6) {
      const double outbound = out.azimuth_deg * kDeg;
      const double east = std::sin(inbound) + std::sin(outbound), north = std::cos(inbound) + std::cos(outbound);
      if (std::hypot(east, north) < 1e-9) return Arrival::none;  // a reversal: the radius only
      normal = std::atan2(east, north);
    }
  }
  return std::cos(to_at.azimuth_deg * kDeg - normal) > 0 ? Arrival::bisector : Arrival::none;
}

}  // namespace plans::steer
