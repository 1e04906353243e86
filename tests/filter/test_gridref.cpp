#include "filter/gridref.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace plans::gridref {
namespace {

struct ZoneCase {
  double lat, lon;
  bool ups;
  int zone;
  bool northern;
  const char* mgrs_prefix;  // grid zone designator + 100 km square
};

// Zone boundaries, the Norway and Svalbard exceptions, the poles, the antimeridian and ±0.
constexpr ZoneCase kZones[] = {
    {0.0, 0.0, false, 31, true, "31NAA"},
    {-0.0, 0.0, false, 31, false, "31MAV"},     // −0: the equator seen from the south
    {-1e-9, 0.0, false, 31, false, "31MAV"},    // the first millimetre south
    {0.0, -0.0, false, 31, true, "31N"},        // lon −0 is still zone 31
    {10.0, 5.999999, false, 31, true, "31P"},
    {10.0, 6.0, false, 32, true, "32P"},        // a zone edge belongs to the zone east of it
    {10.0, -180.0, false, 1, true, "01P"},
    {10.0, 180.0, false, 1, true, "01P"},       // reduced to −180: zone 1
    {10.0, 179.999999, false, 60, true, "60P"},
    {10.0, 539.0, false, 60, true, "60P"},      // longitude taken modulo 360
    {60.0, 5.0, false, 32, true, "32V"},        // Norway: 32V is widened west to 3°E
    {60.0, 2.9, false, 31, true, "31V"},
    {55.9, 5.0, false, 31, true, "31U"},        // south of the exception
    {78.0, 8.9, false, 31, true, "31X"},        // Svalbard: 31X to 9°E
    {78.0, 9.0, false, 33, true, "33X"},        // 33X 9–21°E
    {78.0, 21.0, false, 35, true, "35X"},       // 35X 21–33°E
    {78.0, 33.0, false, 37, true, "37X"},       // 37X 33–42°E
    {71.9, 9.0, false, 32, true, "32W"},        // south of the Svalbard band: normal zones
    {83.9999, -100.0, false, 14, true, "14X"},  // UTM holds up to 84°N
    {84.0001, -100.0, true, 0, true, "Y"},      // UPS north beyond, west of 0° is band Y
    {86.0, 100.0, true, 0, true, "Z"},          // east half is band Z
    {90.0, 0.0, true, 0, true, "Z"},
    {-80.0, 10.0, false, 32, false, "32C"},     // UTM holds down to 80°S
    {-80.0001, 10.0, true, 0, false, "B"},
    {-90.0, 0.0, true, 0, false, "B"},
    {75.0, -99.0, false, 14, true, "14X"},      // the report's pole-region scenario
};

TEST(GridRef, ZoneAndBandEdgeTable) {
  for (const auto& c : kZones) {
    SCOPED_TRACE(std::to_string(c.lat) + ", " + std::to_string(c.lon));
    const auto g = to_grid(c.lat, c.lon);
    EXPECT_EQ(g.ups, c.ups);
    EXPECT_EQ(g.zone, c.zone);
    EXPECT_EQ(g.northern, c.northern);
    EXPECT_EQ(g.mgrs.rfind(c.mgrs_prefix, 0), 0u) << g.mgrs;
  }
}

TEST(GridRef, KnownUtmCoordinates) {
  // The equator on a central meridian: easting 500 000 m, northing 0 (north) by definition.
  auto g = to_grid(0.0, 3.0);
  EXPECT_NEAR(g.easting_m, 500000.0, 1e-6);
  EXPECT_NEAR(g.northing_m, 0.0, 1e-6);
  EXPECT_NEAR(g.scale, 0.9996, 1e-12);
  EXPECT_NEAR(g.convergence_deg, 0.0, 1e-12);
  // Southern hemisphere: false northing 10 000 km; −0 is the same point seen from the south.
  g = to_grid(-0.0, 3.0);
  EXPECT_FALSE(g.northern);
  EXPECT_NEAR(g.northing_m, 10000000.0, 1e-6);
  g = to_grid(-1e-9, 3.0);
  EXPECT_NEAR(g.northing_m, 10000000.0, 0.01);
  // Ottawa, Parliament Hill (45.4236°N, 75.7009°W), zone 18: E 445 1xx, N 5 030 3xx (NRCan).
  g = to_grid(45.4236, -75.7009);
  EXPECT_EQ(g.zone, 18);
  EXPECT_NEAR(g.easting_m, 445166.0, 10.0);
  EXPECT_NEAR(g.northing_m, 5030300.0, 100.0);
}

TEST(GridRef, PolesAreTheCentreOfUps) {
  for (double lon : {-180.0, -90.0, 0.0, 45.0, 180.0}) {
    const auto n = to_grid(90.0, lon);
    EXPECT_NEAR(n.easting_m, 2000000.0, 1e-6);
    EXPECT_NEAR(n.northing_m, 2000000.0, 1e-6);
    const auto s = to_grid(-90.0, lon);
    EXPECT_NEAR(s.easting_m, 2000000.0, 1e-6);
    EXPECT_NEAR(s.northing_m, 2000000.0, 1e-6);
  }
  EXPECT_EQ(to_grid(90.0, 0.0).mgrs, "ZAH0000000000");
  EXPECT_EQ(to_grid(-90.0, 0.0).mgrs, "BAN0000000000");
  EXPECT_NEAR(to_grid(90.0, 0.0).scale, 0.994, 1e-12);
}

TEST(GridRef, MgrsPrecisionAndRoundTrip) {
  EXPECT_EQ(to_grid(45.4236, -75.7009, 0).mgrs.size(), 5u);   // 18TVR: the 100 km square
  EXPECT_EQ(to_grid(45.4236, -75.7009, 5).mgrs.size(), 15u);  // 1 m
  for (const auto& c : kZones) {
    const auto g = to_grid(c.lat, c.lon, 5);
    const auto back = from_mgrs(g.mgrs);
    // MGRS truncates to the metre and decodes to the square's centre: within ~0.7 m.
    const auto d = geodesic_inverse(std::clamp(c.lat, -90.0, 90.0), c.lon, back.lat_deg, back.lon_deg);
    EXPECT_LT(d.distance_m, 1.0) << g.mgrs;
  }
}

TEST(GridRef, UtmRoundTrip) {
  for (double lat = -79.5; lat <= 83.5; lat += 7.3) {
    for (double lon = -179.5; lon < 180; lon += 23.1) {
      const auto g = to_grid(lat, lon);
      const auto back = from_grid(g.zone, g.northern, g.easting_m, g.northing_m);
      EXPECT_NEAR(back.lat_deg, lat, 1e-9);
      EXPECT_NEAR(back.lon_deg, lon, 1e-9);
    }
  }
}

TEST(GridRef, BadInputIsAnErrorThatNamesIt) {
  EXPECT_THROW(to_grid(91.0, 0.0), std::invalid_argument);
  EXPECT_THROW(to_grid(-90.5, 0.0), std::invalid_argument);
  EXPECT_THROW(to_grid(std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(to_grid(0.0, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(to_grid(0.0, 0.0, 12), std::invalid_argument);
  EXPECT_THROW(from_mgrs("not a grid ref"), std::invalid_argument);
  EXPECT_THROW(from_grid(31, true, 5e7, 0.0), std::invalid_argument);
  try {
    to_grid(91.0, 0.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("latitude 91"), std::string::npos) << e.what();
  }
}

TEST(Geodesic, WaypointDistanceAndAzimuth) {
  // Along the equator a quarter of the way round: a·π/2.
  auto g = geodesic_inverse(0, 0, 0, 90);
  EXPECT_NEAR(g.distance_m, 6378137.0 * M_PI / 2, 1e-3);
  EXPECT_NEAR(g.initial_azimuth_deg, 90.0, 1e-9);
  // Pole to pole along a meridian: twice the quarter meridian 10 001 965.729 m.
  g = geodesic_inverse(-90, 0, 90, 0);
  EXPECT_NEAR(g.distance_m, 2 * 10001965.729, 1e-3);
  // Across the antimeridian the short way (≈ 2·111 km·cos 70°... a small step), not round the world.
  g = geodesic_inverse(70, 179.5, 70, -179.5);
  EXPECT_LT(g.distance_m, 40000.0);
  EXPECT_NEAR(g.initial_azimuth_deg, 90.0, 0.5);
  // Resolute (74.70°N, 95.0°W) to Eureka (79.99°N, 85.93°W) against the great circle on a sphere of
  // the mean radius (haversine and its initial bearing): within 0.5 % and half a degree.
  const double p1 = 74.70 * M_PI / 180, p2 = 79.99 * M_PI / 180, dl = (-85.93 + 95.0) * M_PI / 180;
  const double hav = std::pow(std::sin((p2 - p1) / 2), 2) +
                     std::cos(p1) * std::cos(p2) * std::pow(std::sin(dl / 2), 2);
  const double sphere_m = 2 * 6371008.8 * std::asin(std::sqrt(hav));
  const double sphere_az = std::atan2(std::sin(dl) * std::cos(p2), std::cos(p1) * std::sin(p2) -
                                      std::sin(p1) * std::cos(p2) * std::cos(dl)) * 180 / M_PI;
  g = geodesic_inverse(74.70, -95.0, 79.99, -85.93);
  EXPECT_NEAR(g.distance_m, sphere_m, 0.005 * sphere_m);
  EXPECT_NEAR(g.initial_azimuth_deg, sphere_az, 0.5);
  EXPECT_NE(g.distance_m, sphere_m);
}

TEST(Geodesic, DirectInvertsInverse) {
  const double lat = 65, lon = -100;
  for (double az : {0.0, 45.0, 135.0, -90.0, 180.0}) {
    const auto p = geodesic_direct(lat, lon, az, 250e3);
    const auto g = geodesic_inverse(lat, lon, p.lat_deg, p.lon_deg);
    EXPECT_NEAR(g.distance_m, 250e3, 1e-6);
    EXPECT_NEAR(std::remainder(g.initial_azimuth_deg - az, 360.0), 0.0, 1e-9);
  }
  // Driving 100 km "north" from the north pole along meridian 0 arrives on meridian 180.
  const auto p = geodesic_direct(90, 0, 0, 100e3);
  EXPECT_NEAR(std::abs(p.lon_deg), 180.0, 1e-9);
  EXPECT_LT(p.lat_deg, 90.0);
}

}  // namespace
}  // namespace plans::gridref
