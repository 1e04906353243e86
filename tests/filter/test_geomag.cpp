// Synthesis (filter/geomag.cpp): NOAA test values, IGRF interpolation and dip pole, a hand-computed
// dipole, the geographic poles, rates, range errors and decimal_year.
#include "filter/geomag.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <GeographicLib/Geocentric.hpp>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace plans::geomag {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double rad = std::numbers::pi / 180.0;

MagneticModel load_wmm(const std::string& file) {
  std::ifstream in(std::string(PLANS_SOURCE_DATA_DIR) + "/geomag/" + file);
  if (!in) throw std::runtime_error("cannot open " + file);
  return MagneticModel::from_wmm_cof(in, file);
}

MagneticModel load_igrf() {
  std::ifstream in(std::string(PLANS_SOURCE_DATA_DIR) + "/geomag/igrf14coeffs.txt");
  if (!in) throw std::runtime_error("cannot open igrf14coeffs.txt");
  return MagneticModel::from_igrf_table(in, "igrf14coeffs.txt");
}

// Difference of two angles in degrees, wrapped to [-180, 180).
double angle_diff(double a, double b) { return std::remainder(a - b, 360.0); }

// One row of a NOAA *_TestValues.txt file: year, height km, lat, lon, D, I, H, X, Y, Z, F and the
// seven rates in the same order.
struct TestRow {
  std::array<double, 18> v{};
};

std::vector<TestRow> read_test_values(const std::string& file) {
  std::ifstream in(std::string(PLANS_TEST_DATA_DIR) + "/geomag/" + file);
  if (!in) throw std::runtime_error("cannot open " + file);
  std::vector<TestRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::istringstream fields(line);
    TestRow row;
    for (double& x : row.v) fields >> x;
    if (!fields) throw std::runtime_error(file + ": bad row '" + line + "'");
    rows.push_back(row);
  }
  return rows;
}

struct Tolerance {
  double angle_deg, field_nt, angle_rate, field_rate;
};

// Compares every row, records the largest errors and prints them.
void check_test_values(const MagneticModel& model, const std::string& file,
                       std::size_t rows_expected, Tolerance tol) {
  const auto rows = read_test_values(file);
  ASSERT_EQ(rows.size(), rows_expected);
  std::array<double, 14> max_err{};
  for (const auto& row : rows) {
    const auto& v = row.v;
    const MagneticElements e = model.evaluate(v[2], v[3], v[1], v[0]);
    const std::array<double, 14> got = {e.declination_deg,
                                        e.inclination_deg,
                                        e.h_nt,
                                        e.x_nt,
                                        e.y_nt,
                                        e.z_nt,
                                        e.f_nt,
                                        e.declination_rate_deg_per_yr,
                                        e.inclination_rate_deg_per_yr,
                                        e.h_rate_nt_per_yr,
                                        e.x_rate_nt_per_yr,
                                        e.y_rate_nt_per_yr,
                                        e.z_rate_nt_per_yr,
                                        e.f_rate_nt_per_yr};
    for (std::size_t i = 0; i < got.size(); ++i) {
      const double err =
          i == 0 ? std::abs(angle_diff(got[i], v[4 + i])) : std::abs(got[i] - v[4 + i]);
      max_err[i] = std::max(max_err[i], err);
      const bool angle = i == 0 || i == 1, rate = i >= 7, rate_angle = i == 7 || i == 8;
      const double limit = rate ? (rate_angle ? tol.angle_rate : tol.field_rate)
                                : (angle ? tol.angle_deg : tol.field_nt);
      EXPECT_LE(err, limit) << file << " element " << i << " at year " << v[0] << " h " << v[1]
                            << " lat " << v[2] << " lon " << v[3] << ": got " << got[i] << ", NOAA "
                            << v[4 + i];
    }
  }
  std::cout << file << " max |error| D I H X Y Z F, then rates:";
  for (double m : max_err) std::cout << ' ' << m;
  std::cout << '\n';
}

