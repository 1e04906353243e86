#include "filter/geoid.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace plans {
namespace {

using ::testing::HasSubstr;

// Node-registered 90° grid as GDAL presents one: nodes at lat 90, 0, −90 and lon −180, −90, 0, 90,
// extent half a cell beyond, N = 10·row + col.
Grid node_grid() {
  std::vector<float> v;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) v.push_back(static_cast<float>(10 * r + c));
  return Grid({-225.0, 135.0, 90.0, 90.0, 4, 3}, v);
}

TEST(Geoid, UndulationAtNodesAndBetween) {
  const Geoid g(node_grid());
  EXPECT_DOUBLE_EQ(g.undulation_m(0.0, -180.0), 10.0);
  EXPECT_DOUBLE_EQ(g.undulation_m(0.0, 90.0), 13.0);
  EXPECT_DOUBLE_EQ(g.undulation_m(0.0, 135.0), 11.5);  // between the last and first node, wrapping
  EXPECT_DOUBLE_EQ(g.undulation_m(45.0, -135.0), 5.5);
  EXPECT_DOUBLE_EQ(g.undulation_m(90.0, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(g.undulation_m(-90.0, -90.0), 21.0);
  EXPECT_DOUBLE_EQ(g.undulation_m(0.0, 270.0), 11.0);
}

TEST(Geoid, EllipsoidalAndMslHeightsRoundTrip) {
  const Geoid g(node_grid());
  for (double lat : {-90.0, -33.3, 0.0, 45.0, 74.7, 90.0}) {
    for (double lon : {-180.0, -95.0, 0.0, 179.9, 400.0}) {
      const double n = g.undulation_m(lat, lon);
      EXPECT_DOUBLE_EQ(g.to_ellipsoidal_m(lat, lon, 250.0), 250.0 + n);
      EXPECT_DOUBLE_EQ(g.to_msl_m(lat, lon, 250.0 + n), 250.0);
      EXPECT_NEAR(g.to_msl_m(lat, lon, g.to_ellipsoidal_m(lat, lon, -12.5)), -12.5, 1e-12);
    }
  }
}

TEST(Geoid, PixelRegisteredGlobalGridIsAccepted) {
  const Geoid g(Grid({-180.0, 90.0, 180.0, 90.0, 2, 2}, {1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(g.undulation_m(90.0, -90.0), 1.0);
  EXPECT_DOUBLE_EQ(g.undulation_m(-90.0, 90.0), 4.0);
}

void expect_rejected(Grid grid, const char* what) {
  try {
    Geoid g(std::move(grid));
    ADD_FAILURE() << "accepted a grid that is " << what;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(what));
  }
}

TEST(Geoid, RejectsGridsThatAreNotGlobalOrHaveHoles) {
  expect_rejected(Grid({-180.0, 90.0, 90.0, 90.0, 3, 2}, std::vector<float>(6, 0)), "longitudes");
  expect_rejected(Grid({-180.0, 89.0, 90.0, 89.0, 4, 2}, std::vector<float>(8, 0)), "poles");
  expect_rejected(Grid({-180.0, 90.0, 90.0, 89.0, 4, 2}, std::vector<float>(8, 0)), "poles");
  std::vector<float> v(8, 0);
  v[6] = std::numeric_limits<float>::quiet_NaN();
  expect_rejected(Grid({-180.0, 90.0, 90.0, 90.0, 4, 2}, v), "missing sample at row 1, col 2");
}

TEST(Geoid, InvalidPointThrowsDomainErrorNamingIt) {
  const Geoid g(node_grid());
  for (auto [lat, lon] : {std::pair{90.01, 0.0}, {-91.0, 0.0}, {0.0, std::nan("")},
                          {std::nan(""), 0.0}}) {
    try {
      (void)g.undulation_m(lat, lon);
      ADD_FAILURE() << lat << " " << lon;
    } catch (const std::domain_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("lat "));
    }
  }
  try {
    (void)g.undulation_m(95.5, 12.0);
    ADD_FAILURE() << "no exception at lat 95.5";
  } catch (const std::domain_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("(lat 95.500000, lon 12.000000)"));
  }
}

}  // namespace
}  // namespace plans
