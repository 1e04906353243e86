// Geoid undulation N: the height of the geoid (≈ mean sea level) above the WGS84 ellipsoid.
// Ellipsoidal height h = orthometric height H + N. GNSS and the magnetic model use h; the barometer
// and the elevation map use H.
#pragma once

#include "filter/grid.hpp"

namespace plans {

class Geoid {
 public:
  // grid: undulation in metres; must be global (span all longitudes, its extent reach both poles)
  // and have no missing sample. Throws std::invalid_argument otherwise.
  explicit Geoid(Grid grid);

  // N in metres (bilinear, Grid::sample) at lat in degrees [-90, 90] and lon in degrees (any value,
  // taken modulo 360). Throws std::domain_error naming the point for a latitude outside [-90, 90] or
  // a non-finite input (a valid global grid answers everywhere else).
  double undulation_m(double lat_deg, double lon_deg) const;
  double to_ellipsoidal_m(double lat_deg, double lon_deg, double height_msl_m) const {
    return height_msl_m + undulation_m(lat_deg, lon_deg);
  }
  double to_msl_m(double lat_deg, double lon_deg, double height_ellipsoidal_m) const {
    return height_ellipsoidal_m - undulation_m(lat_deg, lon_deg);
  }

 private:
  Grid grid_;
};

}  // namespace plans