TEST(GeomagNoaa, Wmm2025AllTestValues) {
  // D, I are printed to 0.01°, so they agree within half of that. The rest is printed to 1e-6:
  // Y, Z and all rates agree to ~2e-6, X (hence H, F) only to 7e-4 nT, a quirk of NOAA's dP/dθ
  // that an independent synthesis (dP/dθ by differencing Rodrigues' P_n^m) does not share.
  check_test_values(load_wmm("WMM2025.COF"), "WMM2025_TestValues.txt", 100,
                    {0.005 + 1e-6, 1e-3, 1e-5, 1e-5});
}

TEST(GeomagNoaa, Wmm2020AllTestValues) {
  // Printed to 0.01° / 0.1 nT and rates to 0.1: half a unit of the last digit, plus a margin.
  check_test_values(load_wmm("WMM2020.COF"), "WMM2020_TestValues.txt", 100,
                    {0.005 + 1e-4, 0.05 + 1e-3, 0.05 + 1e-3, 0.05 + 1e-3});
}

// --- IGRF ---

TEST(GeomagIgrf, AgreesWithWmm2025At2025) {
  const MagneticModel igrf = load_igrf(), wmm = load_wmm("WMM2025.COF");
  double max_xyz = 0, max_d = 0;
  for (double lat = -60; lat <= 60; lat += 15)
    for (double lon = -180; lon < 180; lon += 30) {
      const auto a = igrf.evaluate(lat, lon, 0.0, 2025.0), b = wmm.evaluate(lat, lon, 0.0, 2025.0);
      EXPECT_NEAR(a.x_nt, b.x_nt, 150.0) << lat << ' ' << lon;
      EXPECT_NEAR(a.y_nt, b.y_nt, 150.0) << lat << ' ' << lon;
      EXPECT_NEAR(a.z_nt, b.z_nt, 150.0) << lat << ' ' << lon;
      EXPECT_LE(std::abs(angle_diff(a.declination_deg, b.declination_deg)), 0.5)
          << lat << ' ' << lon;
      max_xyz = std::max({max_xyz, std::abs(a.x_nt - b.x_nt), std::abs(a.y_nt - b.y_nt),
                          std::abs(a.z_nt - b.z_nt)});
      max_d = std::max(max_d, std::abs(angle_diff(a.declination_deg, b.declination_deg)));
    }
  std::cout << "IGRF-14 vs WMM2025 at 2025.0: max |dXYZ| " << max_xyz << " nT, max |dD| " << max_d
            << " deg\n";
}

TEST(GeomagIgrf, CoefficientsAtEpochsMidpointsAndAfterLastEpoch) {
  const MagneticModel m = load_igrf();
  const std::size_t g10 = GaussCoefficients::index(1, 0), h11 = GaussCoefficients::index(1, 1);
  // Values from igrf14coeffs.txt.
  const auto [c1985, r1985] = m.coefficients_at(1985.0);
  EXPECT_EQ(c1985.g[g10], -29873.0);
  EXPECT_EQ(c1985.h[h11], 5500.0);
  EXPECT_NEAR(r1985.g[g10], (-29775.0 + 29873.0) / 5.0, 1e-12);  // slope to 1990
  const auto [c2000, r2000] = m.coefficients_at(2000.0);
  EXPECT_EQ(c2000.h[h11], 5186.1);

  const auto [mid, mid_rate] = m.coefficients_at(1987.5);
  EXPECT_NEAR(mid.g[g10], (-29873.0 - 29775.0) / 2.0, 1e-9);
  EXPECT_NEAR(mid.h[h11], (5500.0 + 5406.0) / 2.0, 1e-9);
  EXPECT_NEAR(mid_rate.h[h11], (5406.0 - 5500.0) / 5.0, 1e-12);
  // Every coefficient, not just two, is the mean halfway.
  const auto [c1990, r1990] = m.coefficients_at(1990.0);
  for (std::size_t k = 0; k < mid.g.size(); ++k) {
    EXPECT_NEAR(mid.g[k], (c1985.g[k] + c1990.g[k]) / 2.0, 1e-9) << k;
    EXPECT_NEAR(mid.h[k], (c1985.h[k] + c1990.h[k]) / 2.0, 1e-9) << k;
  }

  const auto [c2027, r2027] = m.coefficients_at(2027.0);
  EXPECT_NEAR(c2027.g[g10], -29350.0 + 2.0 * 12.6, 1e-9);
  EXPECT_NEAR(r2027.g[g10], 12.6, 1e-12);
  EXPECT_NEAR(c2027.h[h11], 4545.5 - 2.0 * 21.5, 1e-9);
  EXPECT_NEAR(r2027.h[h11], -21.5, 1e-12);
}

