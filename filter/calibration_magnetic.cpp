// Flux-valve deviation curve from a calibration circle (report §3.2.2).
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

#include "filter/calibration.hpp"

namespace plans::calibration {
namespace {

using geodesy::deg;
using geodesy::pi;

constexpr double two_pi = 2.0 * pi;
constexpr std::size_t bin_count = 36;  // 10° bins, as the report's tabulation against heading
// 0.1° steps: d′ has two harmonics, so its minimum on this grid is within ~1e-6 of the true one.
constexpr int slope_grid = 3600;

double wrap_pi(double a) {  // (−π, π]
  const double r = std::remainder(a, two_pi);
  return r <= -pi ? r + two_pi : r;
}

double wrap_2pi(double a) {  // [0, 2π)
  const double r = std::fmod(a, two_pi);
  const double w = r < 0 ? r + two_pi : r;
  return w >= two_pi ? 0.0 : w;  // fmod of a tiny negative rounds up to 2π
}

std::string degrees(double rad, int decimals = 1) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << rad / deg << "°";
  return os.str();
}

// The series without wrapping, at the site heading u; and its derivative.
double series(const MagneticDeviation& m, double u) {
  return m.c0_rad + m.a1_rad * std::sin(u) + m.b1_rad * std::cos(u) + m.a2_rad * std::sin(2 * u) +
         m.b2_rad * std::cos(2 * u);
}

double series_slope(const MagneticDeviation& m, double u) {
  return m.a1_rad * std::cos(u) - m.b1_rad * std::sin(u) + 2 * m.a2_rad * std::cos(2 * u) -
         2 * m.b2_rad * std::sin(2 * u);
}

Sinusoid sinusoid(double sin_coefficient, double cos_coefficient) {
  // A·sin(nθ + δ) = A cos δ·sin nθ + A sin δ·cos nθ.
  return {std::hypot(sin_coefficient, cos_coefficient),
          wrap_pi(std::atan2(cos_coefficient, sin_coefficient))};
}

std::string check_options(const MagneticCalibrationOptions& o) {
  if (!std::isfinite(o.declination_rad)) return "declination is not a finite number";
  if (!(o.min_bin_fraction >= 0 && o.min_bin_fraction <= 1)) {
    return "min_bin_fraction " + std::to_string(o.min_bin_fraction) + " is outside [0, 1]";
  }
  if (o.sector_count < 1 || o.sector_count > 360) {
    return "sector_count " + std::to_string(o.sector_count) + " is outside 1..360";
  }
  if (!(o.max_residual_rms_rad > 0)) return "max_residual_rms_rad must be positive";
  if (!(o.min_heading_slope > 0 && o.min_heading_slope <= 1)) {
    return "min_heading_slope " + std::to_string(o.min_heading_slope) + " is outside (0, 1]";
  }
  return {};
}

struct Coverage {
  double bin_fraction = 0;
  std::size_t empty_sectors = 0;
  std::size_t first_empty_sector = 0;  // sector_count when none is empty
  double largest_gap_rad = 0;
};

// Bin and sector occupancy and the widest empty interval of the site headings u (all in [0, 2π)).
Coverage coverage(const std::vector<double>& u, const MagneticCalibrationOptions& o) {
  Coverage out;
  std::vector<bool> bins(bin_count, false), sectors(o.sector_count, false);
  for (double h : u) {
    bins[std::min(bin_count - 1, static_cast<std::size_t>(h / two_pi * bin_count))] = true;
    sectors[std::min(o.sector_count - 1, static_cast<std::size_t>(h / two_pi * o.sector_count))] =
        true;
  }
  const auto full_bins = std::count(bins.begin(), bins.end(), true);
  out.bin_fraction = static_cast<double>(full_bins) / static_cast<double>(bin_count);
  out.empty_sectors = static_cast<std::size_t>(std::count(sectors.begin(), sectors.end(), false));
  out.first_empty_sector =
      static_cast<std::size_t>(std::find(sectors.begin(), sectors.end(), false) - sectors.begin());

  std::vector<double> sorted = u;
  std::sort(sorted.begin(), sorted.end());
  out.largest_gap_rad = sorted.empty() ? two_pi : sorted.front() + two_pi - sorted.back();
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    out.largest_gap_rad = std::max(out.largest_gap_rad, sorted[i] - sorted[i - 1]);
  }
  return out;
}

}  // namespace

Sinusoid MagneticDeviation::hard_iron() const { return sinusoid(a1_rad, b1_rad); }
Sinusoid MagneticDeviation::soft_iron() const { return sinusoid(a2_rad, b2_rad); }

double MagneticDeviation::deviation_rad(double true_heading_rad, double declination_rad) const {
  return wrap_pi(series(*this, true_heading_rad - (declination_rad - site_declination_rad)));
}

double MagneticDeviation::raw_magnetic_heading_rad(double true_heading_rad,
                                                   double declination_rad) const {
  return wrap_2pi(true_heading_rad - declination_rad +
                  series(*this, true_heading_rad - (declination_rad - site_declination_rad)));
}

double MagneticDeviation::corrected_heading_rad(double raw_magnetic_heading_rad,
                                                double declination_rad) const {
  // In the site heading u = θ − (D − D_site) the equation θ = θm + D − d becomes
  // f(u) = u + s(u) − (θm + D_site) = 0, independent of D. |s| ≤ bound brackets the root; f is
  // increasing when 1 + s′ > 0, so Newton steps that leave the bracket are replaced by bisection.
  const double y = raw_magnetic_heading_rad + site_declination_rad;
  const double bound = std::abs(c0_rad) + std::hypot(a1_rad, b1_rad) + std::hypot(a2_rad, b2_rad);
  double lo = y - bound, hi = y + bound;
  double u = y - c0_rad;
  for (int i = 0; i < 100; ++i) {
    const double f = u + series(*this, u) - y;
    if (f == 0) break;
    (f < 0 ? lo : hi) = u;
    const double slope = 1 + series_slope(*this, u);
    double next = slope > 0 ? u - f / slope : lo - 1;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = next - u;
    u = next;
    if (std::abs(step) < 1e-13 || hi - lo < 1e-13) break;
  }
  return wrap_2pi(u + declination_rad - site_declination_rad);
}

