#include "filter/gridref.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/MGRS.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <stdexcept>

namespace plans::gridref {
namespace {

void check_lat_lon(double lat_deg, double lon_deg) {
  if (!std::isfinite(lat_deg) || lat_deg < -90.0 || lat_deg > 90.0) {
    throw std::invalid_argument("latitude " + std::to_string(lat_deg) +
                                " is outside [-90, 90] degrees");
  }
  if (!std::isfinite(lon_deg)) {
    throw std::invalid_argument("longitude " + std::to_string(lon_deg) + " is not a finite number");
  }
}

}  // namespace

GridPosition to_grid(double lat_deg, double lon_deg, int mgrs_digits) {
  check_lat_lon(lat_deg, lon_deg);
  if (mgrs_digits < 0 || mgrs_digits > 11) {
    throw std::invalid_argument("MGRS precision " + std::to_string(mgrs_digits) +
                                " is outside 0..11 digits");
  }
  GridPosition g;
  GeographicLib::UTMUPS::Forward(lat_deg, lon_deg, g.zone, g.northern, g.easting_m, g.northing_m,
                                 g.convergence_deg, g.scale);
  g.ups = g.zone == GeographicLib::UTMUPS::UPS;
  GeographicLib::MGRS::Forward(g.zone, g.northern, g.easting_m, g.northing_m, lat_deg, mgrs_digits,
                               g.mgrs);
  return g;
}

LatLon from_grid(int zone, bool northern, double easting_m, double northing_m) {
  try {
    LatLon p;
    GeographicLib::UTMUPS::Reverse(zone, northern, easting_m, northing_m, p.lat_deg, p.lon_deg);
    return p;
  } catch (const GeographicLib::GeographicErr& e) {
    throw std::invalid_argument(e.what());
  }
}

LatLon from_mgrs(const std::string& mgrs) {
  try {
    int zone = 0;
    bool northern = true;
    double x = 0, y = 0;
    int prec = 0;
    GeographicLib::MGRS::Reverse(mgrs, zone, northern, x, y, prec, true);
    return from_grid(zone, northern, x, y);
  } catch (const GeographicLib::GeographicErr& e) {
    throw std::invalid_argument("MGRS reference '" + mgrs + "': " + e.what());
  }
}

Geodesic geodesic_inverse(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg) {
  check_lat_lon(lat1_deg, lon1_deg);
  check_lat_lon(lat2_deg, lon2_deg);
  Geodesic g;
  GeographicLib::Geodesic::WGS84().Inverse(lat1_deg, lon1_deg, lat2_deg, lon2_deg, g.distance_m,
                                           g.initial_azimuth_deg, g.final_azimuth_deg);
  return g;
}

LatLon geodesic_direct(double lat_deg, double lon_deg, double azimuth_deg, double distance_m) {
  check_lat_lon(lat_deg, lon_deg);
  if (!std::isfinite(azimuth_deg) || !std::isfinite(distance_m)) {
    throw std::invalid_argument("geodesic azimuth and distance must be finite numbers");
  }
  LatLon p;
  GeographicLib::Geodesic::WGS84().Direct(lat_deg, lon_deg, azimuth_deg, distance_m, p.lat_deg,
                                          p.lon_deg);
  return p;
}

}  // namespace plans::gridref