TEST(GeomagIgrf, FieldBetweenEpochsIsInterpolatedAndItsRateIsTheSlope) {
  const MagneticModel m = load_igrf();
  for (const auto& [lat, lon] :
       std::vector<std::pair<double, double>>{{60, -100}, {-30, 20}, {78, 15}}) {
    const auto a = m.evaluate(lat, lon, 0.3, 1985.0), b = m.evaluate(lat, lon, 0.3, 1990.0);
    const auto mid = m.evaluate(lat, lon, 0.3, 1987.5);
    // X, Y, Z are linear in the coefficients.
    EXPECT_NEAR(mid.x_nt, (a.x_nt + b.x_nt) / 2, 1e-6);
    EXPECT_NEAR(mid.y_nt, (a.y_nt + b.y_nt) / 2, 1e-6);
    EXPECT_NEAR(mid.z_nt, (a.z_nt + b.z_nt) / 2, 1e-6);
    EXPECT_NEAR(mid.x_rate_nt_per_yr, (b.x_nt - a.x_nt) / 5, 1e-6);
    EXPECT_NEAR(mid.y_rate_nt_per_yr, (b.y_nt - a.y_nt) / 5, 1e-6);
    EXPECT_NEAR(mid.z_rate_nt_per_yr, (b.z_nt - a.z_nt) / 5, 1e-6);
  }
}

TEST(GeomagIgrf, Epoch1985HasDegreeTenContentOnly) {
  const MagneticModel m = load_igrf();
  ASSERT_EQ(m.degree(), 13);
  const auto [c, rate] = m.coefficients_at(1985.0);
  for (int n = 11; n <= 13; ++n)
    for (int mm = 0; mm <= n; ++mm) {
      EXPECT_EQ(c.g[GaussCoefficients::index(n, mm)], 0.0) << n << ' ' << mm;
      EXPECT_EQ(c.h[GaussCoefficients::index(n, mm)], 0.0) << n << ' ' << mm;
    }
  EXPECT_EQ(c.h[GaussCoefficients::index(10, 10)], -6.0);  // degree 10 is there
  const auto [c2000, r2000] = m.coefficients_at(2000.0);
  EXPECT_EQ(c2000.g[GaussCoefficients::index(11, 0)], 2.7);  // and from 2000 degree 13
  EXPECT_EQ(c2000.g[GaussCoefficients::index(13, 13)], 0.1);
}

TEST(GeomagIgrf, NorthDipPoleIn1985IsInTheCanadianArctic) {
  // Alken et al. (2021), "International Geomagnetic Reference Field: the thirteenth generation",
  // Earth Planets Space 73:49, Table 4 (dip poles from IGRF, WGS84 geodetic): north dip pole
  // 1985.0 at 77.40°N 102.61°W, 1990.0 at 78.10°N 103.69°W; linearly at 1985.5: 77.47°N 102.72°W.
  // (The 1984 survey of Newitt & Niblett, Can. J. Earth Sci. 1986, put it at 77.0°N 102.3°W.)
  const MagneticModel m = load_igrf();
  double best_i = -90, best_lat = 0, best_lon = 0;
  for (double lat = 70; lat <= 82 + 1e-9; lat += 0.05)
    for (double lon = -115; lon <= -90 + 1e-9; lon += 0.05) {
      const double i = m.evaluate(lat, lon, 0.0, 1985.5).inclination_deg;
      if (i > best_i) best_i = i, best_lat = lat, best_lon = lon;
    }
  const double published_lat = 77.47, published_lon = -102.72;
  const double cos_angle = std::sin(best_lat * rad) * std::sin(published_lat * rad) +
                           std::cos(best_lat * rad) * std::cos(published_lat * rad) *
                               std::cos((best_lon - published_lon) * rad);
  const double angle_deg = std::acos(std::min(1.0, cos_angle)) / rad;
  std::cout << "IGRF-14 north dip pole 1985.5: " << best_lat << " N " << -best_lon << " W, I "
            << best_i << ", " << angle_deg << " deg from published\n";
  EXPECT_LT(angle_deg, 0.1);
  EXPECT_LT(m.evaluate(best_lat, best_lon, 0.0, 1985.5).h_nt, 300.0);
  EXPECT_GT(best_i, 89.9);
}