MagneticCalibration calibrate_magnetic(std::span<const MagneticSample> samples,
                                       const MagneticCalibrationOptions& options) {
  MagneticCalibration out;
  out.sample_count = samples.size();
  if (auto e = check_options(options); !e.empty()) {
    out.error = "magnetic calibration options: " + e;
    return out;
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i].gyro_heading_rad) ||
        !std::isfinite(samples[i].magnetic_heading_rad)) {
      out.error = "magnetic calibration sample " + std::to_string(i) + " is not a finite number";
      return out;
    }
  }

  const double declination_added =
      options.declination_already_removed ? 0 : options.declination_rad;
  std::vector<double> u(samples.size()), diff(samples.size());
  double sum_sin = 0, sum_cos = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    u[i] = wrap_2pi(samples[i].gyro_heading_rad);
    diff[i] = wrap_pi(samples[i].magnetic_heading_rad + declination_added -
                      samples[i].gyro_heading_rad);
    sum_sin += std::sin(diff[i]);
    sum_cos += std::cos(diff[i]);
  }

  const auto cover = coverage(u, options);
  out.bin_fraction = cover.bin_fraction;
  out.empty_sectors = cover.empty_sectors;
  out.largest_gap_rad = cover.largest_gap_rad;

  const std::size_t needed = std::max<std::size_t>(options.min_samples, 6);
  if (samples.size() < needed) {
    out.error = "magnetic calibration has " + std::to_string(samples.size()) +
                " samples; at least " + std::to_string(needed) +
                " are needed (drive the circle slowly, several times)";
    return out;
  }
  if (out.bin_fraction < options.min_bin_fraction || out.empty_sectors > 0) {
    const double sector = two_pi / static_cast<double>(options.sector_count);
    std::ostringstream os;
    os << "magnetic calibration heading coverage is too small: "
       << static_cast<int>(std::lround(out.bin_fraction * bin_count)) << " of " << bin_count
       << " 10° bins hold samples (" << std::lround(out.bin_fraction * 100) << "%, "
       << std::lround(options.min_bin_fraction * 100) << "% needed), " << out.empty_sectors
       << " of " << options.sector_count << " sectors are empty";
    if (out.empty_sectors > 0) {
      const auto first = static_cast<double>(cover.first_empty_sector);
      os << " (first " << degrees(sector * first, 0) << "–" << degrees(sector * (first + 1), 0)
         << ")";
    }
    os << ", largest gap " << degrees(out.largest_gap_rad) << "; drive full circles";
    out.error = os.str();
    return out;
  }

  // The deviation is taken relative to its circular mean, so a curve centred near ±180° (a valve
  // mounted backwards) does not straddle the wrap; the mean is added back to c0.
  const double centre = std::atan2(sum_sin, sum_cos);
  const auto n = static_cast<Eigen::Index>(samples.size());
  Eigen::MatrixXd a(n, 5);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = u[static_cast<std::size_t>(i)];
    a.row(i) << 1.0, std::sin(h), std::cos(h), std::sin(2 * h), std::cos(2 * h);
    y(i) = wrap_pi(diff[static_cast<std::size_t>(i)] - centre);
  }
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(y);
  const Eigen::VectorXd r = y - a * x;
  out.residual_rms_rad = std::sqrt(r.squaredNorm() / static_cast<double>(n - 5));
  out.max_abs_residual_rad = r.cwiseAbs().maxCoeff();
  const Eigen::MatrixXd cov =
      (a.transpose() * a).inverse() * (out.residual_rms_rad * out.residual_rms_rad);
  for (Eigen::Index k = 0; k < 5; ++k) {
    out.coefficient_sigma_rad[static_cast<std::size_t>(k)] = std::sqrt(cov(k, k));
  }

  MagneticDeviation m;
  m.c0_rad = wrap_pi(x(0) + centre);
  m.a1_rad = x(1);
  m.b1_rad = x(2);
  m.a2_rad = x(3);
  m.b2_rad = x(4);
  m.site_declination_rad = options.declination_rad;

  out.min_heading_slope = 1.0;
  for (int i = 0; i < slope_grid; ++i) {
    out.min_heading_slope = std::min(out.min_heading_slope,
                                     1 + series_slope(m, two_pi * i / slope_grid));
  }

  if (out.residual_rms_rad > options.max_residual_rms_rad) {
    out.error = "magnetic calibration residual RMS " + degrees(out.residual_rms_rad, 2) +
                " exceeds the " + degrees(options.max_residual_rms_rad, 2) +
                " limit (drive more slowly on a smoother surface)";
    return out;
  }
  if (out.min_heading_slope < options.min_heading_slope) {
    std::ostringstream os;
    os << std::setprecision(3) << "magnetic calibration deviation curve is too steep: the raw "
       << "heading's slope against the true heading falls to " << out.min_heading_slope
       << " (limit " << options.min_heading_slope
       << "), so the correction has no reliable inverse (hard iron "
       << degrees(m.hard_iron().amplitude_rad) << ", soft iron "
       << degrees(m.soft_iron().amplitude_rad) << "; move the sensor away from the vehicle's iron)";
    out.error = os.str();
    return out;
  }
  out.deviation = m;
  return out;
}

}  // namespace plans::calibration
