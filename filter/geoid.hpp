// Geoid undulation N: the height of the geoid (≈ mean sea level) above the WGS84 ellipsoid.
// Ellipsoidal height h = orthometric height H + N. GNSS and the magnetic model use h; the barometer
// and the elevation map use H.
#pragma once

#include "filter/grid.hpp"

namespace plans {

class Geoid {
 public:
  // grid: undulation in metres; must be global (wrap in longitude and reach both poles).
  // Throws std::invalid_argument otherwise.
  explicit Geoid(Grid grid);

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