TEST(GeomagIgrf, DatesOutsideTheTableAreRejected) {
  const MagneticModel m = load_igrf();
  EXPECT_EQ(m.name(), "IGRF-14");
  EXPECT_NO_THROW(m.evaluate(10, 10, 0, 1900.0));
  EXPECT_NO_THROW(m.evaluate(10, 10, 0, 2030.0));
  try {
    m.evaluate(10, 10, 0, 1899.9);
    FAIL() << "no throw";
  } catch (const OutOfRange& e) {
    EXPECT_STREQ(e.what(), "IGRF-14 covers 1900.0 to 2030.0; 1899.9 is outside");
  }
  EXPECT_THROW(m.evaluate(10, 10, 0, 2030.1), OutOfRange);
}

// --- a hand-computable axial dipole, g10 = -30000 nT ---

MagneticModel dipole(double g10_rate = 0.0) {
  GaussCoefficients c{1, {0, -30000, 0}, {0, 0, 0}}, sv{1, {0, g10_rate, 0}, {0, 0, 0}};
  return MagneticModel("dipole", {2000.0}, {c}, sv, 2010.0);
}

TEST(GeomagDipole, EquatorAndPoleAtTheReferenceRadius) {
  const MagneticModel m = dipole();
  // Geodetic = geocentric on the equator and at the poles; choose h so that r = 6371.2 km.
  const double a = 6378.137, b = a * (1 - 1 / 298.257223563);
  const auto eq = m.evaluate(0, 0, 6371.2 - a, 2005);
  EXPECT_NEAR(eq.x_nt, 30000, 1e-9);
  EXPECT_NEAR(eq.y_nt, 0, 1e-9);
  EXPECT_NEAR(eq.z_nt, 0, 1e-9);
  EXPECT_NEAR(eq.declination_deg, 0, 1e-12);
  EXPECT_NEAR(eq.inclination_deg, 0, 1e-9);
  const auto np = m.evaluate(90, 0, 6371.2 - b, 2005);
  EXPECT_NEAR(np.z_nt, 60000, 1e-9);
  EXPECT_NEAR(np.h_nt, 0, 1e-9);
  EXPECT_NEAR(np.inclination_deg, 90, 1e-9);
  const auto sp = m.evaluate(-90, 0, 6371.2 - b, 2005);
  EXPECT_NEAR(sp.z_nt, -60000, 1e-9);
  // An axial dipole has its dip poles on the geographic ones: H = 0, D undefined and given as 0.
  const auto dip = dipole(10.0).evaluate(90, 30, 0, 2005);
  EXPECT_EQ(dip.h_nt, 0.0);
  EXPECT_EQ(dip.declination_deg, 0.0);
  EXPECT_EQ(dip.declination_rate_deg_per_yr, 0.0);
  EXPECT_EQ(dip.h_rate_nt_per_yr, 0.0);
  EXPECT_EQ(dip.inclination_rate_deg_per_yr, 0.0);
  EXPECT_LT(dip.z_rate_nt_per_yr, 0.0);
}

