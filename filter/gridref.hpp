// Map grid references and geodesics on WGS84, through GeographicLib.
//
// UTM between 80°S and 84°N, UPS beyond, with the standard zone rules (including the Norway 32V and
// Svalbard 31X/33X/35X/37X exceptions), and MGRS. Angles in degrees; eastings/northings in metres
// (false easting/northing included). The sign of latitude picks the hemisphere, so −0 is the equator
// seen from the south (northing 10 000 000 m) and +0 from the north (northing 0), as in GeographicLib:
// the same point. Longitude is reduced to [−180, 180), so 180 and −180 are both zone 1.
#pragma once

#include <string>

namespace plans::gridref {

struct GridPosition {
  bool ups = false;       // true: Universal Polar Stereographic, zone == 0
  int zone = 0;           // UTM zone 1..60, 0 for UPS
  bool northern = true;   // hemisphere
  double easting_m = 0;
  double northing_m = 0;
  double convergence_deg = 0;  // meridian convergence: grid north's bearing from true north, +cw
  double scale = 1;            // point scale factor
  std::string mgrs;            // MGRS reference at the requested precision
};

// lat_deg in [-90, 90], lon_deg finite (any value; taken modulo 360). mgrs_digits: digits per
// coordinate in the MGRS string, 0..11 (5 = 1 m). Throws std::invalid_argument naming the bad value.
GridPosition to_grid(double lat_deg, double lon_deg, int mgrs_digits = 5);

struct LatLon {
  double lat_deg = 0;
  double lon_deg = 0;
};

// The inverse: UTM/UPS easting/northing back to geodetic. zone 0 means UPS. Throws
// std::invalid_argument when the coordinates are outside the zone's valid range.
LatLon from_grid(int zone, bool northern, double easting_m, double northing_m);
// Parse an MGRS reference (the centre of its square). Throws std::invalid_argument naming it.
LatLon from_mgrs(const std::string& mgrs);

// Shortest path on the ellipsoid between two points (for waypoints): distance in metres, azimuths in
// degrees clockwise from true north at the start and at the end, in (−180, 180].
struct Geodesic {
  double distance_m = 0;
  double initial_azimuth_deg = 0;
  double final_azimuth_deg = 0;
};
Geodesic geodesic_inverse(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg);
// The point reached from (lat, lon) along azimuth_deg after distance_m.
LatLon geodesic_direct(double lat_deg, double lon_deg, double azimuth_deg, double distance_m);

}  // namespace plans::gridref
