// Barometric height from the standard atmosphere's troposphere (report §3.3, eq. 14–15):
//   P = P0·(1 + A·Y)^B,   Y = ((P/P0)^{1/B} − 1)/A
// with A = a/T0 (a the temperature lapse rate, K/m; T0 the sea-level temperature, K) and
// B = −g/(a·R). Y is geopotential height above mean sea level, m (below 11 km it exceeds geometric
// height by under 0.2 %, 19 m at 11 km: a slowly varying bias that the filter's baro state x2 absorbs).
//
// Two parameter sets:
//  - icao(): the ICAO / ISO 2533 standard atmosphere (T0 = 288.15 K, a = −0.0065 K/m,
//    R = 287.05287 J/(kg·K), g = 9.80665 m/s²): A = −2.25577·10⁻⁵ /m, B = 5.25588. Reproduces the
//    ICAO tables to 0.1 Pa; the default.
//  - report_1986(): the report's rounded constants A = −2.2569·10⁻⁵ /m, B = 5.2386 (T0 = 288.16 K,
//    R ≈ 288). Within 3 m of ICAO at 1 km, 13 m at 5 km, 26 m at 10.75 km (tested); kept to replay the report.
//
// Valid range: the troposphere, −2 000 m to 11 000 m geopotential (ISO 2533 starts its tables at
// −2 km). The lower limit is below the report's 0 m on purpose: sea-level pressure above 101 325 Pa is
// an ordinary high-pressure day and gives a negative standard height, which the filter must accept.
// Outside the range the equations no longer describe the atmosphere and the functions throw.
#pragma once

#include <stdexcept>

namespace plans::atmosphere {

class OutOfRange : public std::out_of_range {
 public:
  using std::out_of_range::out_of_range;
};

inline constexpr double min_height_m = -2000.0;
inline constexpr double max_height_m = 11000.0;

struct StandardAtmosphere {
  double p0_pa;   // sea-level pressure
  double a_per_m; // A = lapse / T0, 1/m (negative)
  double b;       // B = −g/(lapse·R), dimensionless

  static constexpr StandardAtmosphere icao() {
    return {101325.0, -0.0065 / 288.15, 9.80665 / (0.0065 * 287.05287)};
  }
  static constexpr StandardAtmosphere report_1986() { return {101325.0, -2.2569e-5, 5.2386}; }

  // Pressure at a standard height. Throws OutOfRange outside [min_height_m, max_height_m] or for NaN.
  double pressure_pa(double height_m) const;
  // Standard height of a static pressure. Throws OutOfRange when the pressure is not positive, not
  // finite, or maps outside [min_height_m, max_height_m]; the message names the pressure and the range.
  double height_m(double pressure_pa) const;
  // Pressure bounds of the valid range (at max_height_m and min_height_m).
  double min_pressure_pa() const { return pressure_pa(max_height_m); }
  double max_pressure_pa() const { return pressure_pa(min_height_m); }
};

}  // namespace plans::atmosphere