TEST(GeomagDipole, SignsAndGeocentricRotationAtMidLatitude) {
  const MagneticModel m = dipole(10.0);
  const GeographicLib::Geocentric wgs84(6378137.0, 1 / 298.257223563);
  for (double lat : {-60.0, -20.0, 30.0, 45.0, 80.0}) {
    const double lon = 30, h_km = 2;
    const auto e = m.evaluate(lat, lon, h_km, 2004);
    double xe = 0, ye = 0, ze = 0;
    wgs84.Forward(lat, lon, h_km * 1000, xe, ye, ze);
    const double r_km = std::sqrt(xe * xe + ye * ye + ze * ze) / 1000;
    const double lat_c = std::atan2(ze, std::hypot(xe, ye));
    const double scale = std::pow(6371.2 / r_km, 3);
    // Dipole: north 30000 cos φ', down 60000 sin φ' (times (a/r)³), then rotate by φ' - φ.
    const double g10 = -30000 + 4 * 10.0;  // at 2004
    const double north = -g10 * std::cos(lat_c) * scale, down = -2 * g10 * std::sin(lat_c) * scale;
    const double psi = lat_c - lat * rad;
    EXPECT_NEAR(e.x_nt, north * std::cos(psi) - down * std::sin(psi), 1e-8) << lat;
    EXPECT_NEAR(e.z_nt, north * std::sin(psi) + down * std::cos(psi), 1e-8) << lat;
    EXPECT_EQ(e.y_nt, 0.0);
    EXPECT_EQ(e.declination_deg, 0.0);
    EXPECT_GT(e.x_nt, 0);
    EXPECT_EQ(e.z_nt > 0, lat > 0);  // down in the north
    // g10 grows by 10/30000 per year towards zero, so the field shrinks by that fraction.
    EXPECT_NEAR(e.x_rate_nt_per_yr, -e.x_nt * 10 / (30000 - 40), 1e-9);
    EXPECT_NEAR(e.f_rate_nt_per_yr, -e.f_nt * 10 / (30000 - 40), 1e-9);
    EXPECT_NEAR(e.declination_rate_deg_per_yr, 0, 1e-15);
    EXPECT_NEAR(e.inclination_rate_deg_per_yr, 0, 1e-12);
  }
}

// --- geographic poles ---

TEST(GeomagPoles, PoleIsTheLimitAlongTheMeridian) {
  for (const MagneticModel& m : {load_wmm("WMM2025.COF"), load_igrf()}) {
    for (double lon : {-180.0, -121.0, 0.0, 45.0, 90.0, 179.0}) {
      for (double sign : {1.0, -1.0}) {
        const auto at = m.evaluate(90 * sign, lon, 1.0, 2027.3);
        const auto near = m.evaluate(89.99999 * sign, lon, 1.0, 2027.3);
        SCOPED_TRACE(m.name() + " lat " + std::to_string(90 * sign) + " lon " +
                     std::to_string(lon));
        EXPECT_NEAR(at.x_nt, near.x_nt, 1.0);
        EXPECT_NEAR(at.y_nt, near.y_nt, 1.0);
        EXPECT_NEAR(at.z_nt, near.z_nt, 1.0);
        EXPECT_NEAR(at.x_rate_nt_per_yr, near.x_rate_nt_per_yr, 0.01);
        EXPECT_NEAR(at.y_rate_nt_per_yr, near.y_rate_nt_per_yr, 0.01);
        EXPECT_NEAR(angle_diff(at.declination_deg, near.declination_deg), 0, 0.01);
        EXPECT_NEAR(at.inclination_deg, near.inclination_deg, 0.01);
        EXPECT_NEAR(at.declination_rate_deg_per_yr, near.declination_rate_deg_per_yr, 0.01);
        EXPECT_TRUE(std::isfinite(at.declination_rate_deg_per_yr));
      }
    }
  }
}

