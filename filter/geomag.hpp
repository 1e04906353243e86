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

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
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
  MagneticElements evaluate(double lat_deg, double lon_deg, double height_km,
                            double decimal_year) const;

  // The coefficients (g, h) and their rate (nT/yr) in force at decimal_year (no range check).
  std::pair<GaussCoefficients, GaussCoefficients> coefficients_at(double decimal_year) const;

 private:
  std::string name_;
  int degree_ = 0;
  std::vector<double> epochs_;
  std::vector<GaussCoefficients> coefficients_;
  GaussCoefficients final_sv_;
  double valid_until_ = 0;
};

// Decimal year of a calendar date (Gregorian), at 00:00 UTC of that day: year + (day_of_year - 1) /
// days_in_year. Throws std::invalid_argument for an impossible date (2025-02-30).
double decimal_year(int year, int month, int day);

}  // namespace plans::geomag
