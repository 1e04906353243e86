// Geomagnetic main-field models: World Magnetic Model (WMM) and IGRF, evaluated by spherical-harmonic
// synthesis of Schmidt semi-normalised Gauss coefficients.
//
// Conventions (those of the NOAA WMM technical report):
//  - Input position: geodetic latitude/longitude on WGS84 in degrees, height above the WGS84
//    ellipsoid in km; time as a decimal year (2025.5 = mid-2025).
//  - Output in the local geodetic frame: X north, Y east, Z down (nT). H = sqrt(X²+Y²),
//    F = sqrt(H²+Z²). Declination D = atan2(Y, X), positive east of true north. Inclination
//    I = atan2(Z, H), positive downward. Rates are the time derivatives per year.
//  - At a geographic pole (|lat| = 90°) north and east are those of the meridian `lon_deg`
//    (the limit approaching the pole along that meridian), so H, Z and F do not depend on lon_deg
//    and D does: D - lon is constant at the north pole, D + lon at the south pole.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace plans::geomag {

// A coefficient file could not be read; what() names the source, the line and what was expected.
class ModelFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A date or position outside what the model covers; what() names the value and the valid range.
class OutOfRange : public std::out_of_range {
 public:
  using std::out_of_range::out_of_range;
};

// Gauss coefficients of one epoch, packed by (n, m) with index n*(n+1)/2 + m, n = 1..degree,
// m = 0..n (index 0, n = 0, is unused and zero). nT, or nT/yr for a secular-variation set.
struct GaussCoefficients {
  int degree = 0;
  std::vector<double> g;
  std::vector<double> h;

  static std::size_t index(int n, int m) { return static_cast<std::size_t>(n * (n + 1) / 2 + m); }
};

struct MagneticElements {
  double declination_deg = 0, inclination_deg = 0;
  double h_nt = 0, x_nt = 0, y_nt = 0, z_nt = 0, f_nt = 0;
  double declination_rate_deg_per_yr = 0, inclination_rate_deg_per_yr = 0;
  double h_rate_nt_per_yr = 0, x_rate_nt_per_yr = 0, y_rate_nt_per_yr = 0, z_rate_nt_per_yr = 0,
         f_rate_nt_per_yr = 0;
};

// An immutable main-field model: a sequence of epochs (years, ascending) with coefficients, and the
// secular variation that applies after the last epoch. Between two epochs the coefficients are
// interpolated linearly (and their rate is the slope); after the last epoch they are extrapolated
// with the secular variation, up to valid_until_year().
class MagneticModel {
 public:
  // Parse a NOAA WMM .COF file (header "epoch name date", then "n m g h gdot hdot" lines, ended by
  // a line of 9s). Valid for five years from the epoch.
  static MagneticModel from_wmm_cof(std::istream& in, std::string_view source_name);
  // Parse an IAGA IGRF coefficient table (igrf14coeffs.txt layout: comment lines, a "c/s deg ord"
  // header, a "g/h n m <epochs...> <YYYY-YY>" header, then one line per coefficient). Valid from
  // the first epoch to the end year of the secular-variation column.
  static MagneticModel from_igrf_table(std::istream& in, std::string_view source_name);

  // epochs_year strictly ascending, one coefficient set per epoch, all sets (and the secular
  // variation) of the same degree >= 1 with index(degree, degree) + 1 values of g and h,
  // valid_until_year >= the last epoch. Throws std::invalid_argument otherwise.
  MagneticModel(std::string name, std::vector<double> epochs_year,
                std::vector<GaussCoefficients> coefficients, GaussCoefficients final_secular_variation,
                double valid_until_year);

  const std::string& name() const { return name_; }
  int degree() const { return degree_; }
  double valid_from_year() const { return epochs_.front(); }
  double valid_until_year() const { return valid_until_; }

  // lat_deg in [-90, 90], lon_deg any finite value, height_km in [-10, 1000] (the geocentric
  // synthesis holds well beyond, but a navigation caller passing anything else has a unit bug),
  // decimal_year within [valid_from_year(), valid_until_year()]. Throws OutOfRange otherwise.
  // Where H = 0 exactly (on a dip pole) the declination and its rate are undefined and given as 0.
  MagneticElements evaluate(double lat_deg, double lon_deg, double height_km,
                            double decimal_year) const;

  // The coefficients (g, h) and their rate (nT/yr) in force at decimal_year (no range check).
  // At an epoch that is not the last, the rate is the slope towards the next epoch; before the
  // first epoch the first interval is extrapolated.
  struct CoefficientsAt {
    GaussCoefficients value;  // nT
    GaussCoefficients rate;   // nT/yr
  };
  CoefficientsAt coefficients_at(double decimal_year) const;

 private:
  // The epoch whose interval holds decimal_year (0 before the first epoch).
  std::size_t interval_at(double decimal_year) const;

  std::string name_;
  int degree_ = 0;
  std::vector<double> epochs_;
  std::vector<GaussCoefficients> coefficients_;
  GaussCoefficients final_sv_;
  double valid_until_ = 0;
  // Precomputed at construction so that evaluate() neither allocates, takes square roots nor
  // gathers. rates_[i] is the rate in force from epochs_[i] (the slope to epochs_[i+1], or
  // final_sv_ for the last epoch). A "term" is one (n, m) in the order evaluate() visits them
  // (m = 0..degree, n = max(m, 1)..degree): recursion_ holds per term a, b of the Legendre
  // recursion P_n^m = a·cosθ·P_{n-1}^m - b·P_{n-2}^m; terms_ holds per epoch i and term g, h and
  // their rates from rates_[i]; sectoral_[m] = sqrt((2m-1)/(2m)) gives P_m^m from P_{m-1}^{m-1}.
  std::vector<GaussCoefficients> rates_;
  std::vector<double> recursion_, terms_, sectoral_;
};

// Decimal year of a calendar date (Gregorian), at 00:00 UTC of that day: year + (day_of_year - 1) /
// days_in_year. Throws std::invalid_argument for an impossible date (2025-02-30).
double decimal_year(int year, int month, int day);

}  // namespace plans::geomag