TEST(GeomagPoles, HorizontalFrameTurnsWithLongitude) {
  const MagneticModel m = load_wmm("WMM2025.COF");
  for (double sign : {1.0, -1.0}) {
    const auto ref = m.evaluate(90 * sign, 0, 0, 2026);
    EXPECT_GT(ref.h_nt, 1000);  // the dip poles are far from the geographic ones
    for (double lon = -180; lon <= 180; lon += 22.5) {
      const auto e = m.evaluate(90 * sign, lon, 0, 2026);
      SCOPED_TRACE("lat " + std::to_string(90 * sign) + " lon " + std::to_string(lon));
      EXPECT_NEAR(e.h_nt, ref.h_nt, 1e-6);
      EXPECT_NEAR(e.z_nt, ref.z_nt, 1e-6);
      EXPECT_NEAR(e.f_nt, ref.f_nt, 1e-6);
      EXPECT_NEAR(e.h_rate_nt_per_yr, ref.h_rate_nt_per_yr, 1e-6);
      // North at the north pole points along -lon: D - lon is fixed; at the south pole D + lon.
      EXPECT_NEAR(angle_diff(e.declination_deg - sign * lon, ref.declination_deg), 0, 1e-9);
    }
  }
}

// --- rates ---

TEST(GeomagRates, MatchCentralDifferences) {
  for (const MagneticModel& m : {load_wmm("WMM2025.COF"), load_igrf()}) {
    for (const auto& p : std::vector<std::array<double, 4>>{{69.7, 18.9, 0.1, 2027.0},
                                                            {-33, 151, 0, 2025.6},
                                                            {0, -60, 300, 2029.4},
                                                            {82.5, -62.3, 0.5, 2028.0},
                                                            {-77.8, 166.7, 0.1, 2026.2}}) {
      const auto e = m.evaluate(p[0], p[1], p[2], p[3]);
      const auto a = m.evaluate(p[0], p[1], p[2], p[3] - 0.5);
      const auto b = m.evaluate(p[0], p[1], p[2], p[3] + 0.5);
      SCOPED_TRACE(m.name() + " lat " + std::to_string(p[0]));
      // Linear in time: exact up to rounding.
      EXPECT_NEAR(e.x_rate_nt_per_yr, b.x_nt - a.x_nt, 1e-7);
      EXPECT_NEAR(e.y_rate_nt_per_yr, b.y_nt - a.y_nt, 1e-7);
      EXPECT_NEAR(e.z_rate_nt_per_yr, b.z_nt - a.z_nt, 1e-7);
      // Nonlinear functions of X, Y, Z: the central difference errs by O(Δt²).
      EXPECT_NEAR(e.h_rate_nt_per_yr, b.h_nt - a.h_nt, 1e-2);
      EXPECT_NEAR(e.f_rate_nt_per_yr, b.f_nt - a.f_nt, 1e-2);
      EXPECT_NEAR(e.declination_rate_deg_per_yr, angle_diff(b.declination_deg, a.declination_deg),
                  1e-4);
      EXPECT_NEAR(e.inclination_rate_deg_per_yr, b.inclination_deg - a.inclination_deg, 1e-4);
    }
  }
}

// --- input ranges ---

std::string out_of_range_message(const MagneticModel& m, double lat, double lon, double h,
                                 double t) {
  try {
    m.evaluate(lat, lon, h, t);
  } catch (const OutOfRange& e) {
    return e.what();
  }
  return "no throw";
}

