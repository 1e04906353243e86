// Spherical-harmonic synthesis of a main-field model, following the NOAA WMM technical report.
#include "filter/geomag.hpp"

#include <GeographicLib/Math.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <numbers>

namespace plans::geomag {
namespace {

constexpr double wgs84_a_km = 6378.137;
constexpr double wgs84_f = 1.0 / 298.257223563;
constexpr double wgs84_e2 = wgs84_f * (2.0 - wgs84_f);
constexpr double reference_radius_km = 6371.2;
constexpr double min_height_km = -10.0;
constexpr double max_height_km = 1000.0;
constexpr double deg_per_rad = 180.0 / std::numbers::pi;

// Shortest round-trip text of a double ("2031.2", "nan"); fixed with one decimal when asked, so a
// range reads "2025.0 to 2030.0".
std::string text(double v, bool one_decimal = false) {
  char buf[64];
  auto res = one_decimal ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 1)
                         : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

bool well_formed(const GaussCoefficients& c, int degree) {
  const std::size_t size = GaussCoefficients::index(degree, degree) + 1;
  return c.degree == degree && c.g.size() == size && c.h.size() == size;
}

bool is_leap(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

}  // namespace

MagneticModel::MagneticModel(std::string name, std::vector<double> epochs_year,
                             std::vector<GaussCoefficients> coefficients,
                             GaussCoefficients final_secular_variation, double valid_until_year)
    : name_(std::move(name)),
      epochs_(std::move(epochs_year)),
      coefficients_(std::move(coefficients)),
      final_sv_(std::move(final_secular_variation)),
      valid_until_(valid_until_year) {
  if (epochs_.empty() || coefficients_.size() != epochs_.size())
    throw std::invalid_argument(name_ + ": need one coefficient set per epoch, and at least one");
  if (!std::all_of(epochs_.begin(), epochs_.end(), [](double e) { return std::isfinite(e); }) ||
      std::adjacent_find(epochs_.begin(), epochs_.end(), std::greater_equal<>()) != epochs_.end())
    throw std::invalid_argument(name_ + ": epochs must be finite and strictly ascending");
  if (!(valid_until_ >= epochs_.back()))
    throw std::invalid_argument(name_ + ": valid_until_year " + text(valid_until_) +
                                " is before the last epoch " + text(epochs_.back()));
  degree_ = coefficients_.front().degree;
  if (degree_ < 1 || !well_formed(final_sv_, degree_) ||
      !std::all_of(coefficients_.begin(), coefficients_.end(),
                   [this](const GaussCoefficients& c) { return well_formed(c, degree_); }))
    throw std::invalid_argument(name_ +
                                ": every coefficient set must have the same degree >= 1 and "
                                "index(degree, degree) + 1 values of g and h");

  rates_.resize(epochs_.size());
  for (std::size_t i = 0; i + 1 < epochs_.size(); ++i) {
    const double span = epochs_[i + 1] - epochs_[i];
    GaussCoefficients& r = rates_[i];
    r.degree = degree_;
    r.g.resize(final_sv_.g.size());
    r.h.resize(final_sv_.h.size());
    for (std::size_t k = 0; k < r.g.size(); ++k) {
      r.g[k] = (coefficients_[i + 1].g[k] - coefficients_[i].g[k]) / span;
      r.h[k] = (coefficients_[i + 1].h[k] - coefficients_[i].h[k]) / span;
    }
  }
  rates_.back() = final_sv_;

  const std::size_t term_count = final_sv_.g.size() - 1;  // every (n, m) but n = 0
  recursion_.reserve(2 * term_count);
  terms_.reserve(4 * term_count * epochs_.size());
  sectoral_.assign(static_cast<std::size_t>(degree_) + 1, 0.0);
  for (int m = 0; m <= degree_; ++m) {
    if (m >= 1) sectoral_[static_cast<std::size_t>(m)] = std::sqrt((2.0 * m - 1.0) / (2.0 * m));
    for (int n = std::max(m, 1); n <= degree_; ++n) {
      const double norm = std::sqrt(static_cast<double>(n * n - m * m));
      recursion_.push_back(n == m ? 0.0 : (2.0 * n - 1.0) / norm);
      recursion_.push_back(
          n == m ? 0.0 : std::sqrt(static_cast<double>((n - 1) * (n - 1) - m * m)) / norm);
    }
  }
  for (std::size_t i = 0; i < epochs_.size(); ++i)
    for (int m = 0; m <= degree_; ++m)
      for (int n = std::max(m, 1); n <= degree_; ++n) {
        const std::size_t k = GaussCoefficients::index(n, m);
        terms_.insert(terms_.end(), {coefficients_[i].g[k], coefficients_[i].h[k], rates_[i].g[k],
                                     rates_[i].h[k]});
      }
}

std::size_t MagneticModel::interval_at(double decimal_year) const {
  const auto after = std::upper_bound(epochs_.begin(), epochs_.end(), decimal_year);
  return after == epochs_.begin() ? 0 : static_cast<std::size_t>(after - epochs_.begin()) - 1;
}

MagneticModel::CoefficientsAt MagneticModel::coefficients_at(double decimal_year) const {
  const std::size_t i = interval_at(decimal_year);
  const double dt = decimal_year - epochs_[i];
  GaussCoefficients value = coefficients_[i];
  for (std::size_t k = 0; k < value.g.size(); ++k) {
    value.g[k] += dt * rates_[i].g[k];
    value.h[k] += dt * rates_[i].h[k];
  }
  return {std::move(value), rates_[i]};
}

MagneticElements MagneticModel::evaluate(double lat_deg, double lon_deg, double height_km,
                                         double decimal_year) const {
  if (!(lat_deg >= -90.0 && lat_deg <= 90.0))
    throw OutOfRange("latitude " + text(lat_deg) + " deg is outside [-90, 90]");
  if (!std::isfinite(lon_deg)) throw OutOfRange("longitude " + text(lon_deg) + " is not finite");
  if (!(height_km >= min_height_km && height_km <= max_height_km))
    throw OutOfRange("height " + text(height_km) + " km is outside [-10, 1000] km");
  if (!(decimal_year >= valid_from_year() && decimal_year <= valid_until_))
    throw OutOfRange(name_ + " covers " + text(valid_from_year(), true) + " to " +
                     text(valid_until_, true) + "; " + text(decimal_year) + " is outside");

  // Geodetic to geocentric spherical coordinates on WGS84. sincosd is exact at ±90°, so a pole
  // gives sinθ = 0 exactly and the pole limits below are taken exactly.
  double sin_lat = 0, cos_lat = 0, sin_lon = 0, cos_lon = 0;
  GeographicLib::Math::sincosd(lat_deg, sin_lat, cos_lat);
  GeographicLib::Math::sincosd(lon_deg, sin_lon, cos_lon);
  const double rc = wgs84_a_km / std::sqrt(1.0 - wgs84_e2 * sin_lat * sin_lat);
  const double p = (rc + height_km) * cos_lat;
  const double z = (rc * (1.0 - wgs84_e2) + height_km) * sin_lat;
  const double r = std::hypot(p, z);
  const double cos_theta = z / r;  // sin of geocentric latitude
  const double sin_theta = p / r;  // cos of geocentric latitude, >= 0

  const std::size_t epoch = interval_at(decimal_year);
  const double dt = decimal_year - epochs_[epoch];
  const double* term = terms_.data() + epoch * (terms_.size() / epochs_.size());
  const double* recursion = recursion_.data();

  // m outer, n inner: the recursion in n at fixed m needs only the two previous values, so no
  // table of P_n^m is kept. For m >= 1 we carry Q_n^m = P_n^m / sinθ, which obeys the same
  // recursion and stays finite at the poles (it is the exact limit there; zero for m >= 2).
  const double ratio = reference_radius_km / r;
  double x = 0, y = 0, zc = 0, dx = 0, dy = 0, dz = 0;  // spherical north, east, down
  double pmm = 1, qmm = 0, dpmm = 0;                    // P_m^m, Q_m^m, dP_m^m/dθ
  double power_m = ratio * ratio * ratio;               // (a/r)^(n+2) at n = max(m, 1)
  double cos_m = 1, sin_m = 0;                          // cos mλ, sin mλ
  for (int m = 0; m <= degree_; ++m) {
    if (m == 1) {
      pmm = sin_theta, qmm = 1, dpmm = cos_theta;
    } else if (m >= 2) {
      const double k = sectoral_[static_cast<std::size_t>(m)];
      dpmm = k * (cos_theta * pmm + sin_theta * dpmm);
      pmm *= k * sin_theta;
      qmm *= k * sin_theta;
      power_m *= ratio;
    }
    // Values at n-1 and n-2 (zero below the sectoral term).
    double p1 = pmm, q1 = qmm, d1 = dpmm, p2 = 0, q2 = 0, d2 = 0;
    double power = power_m;
    const double mm = static_cast<double>(m);
    for (int n = std::max(m, 1); n <= degree_; ++n, term += 4, recursion += 2) {
      double pnm = pmm, qnm = qmm, dpnm = dpmm;
      if (n > m) {
        const double a = recursion[0], b = recursion[1];
        pnm = a * cos_theta * p1 - b * p2;
        qnm = a * cos_theta * q1 - b * q2;
        dpnm = a * (cos_theta * d1 - sin_theta * p1) - b * d2;
        p2 = p1, p1 = pnm, q2 = q1, q1 = qnm, d2 = d1, d1 = dpnm;
      }
      const double gr = term[2], hr = term[3];
      const double g = term[0] + dt * gr, h = term[1] + dt * hr;
      const double in_phase = g * cos_m + h * sin_m, quadrature = g * sin_m - h * cos_m;
      const double d_in_phase = gr * cos_m + hr * sin_m, d_quadrature = gr * sin_m - hr * cos_m;
      const double np1 = static_cast<double>(n + 1);
      x += power * in_phase * dpnm;
      dx += power * d_in_phase * dpnm;
      y += power * mm * quadrature * qnm;
      dy += power * mm * d_quadrature * qnm;
      zc -= power * np1 * in_phase * pnm;
      dz -= power * np1 * d_in_phase * pnm;
      power *= ratio;
    }
    const double next_cos = cos_m * cos_lon - sin_m * sin_lon;
    sin_m = sin_m * cos_lon + cos_m * sin_lon;
    cos_m = next_cos;
  }

  // Rotate from the geocentric to the geodetic frame by ψ = φ' - φ.
  const double cos_psi = sin_theta * cos_lat + cos_theta * sin_lat;
  const double sin_psi = cos_theta * cos_lat - sin_theta * sin_lat;
  MagneticElements e;
  e.x_nt = x * cos_psi - zc * sin_psi;
  e.y_nt = y;
  e.z_nt = x * sin_psi + zc * cos_psi;
  e.x_rate_nt_per_yr = dx * cos_psi - dz * sin_psi;
  e.y_rate_nt_per_yr = dy;
  e.z_rate_nt_per_yr = dx * sin_psi + dz * cos_psi;

  const double h2 = e.x_nt * e.x_nt + e.y_nt * e.y_nt;
  e.h_nt = std::sqrt(h2);
  e.f_nt = std::sqrt(h2 + e.z_nt * e.z_nt);
  e.declination_deg = std::atan2(e.y_nt, e.x_nt) * deg_per_rad;
  e.inclination_deg = std::atan2(e.z_nt, e.h_nt) * deg_per_rad;
  // Rates as in the WMM report. Where H = 0 (exactly on a dip pole) D and its rate are undefined;
  // we give 0.
  if (h2 > 0) {
    e.h_rate_nt_per_yr = (e.x_nt * e.x_rate_nt_per_yr + e.y_nt * e.y_rate_nt_per_yr) / e.h_nt;
    e.declination_rate_deg_per_yr =
        (e.x_nt * e.y_rate_nt_per_yr - e.y_nt * e.x_rate_nt_per_yr) / h2 * deg_per_rad;
  }
  if (e.f_nt > 0) {
    e.f_rate_nt_per_yr =
        (e.x_nt * e.x_rate_nt_per_yr + e.y_nt * e.y_rate_nt_per_yr + e.z_nt * e.z_rate_nt_per_yr) /
        e.f_nt;
    e.inclination_rate_deg_per_yr = (e.h_nt * e.z_rate_nt_per_yr - e.z_nt * e.h_rate_nt_per_yr) /
                                    (e.f_nt * e.f_nt) * deg_per_rad;
  }
  return e;
}

double decimal_year(int year, int month, int day) {
  static constexpr int days_before[] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
  static constexpr int month_days[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = is_leap(year);
  if (month < 1 || month > 12 || day < 1 ||
      day > month_days[month - 1] + (month == 2 && leap ? 1 : 0))
    throw std::invalid_argument("invalid date " + std::to_string(year) + "-" +
                                std::to_string(month) + "-" + std::to_string(day));
  const int day_of_year = days_before[month - 1] + day + (month > 2 && leap ? 1 : 0);
  return year + (day_of_year - 1) / (leap ? 366.0 : 365.0);
}

}  // namespace plans::geomag
