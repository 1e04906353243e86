// Shared by the Transit tests: passes, earth models and the range to the satellite.
#pragma once

#include <limits>

#include "filter/transit.hpp"

namespace plans::transit::test {

using geodesy::deg;
using geodesy::pi;

inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr double knot_mps = 1852.0 / 3600.0;

inline TransitPass pass_at(double lat_deg, double alpha_deg, Direction d = Direction::northbound,
                    Side s = Side::east, double lon_deg = -100.0, double h_m = 200.0) {
  return {{lat_deg * deg, lon_deg * deg, h_m}, alpha_deg * deg, d, s};
}

inline TransitModel no_rotation() {
  TransitModel m;
  m.earth_rotation = false;
  return m;
}

inline TransitModel flat(double inclination_deg = 90.0) {
  TransitModel m;
  m.earth = EarthModel::flat;
  m.inclination_rad = inclination_deg * deg;
  return m;
}

// Range from the (stationary) fix to the satellite.
inline double range_m(const PassGeometry& g, double t) { return (g.satellite_m(t) - g.fix_m()).norm(); }

}  // namespace plans::transit::test