TEST(GeomagRange, RejectsWhatTheModelDoesNotCover) {
  const MagneticModel m = load_wmm("WMM2025.COF");
  const double nan = std::nan(""), inf = INFINITY;
  EXPECT_EQ(out_of_range_message(m, 10, 10, 0, 2031.2),
            "WMM-2025 covers 2025.0 to 2030.0; 2031.2 is outside");
  EXPECT_THAT(out_of_range_message(m, 10, 10, 0, 2024.99), HasSubstr("2024.99 is outside"));
  EXPECT_THAT(out_of_range_message(m, 10, 10, 0, nan),
              AllOf(HasSubstr("WMM-2025"), HasSubstr("nan")));
  EXPECT_THAT(out_of_range_message(m, 90.001, 10, 0, 2026), HasSubstr("latitude 90.001"));
  EXPECT_THAT(out_of_range_message(m, -90.5, 10, 0, 2026), HasSubstr("latitude -90.5"));
  EXPECT_THAT(out_of_range_message(m, nan, 10, 0, 2026), HasSubstr("latitude nan"));
  EXPECT_THAT(out_of_range_message(m, 10, inf, 0, 2026), HasSubstr("longitude inf"));
  EXPECT_THAT(out_of_range_message(m, 10, nan, 0, 2026), HasSubstr("longitude nan"));
  EXPECT_THAT(out_of_range_message(m, 10, 10, -10.5, 2026), HasSubstr("height -10.5 km"));
  EXPECT_THAT(out_of_range_message(m, 10, 10, 1000.5, 2026), HasSubstr("height 1000.5 km"));
  EXPECT_THAT(out_of_range_message(m, 10, 10, nan, 2026), HasSubstr("height nan km"));
  // The edges are inside, and longitude is any finite value.
  EXPECT_EQ(out_of_range_message(m, 90, 10, -10, 2025.0), "no throw");
  EXPECT_EQ(out_of_range_message(m, -90, 10, 1000, 2030.0), "no throw");
  const auto wrapped = m.evaluate(45, 10 + 720, 0, 2026), plain = m.evaluate(45, 10, 0, 2026);
  EXPECT_NEAR(wrapped.x_nt, plain.x_nt, 1e-9);
  EXPECT_NEAR(wrapped.y_nt, plain.y_nt, 1e-9);
}

TEST(GeomagModel, ConstructorRejectsInconsistentCoefficients) {
  GaussCoefficients c{1, {0, -30000, 0}, {0, 0, 0}}, short_set{1, {0, 1}, {0, 0}};
  EXPECT_THROW(MagneticModel("m", {}, {}, c, 2010), std::invalid_argument);
  EXPECT_THROW(MagneticModel("m", {2000}, {c, c}, c, 2010), std::invalid_argument);
  EXPECT_THROW(MagneticModel("m", {2000, 2000}, {c, c}, c, 2010), std::invalid_argument);
  EXPECT_THROW(MagneticModel("m", {2000}, {c}, short_set, 2010), std::invalid_argument);
  EXPECT_THROW(MagneticModel("m", {2000}, {c}, c, 1999), std::invalid_argument);
  EXPECT_NO_THROW(MagneticModel("m", {2000, 2005}, {c, c}, c, 2005));
}

// --- decimal_year ---

TEST(GeomagDecimalYear, DayOfYearOverDaysInYear) {
  EXPECT_EQ(decimal_year(2025, 1, 1), 2025.0);
  EXPECT_DOUBLE_EQ(decimal_year(2025, 7, 2), 2025.0 + 182.0 / 365.0);
  EXPECT_DOUBLE_EQ(decimal_year(2024, 12, 31), 2024.0 + 365.0 / 366.0);
  EXPECT_DOUBLE_EQ(decimal_year(2024, 3, 1), 2024.0 + 60.0 / 366.0);
  EXPECT_DOUBLE_EQ(decimal_year(2000, 2, 29), 2000.0 + 59.0 / 366.0);
  EXPECT_DOUBLE_EQ(decimal_year(1900, 3, 1), 1900.0 + 59.0 / 365.0);  // 1900 is not a leap year
}

TEST(GeomagDecimalYear, ImpossibleDatesThrowNamingTheDate) {
  for (const auto& [y, mo, d] : std::vector<std::array<int, 3>>{{2025, 2, 29},
                                                                {1900, 2, 29},
                                                                {2025, 2, 30},
                                                                {2025, 4, 31},
                                                                {2025, 13, 1},
                                                                {2025, 0, 1},
                                                                {2025, 1, 0}}) {
    try {
      decimal_year(y, mo, d);
      ADD_FAILURE() << y << '-' << mo << '-' << d << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::to_string(y) + "-" + std::to_string(mo) + "-" +
                                      std::to_string(d)));
    }
  }
}

}  // namespace
}  // namespace plans::geomag
