#include "filter/atmosphere.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace plans::atmosphere {
namespace {

// ICAO standard atmosphere (ICAO Doc 7488 / ISO 2533), geopotential height → pressure.
struct IcaoRow {
  double height_m;
  double pressure_pa;
};
constexpr IcaoRow kIcao[] = {
    {-2000.0, 127774.0}, {-1000.0, 113929.0}, {0.0, 101325.0},   {1000.0, 89874.6},
    {2000.0, 79495.2},   {3000.0, 70108.5},   {5000.0, 54019.9}, {8000.0, 35599.8},
    {10000.0, 26436.3},  {11000.0, 22632.1},
};

TEST(StandardAtmosphere, IcaoTableBothDirections) {
  const auto atm = StandardAtmosphere::icao();
  for (const auto& row : kIcao) {
    EXPECT_NEAR(atm.pressure_pa(row.height_m), row.pressure_pa, 1.0) << row.height_m;
    // The table's rounding puts its end rows a few centimetres outside the range: invert the inner ones.
    if (row.height_m > min_height_m && row.height_m < max_height_m) {
      EXPECT_NEAR(atm.height_m(row.pressure_pa), row.height_m, 0.1) << row.pressure_pa;
    }
  }
  EXPECT_NEAR(atm.pressure_pa(1000.0), 89874.6, 0.1);
  EXPECT_NEAR(atm.pressure_pa(5000.0), 54019.9, 0.1);
  EXPECT_DOUBLE_EQ(atm.pressure_pa(0.0), 101325.0);
  EXPECT_DOUBLE_EQ(atm.height_m(101325.0), 0.0);
}

TEST(StandardAtmosphere, ReportConstantsAreTheReportsAAndB) {
  const auto r = StandardAtmosphere::report_1986();
  EXPECT_DOUBLE_EQ(r.a_per_m, -2.2569e-5);
  EXPECT_DOUBLE_EQ(r.b, 5.2386);
  const auto i = StandardAtmosphere::icao();
  EXPECT_NEAR(i.a_per_m, -2.25577e-5, 1e-10);
  EXPECT_NEAR(i.b, 5.25588, 1e-5);
}

// The report's rounded constants stay within a few metres of ICAO over the range the report uses.
TEST(StandardAtmosphere, ReportConstantsDeviateFromIcaoByMetres) {
  const auto r = StandardAtmosphere::report_1986();
  const auto i = StandardAtmosphere::icao();
  EXPECT_NEAR(r.height_m(89874.6), 1000.0, 3.0);
  EXPECT_NEAR(r.height_m(54019.9), 5000.0, 14.0);
  EXPECT_GT(std::abs(r.height_m(54019.9) - 5000.0), 1.0);  // but they do differ
  for (double h = -1750; h <= 10750; h += 250) {
    EXPECT_NEAR(r.height_m(i.pressure_pa(h)), h, 26.0) << h;
  }
}

TEST(StandardAtmosphere, RoundTripAcrossTheRange) {
  for (const auto atm : {StandardAtmosphere::icao(), StandardAtmosphere::report_1986()}) {
    for (double h = -2000; h <= 11000; h += 37.5) {
      EXPECT_NEAR(atm.height_m(atm.pressure_pa(h)), h, 1e-6) << h;
    }
  }
}

// A pressure 10 Pa higher is about 0.83 m lower at sea level (dh/dp = −1/(ρg)).
TEST(StandardAtmosphere, SeaLevelSensitivity) {
  const auto atm = StandardAtmosphere::icao();
  EXPECT_NEAR(atm.height_m(101335.0), -0.832, 0.002);
}

TEST(StandardAtmosphere, HighPressureDayGivesANegativeHeightNotAnError) {
  EXPECT_NEAR(StandardAtmosphere::icao().height_m(104000.0), -221.0, 1.0);
}

TEST(StandardAtmosphere, OutsideTheTroposphereIsAClearError) {
  const auto atm = StandardAtmosphere::icao();
  EXPECT_THROW(atm.pressure_pa(11000.1), OutOfRange);
  EXPECT_THROW(atm.pressure_pa(-2000.1), OutOfRange);
  EXPECT_THROW(atm.pressure_pa(std::nan("")), OutOfRange);
  EXPECT_THROW(atm.height_m(20000.0), OutOfRange);   // 11.8 km
  EXPECT_THROW(atm.height_m(130000.0), OutOfRange);  // −2.1 km
  EXPECT_THROW(atm.height_m(0.0), OutOfRange);
  EXPECT_THROW(atm.height_m(-5.0), OutOfRange);
  EXPECT_THROW(atm.height_m(std::numeric_limits<double>::infinity()), OutOfRange);
  try {
    atm.height_m(20000.0);
    FAIL();
  } catch (const OutOfRange& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("20000 Pa"), std::string::npos) << msg;
    EXPECT_NE(msg.find("-2000 to 11000 m"), std::string::npos) << msg;
    EXPECT_NE(msg.find("22632 to 127774 Pa"), std::string::npos) << msg;
  }
  EXPECT_NEAR(atm.min_pressure_pa(), 22632.1, 0.1);
  EXPECT_NEAR(atm.max_pressure_pa(), 127774.0, 1.0);
}

}  // namespace
}  // namespace plans::atmosphere
