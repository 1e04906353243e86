// Odometer scale factor and gyro misalignment from a drive between two surveyed points (report
// §3.1.1).
#include <cmath>
#include <iomanip>
#include <sstream>

#include "filter/calibration.hpp"
#include "filter/gridref.hpp"

namespace plans::calibration {
namespace {

using geodesy::deg;
using geodesy::pi;

constexpr int max_iterations = 20;
// Change of k and of μ (rad) at which the refinement stops: 1e-10 of a 10 km drive is 1 mm, and the
// summed DR steps carry rounding of that order (latitude in radians, ~1e-16 per step).
constexpr double converged = 1e-10;

double wrap_pi(double a) {  // (−π, π]
  const double r = std::remainder(a, 2 * pi);
  return r <= -pi ? r + 2 * pi : r;
}

std::string fixed(double v, int decimals) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << v;
  return os.str();
}

bool valid_point(double lat_deg, double lon_deg) {
  return std::isfinite(lat_deg) && std::isfinite(lon_deg) && lat_deg >= -90 && lat_deg <= 90;
}

// The DR end point with every distance scaled by k and every heading turned by mu.
geodesy::Position integrate(const SurveyDrive& drive, double k, double mu) {
  const auto ellipsoid = geodesy::Ellipsoid::wgs84();
  geodesy::Position p{drive.start_lat_deg * deg, drive.start_lon_deg * deg, drive.height_m};
  for (const auto& s : drive.track) {
    const double d = k * s.distance_m;
    const double h = s.heading_rad + mu;
    p = geodesy::dr_step(ellipsoid, p, d * std::cos(h), d * std::sin(h), 1.0);
  }
  return p;
}

gridref::Geodesic from_start(const SurveyDrive& drive, const geodesy::Position& p) {
  return gridref::geodesic_inverse(drive.start_lat_deg, drive.start_lon_deg, p.lat_rad / deg,
                                   p.lon_rad / deg);
}

std::string check(const SurveyDrive& drive, const SurveyCalibrationOptions& o) {
  if (!valid_point(drive.start_lat_deg, drive.start_lon_deg)) {
    return "start point (" + std::to_string(drive.start_lat_deg) + ", " +
           std::to_string(drive.start_lon_deg) + ") is not a valid latitude/longitude in degrees";
  }
  if (!valid_point(drive.end_lat_deg, drive.end_lon_deg)) {
    return "end point (" + std::to_string(drive.end_lat_deg) + ", " +
           std::to_string(drive.end_lon_deg) + ") is not a valid latitude/longitude in degrees";
  }
  if (!std::isfinite(drive.height_m)) return "height is not a finite number";
  if (drive.track.empty()) return "the DR track has no samples";
  for (std::size_t i = 0; i < drive.track.size(); ++i) {
    if (!std::isfinite(drive.track[i].distance_m) || !std::isfinite(drive.track[i].heading_rad)) {
      return "DR track sample " + std::to_string(i) + " is not a finite number";
    }
  }
  if (!(o.min_surveyed_distance_m > 0) || !(o.min_straightness >= 0 && o.min_straightness <= 1) ||
      !(o.max_scale_error > 0) || !(o.max_misalignment_rad > 0)) {
    return "options out of range (distances and limits positive, min_straightness in [0, 1])";
  }
  return {};
}

}  // namespace

SurveyCalibration calibrate_survey(const SurveyDrive& drive,
                                   const SurveyCalibrationOptions& options) {
  SurveyCalibration out;
  if (auto e = check(drive, options); !e.empty()) {
    out.error = "survey calibration: " + e;
    return out;
  }

  const auto surveyed = gridref::geodesic_inverse(drive.start_lat_deg, drive.start_lon_deg,
                                                  drive.end_lat_deg, drive.end_lon_deg);
  out.surveyed_distance_m = surveyed.distance_m;
  out.surveyed_azimuth_rad = wrap_pi(surveyed.initial_azimuth_deg * deg);
  out.dr_path_length_m = 0;
  for (const auto& s : drive.track) out.dr_path_length_m += std::abs(s.distance_m);

  const auto dr_end = integrate(drive, 1.0, 0.0);
  const auto dr = from_start(drive, dr_end);
  out.dr_distance_m = dr.distance_m;
  out.dr_azimuth_rad = wrap_pi(dr.initial_azimuth_deg * deg);
  out.dr_end_lat_deg = dr_end.lat_rad / deg;
  out.dr_end_lon_deg = dr_end.lon_rad / deg;
  out.misclosure_m = gridref::geodesic_inverse(out.dr_end_lat_deg, out.dr_end_lon_deg,
                                               drive.end_lat_deg, drive.end_lon_deg)
                         .distance_m;

  if (out.surveyed_distance_m < options.min_surveyed_distance_m) {
    out.error = "survey calibration: surveyed distance " + fixed(out.surveyed_distance_m, 1) +
                " m is shorter than the " + fixed(options.min_surveyed_distance_m, 0) +
                " m minimum (the end point must be far from the start; a closed loop has no "
                "closure to measure)";
    return out;
  }
  const double straightness = out.dr_distance_m / out.dr_path_length_m;
  if (!(straightness >= options.min_straightness)) {
    out.error = "survey calibration: the DR track is not straight enough: net displacement " +
                fixed(out.dr_distance_m, 1) + " m over a path of " +
                fixed(out.dr_path_length_m, 1) + " m (ratio " + fixed(straightness, 3) +
                ", at least " + fixed(options.min_straightness, 3) + " needed)";
    return out;
  }

  // Fixed-point refinement: in the plane the first step is already exact, on the ellipsoid the map
  // (k, μ) → corrected end point is a near-similarity, so each step shrinks the error by ~L/R.
  double k = 1.0, mu = 0.0;
  auto corrected_end = dr_end;
  auto current = dr;
  while (out.iterations < max_iterations) {
    ++out.iterations;
    const double dk = surveyed.distance_m / current.distance_m;
    const double dmu = wrap_pi((surveyed.initial_azimuth_deg - current.initial_azimuth_deg) * deg);
    k *= dk;
    mu = wrap_pi(mu + dmu);
    corrected_end = integrate(drive, k, mu);
    current = from_start(drive, corrected_end);
    if (std::abs(dk - 1) < converged && std::abs(dmu) < converged) break;
  }
  out.corrected_misclosure_m =
      gridref::geodesic_inverse(corrected_end.lat_rad / deg, corrected_end.lon_rad / deg,
                                drive.end_lat_deg, drive.end_lon_deg)
          .distance_m;

  if (std::abs(k - 1) > options.max_scale_error) {
    out.error = "survey calibration: scale ratio " + fixed(k, 4) + " is more than " +
                fixed(options.max_scale_error * 100, 1) +
                "% from 1 (check the surveyed points and the nominal scale factor)";
    return out;
  }
  if (std::abs(mu) > options.max_misalignment_rad) {
    out.error = "survey calibration: misalignment " + fixed(mu / deg, 2) + "° exceeds the " +
                fixed(options.max_misalignment_rad / deg, 1) +
                "° limit (check that the start and end points are not swapped)";
    return out;
  }
  out.correction = SurveyCorrection{k, mu};
  return out;
}

}  // namespace plans::calibration
