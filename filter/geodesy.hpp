// Earth models and the dead-reckoning integration step of the report (§3.1).
//
// Units and conventions: angles in radians unless a name says _deg; latitude geodetic, +north,
// [-π/2, π/2]; longitude +east, wrapped to [-π, π); height above the ellipsoid in metres, +up;
// velocities in m/s with Vn +north, Ve +east.
#pragma once

#include <optional>

namespace plans::geodesy {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double deg = pi / 180.0;  // multiply degrees by this to get radians

// A reference ellipsoid: semi-major axis a (m) and flattening f.
struct Ellipsoid {
  double a_m;
  double f;

  static constexpr Ellipsoid wgs84() { return {6378137.0, 1.0 / 298.257223563}; }
  // The report's ellipsoid (1986).
  static constexpr Ellipsoid wgs72() { return {6378135.0, 1.0 / 298.26}; }

  constexpr double b_m() const { return a_m * (1.0 - f); }
  constexpr double e2() const { return f * (2.0 - f); }  // first eccentricity squared

  // Meridional radius of curvature Rn = a(1−e²)/(1−e² sin² lat)^{3/2}, m.
  double meridional_radius_m(double lat_rad) const;
  // Prime-vertical radius of curvature Re = a/(1−e² sin² lat)^{1/2}, m.
  double prime_vertical_radius_m(double lat_rad) const;
};

struct Position {
  double lat_rad = 0;
  double lon_rad = 0;
  double height_m = 0;
};

// Longitude wrapped to [-π, π).
double wrap_lon_rad(double lon_rad);

// Within this distance of a pole the DR step is taken in the pole's tangent plane instead of by the
// lat/lon rate equations, whose longitude rate is singular there (1/cos lat). Both agree to well under a
// millimetre per step at this distance (tested), so the switch is invisible.
inline constexpr double polar_plane_radius_m = 20000.0;

// One DR integration step over dt_s (report §3.1):
//   lat += Vn·dt/(Rn + h),   lon += Ve·dt/((Re + h)·cos lat)
// with Rn, Re at the starting latitude. When the pitch is known (+nose up), the odometer velocity is
// along the slope and its horizontal part is Vn·cos p, Ve·cos p. Height is not changed: the filter
// takes height from the barometer and the map, not from integrated slope.
//
// Near a pole (closer than polar_plane_radius_m, or ten steps) the step is taken as a straight line in
// the pole's tangent plane, with north and east those of the starting meridian; the vehicle may cross
// the pole, and comes out on the far meridian heading south. Exactly at a pole, "north" is that of the
// meridian lon_rad.
Position dr_step(const Ellipsoid& ellipsoid, const Position& from, double vn_mps, double ve_mps,
                 double dt_s, std::optional<double> pitch_rad = std::nullopt);

}  // namespace plans::geodesy
