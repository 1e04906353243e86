#include "filter/grid.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace plans {
namespace {

using ::testing::HasSubstr;

constexpr float kNodata = -9999.0f;

// 3 rows x 4 cols, 1° by 0.5° cells, NW corner (50N, 10E): centres at lon 10.5 + c, lat 49.75 − 0.5 r.
// value(r, c) = 100 r + c, which is linear in lat/lon, so bilinear interpolation reproduces it.
GridGeometry small_geometry() { return {10.0, 50.0, 1.0, 0.5, 4, 3}; }

std::vector<float> small_values() {
  std::vector<float> v;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) v.push_back(static_cast<float>(100 * r + c));
  return v;
}

Grid small_grid() { return Grid(small_geometry(), small_values(), kNodata); }

double small_linear(double lat, double lon) {
  const double r = (50.0 - lat) / 0.5 - 0.5;
  const double c = (lon - 10.0) - 0.5;
  return 100 * r + c;
}

// Global 2 x 4 grid of 90° cells from (90N, 180W): centres lon −135, −45, 45, 135; lat 45, −45.
Grid global_grid() {
  return Grid({-180.0, 90.0, 90.0, 90.0, 4, 2}, {0, 1, 2, 3, 10, 11, 12, 13});
}

TEST(Grid, ExactValuesAtCellCentres) {
  const Grid g = small_grid();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      const double lat = 49.75 - 0.5 * r, lon = 10.5 + c;
      ASSERT_TRUE(g.sample(lat, lon)) << r << "," << c;
      EXPECT_DOUBLE_EQ(*g.sample(lat, lon), 100 * r + c);
      EXPECT_DOUBLE_EQ(*g.at(r, c), 100 * r + c);
    }
  }
}

TEST(Grid, BilinearBetweenCentres) {
  const Grid g = small_grid();
  EXPECT_DOUBLE_EQ(*g.sample(49.75, 11.0), 0.5);      // between two columns
  EXPECT_DOUBLE_EQ(*g.sample(49.5, 10.5), 50.0);      // between two rows
  EXPECT_DOUBLE_EQ(*g.sample(49.5, 11.0), 50.5);      // middle of four centres
  EXPECT_NEAR(*g.sample(49.3, 12.25), small_linear(49.3, 12.25), 1e-12);
  for (double lat = 48.75; lat <= 49.75; lat += 0.0625)
    for (double lon = 10.5; lon <= 13.5; lon += 0.125)
      EXPECT_NEAR(*g.sample(lat, lon), small_linear(lat, lon), 1e-9) << lat << " " << lon;
}

TEST(Grid, ClampsToTheEdgeRowAndColumnWithinHalfACell) {
  const Grid g = small_grid();
  EXPECT_DOUBLE_EQ(*g.sample(50.0, 10.0), 0.0);    // NW corner
  EXPECT_DOUBLE_EQ(*g.sample(49.9, 10.5), 0.0);    // north of row 0's centre
  EXPECT_DOUBLE_EQ(*g.sample(49.75, 10.1), 0.0);   // west of column 0's centre
  EXPECT_DOUBLE_EQ(*g.sample(49.9, 11.0), 0.5);    // clamped row, interpolated columns
  EXPECT_DOUBLE_EQ(*g.sample(49.5, 13.9), 53.0);   // clamped column, interpolated rows
  EXPECT_DOUBLE_EQ(*g.sample(48.5, 14.0), 203.0);  // SE corner
  EXPECT_DOUBLE_EQ(*g.sample(48.6, 10.7), 200.2);
}

TEST(Grid, OutsideTheExtentIsNullopt) {
  const Grid g = small_grid();
  EXPECT_TRUE(g.covers(50.0, 10.0));
  EXPECT_TRUE(g.covers(48.5, 14.0));
  for (auto [lat, lon] : {std::pair{50.001, 11.0}, {48.499, 11.0}, {49.0, 9.999}, {49.0, 14.001},
                          {-49.0, 11.0}, {49.0, -170.0}}) {
    EXPECT_FALSE(g.covers(lat, lon)) << lat << " " << lon;
    EXPECT_FALSE(g.sample(lat, lon)) << lat << " " << lon;
  }
}

TEST(Grid, NonFiniteQueriesAreNullopt) {
  const Grid g = global_grid();
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(g.sample(nan, 0.0));
  EXPECT_FALSE(g.sample(0.0, nan));
  EXPECT_FALSE(g.sample(0.0, inf));
  EXPECT_FALSE(g.covers(inf, 0.0));
}

TEST(Grid, LongitudeIsTakenModulo360OnANonWrappingGrid) {
  const Grid g = small_grid();
  EXPECT_FALSE(g.wraps_longitude());
  EXPECT_DOUBLE_EQ(*g.sample(49.75, 370.5), 0.0);
  EXPECT_DOUBLE_EQ(*g.sample(49.75, -349.5), 0.0);
  EXPECT_DOUBLE_EQ(*g.sample(49.75, 10.5 + 720.0 + 1.0), 1.0);
}

TEST(Grid, TileAcrossTheAntimeridian) {
  // Two 1° columns centred at 179.5E and 180.5E (= 179.5W).
  const Grid g({179.0, 1.0, 1.0, 1.0, 2, 1}, {7, 9});
  EXPECT_FALSE(g.wraps_longitude());
  EXPECT_DOUBLE_EQ(*g.sample(0.5, 179.5), 7.0);
  EXPECT_DOUBLE_EQ(*g.sample(0.5, -179.5), 9.0);
  EXPECT_DOUBLE_EQ(*g.sample(0.5, 180.0), 8.0);
  EXPECT_DOUBLE_EQ(*g.sample(0.5, -180.0), 8.0);
  EXPECT_FALSE(g.sample(0.5, -178.9));
  EXPECT_FALSE(g.sample(0.5, 178.9));
}

TEST(Grid, WrapsAcrossTheAntimeridian) {
  const Grid g = global_grid();
  ASSERT_TRUE(g.wraps_longitude());
  // Between the last column (135E) and the first (135W = 225E), at 45N.
  const double f_east = (179.9 - 135.0) / 90.0;
  EXPECT_NEAR(*g.sample(45.0, 179.9), 3.0 * (1 - f_east) + 0.0 * f_east, 1e-12);
  const double f_west = (180.1 - 135.0) / 90.0;
  EXPECT_NEAR(*g.sample(45.0, -179.9), 3.0 * (1 - f_west), 1e-12);
  EXPECT_DOUBLE_EQ(*g.sample(45.0, 180.0), 1.5);
  EXPECT_DOUBLE_EQ(*g.sample(45.0, -180.0), 1.5);
  EXPECT_NEAR(*g.sample(-45.0, -150.0), 13.0 * (1.0 / 6.0) + 10.0 * (5.0 / 6.0), 1e-12);
}

TEST(Grid, WrappingLongitudeGivenOutsideMinus180To180) {
  const Grid g = global_grid();
  EXPECT_DOUBLE_EQ(*g.sample(45.0, 190.0), *g.sample(45.0, -170.0));
  EXPECT_DOUBLE_EQ(*g.sample(45.0, -190.0), *g.sample(45.0, 170.0));
  EXPECT_DOUBLE_EQ(*g.sample(45.0, 540.0), 1.5);
  EXPECT_DOUBLE_EQ(*g.sample(45.0, -135.0 + 3600.0), 0.0);
  EXPECT_DOUBLE_EQ(*g.sample(45.0, 225.0), 0.0);
  EXPECT_TRUE(g.covers(0.0, 1e6));
}

TEST(Grid, WrapToleratesRoundingAndRejectsShortSpans) {
  EXPECT_TRUE(Grid({0.0, 90.0, 360.0 / 7.0, 180.0, 7, 1}, std::vector<float>(7, 0)).wraps_longitude());
  EXPECT_TRUE(Grid({-180.125, 90.125, 0.25, 0.25, 1440, 1}, std::vector<float>(1440, 0))
                  .wraps_longitude());
  EXPECT_FALSE(Grid({-180.0, 90.0, 1.0, 1.0, 359, 1}, std::vector<float>(359, 0)).wraps_longitude());
}

TEST(Grid, SpanBeyond360WithADuplicateSeamColumnNeedsNoWrap) {
  // Node-registered 0..360 with the 360 column repeated, as some files ship it: centres 0, 90, ...,
  // 360, extent −45..405.
  const Grid g({-45.0, 90.0, 90.0, 180.0, 5, 1}, {0, 1, 2, 3, 0});
  EXPECT_FALSE(g.wraps_longitude());
  EXPECT_DOUBLE_EQ(*g.sample(0.0, 315.0), 1.5);
  EXPECT_DOUBLE_EQ(*g.sample(0.0, -45.0), 1.5);
  EXPECT_DOUBLE_EQ(*g.sample(0.0, 45.0), 0.5);
  for (double lon = -720.0; lon <= 720.0; lon += 7.5) EXPECT_TRUE(g.sample(0.0, lon)) << lon;
}

TEST(Grid, PolesOnAGlobalGridClampToTheEdgeRow) {
  const Grid g = global_grid();
  EXPECT_DOUBLE_EQ(*g.sample(90.0, -135.0), 0.0);
  EXPECT_DOUBLE_EQ(*g.sample(90.0, 0.0), 1.5);
  EXPECT_DOUBLE_EQ(*g.sample(89.0, 135.0), 3.0);
  EXPECT_DOUBLE_EQ(*g.sample(-90.0, 45.0), 12.0);
  EXPECT_DOUBLE_EQ(*g.sample(-90.0, 180.0), 11.5);
  EXPECT_FALSE(g.sample(90.0001, 0.0));
  EXPECT_FALSE(g.sample(-90.0001, 0.0));
}

TEST(Grid, NodataSampleIsMissing) {
  std::vector<float> v = small_values();
  v[1 * 4 + 1] = kNodata;  // cell (1, 1), centre (49.25N, 11.5E)
  const Grid g(small_geometry(), v, kNodata);
  EXPECT_FALSE(g.at(1, 1));
  EXPECT_TRUE(g.at(1, 2));
  EXPECT_FALSE(g.sample(49.25, 11.5));
  EXPECT_FALSE(g.sample(49.5, 11.0));   // the hole is one of the four centres used
  EXPECT_FALSE(g.sample(49.25, 11.1));  // interpolating towards the hole
  EXPECT_FALSE(g.sample(49.3, 11.5));
  // Samples of zero weight are not used: at a neighbour's centre, or on the line through it.
  EXPECT_DOUBLE_EQ(*g.sample(49.25, 10.5), 100.0);
  EXPECT_DOUBLE_EQ(*g.sample(49.5, 10.5), 50.0);
  EXPECT_DOUBLE_EQ(*g.sample(49.5, 12.5), 52.0);
  // Far from the hole nothing changes.
  EXPECT_DOUBLE_EQ(*g.sample(48.75, 13.0), 202.5);
}

TEST(Grid, NanAndInfiniteSamplesAreMissingWithoutANodataValue) {
  std::vector<float> v = small_values();
  v[0] = std::numeric_limits<float>::quiet_NaN();
  v[3] = std::numeric_limits<float>::infinity();
  const Grid g(small_geometry(), v);
  EXPECT_FALSE(g.at(0, 0));
  EXPECT_FALSE(g.at(0, 3));
  EXPECT_FALSE(g.sample(49.75, 10.5));
  EXPECT_FALSE(g.sample(49.6, 10.9));
  EXPECT_FALSE(g.sample(49.75, 13.9));
  EXPECT_DOUBLE_EQ(*g.sample(49.75, 11.5), 1.0);
  // Without a nodata value −9999 is an ordinary sample.
  std::vector<float> w = small_values();
  w[5] = kNodata;
  EXPECT_DOUBLE_EQ(*Grid(small_geometry(), w).at(1, 1), kNodata);
}

TEST(Grid, NanNodataValueIsHarmless) {
  std::vector<float> v = small_values();
  v[2] = std::numeric_limits<float>::quiet_NaN();
  const Grid g(small_geometry(), v, std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(g.at(0, 2));
  EXPECT_DOUBLE_EQ(*g.at(0, 1), 1.0);
}

TEST(Grid, AtOutsideTheGridThrows) {
  const Grid g = small_grid();
  EXPECT_THROW((void)g.at(3, 0), std::out_of_range);
  EXPECT_THROW((void)g.at(0, 4), std::out_of_range);
}

TEST(Grid, GeometryHelpers) {
  const Grid g = small_grid();
  EXPECT_DOUBLE_EQ(g.geometry().east_lon_deg(), 14.0);
  EXPECT_DOUBLE_EQ(g.geometry().south_lat_deg(), 48.5);
  EXPECT_DOUBLE_EQ(g.cell_area_deg2(), 0.5);
}

void expect_invalid(GridGeometry geom, std::size_t n, const char* what) {
  try {
    Grid g(geom, std::vector<float>(n, 0.0f));
    ADD_FAILURE() << "no exception for " << what;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(what));
  }
}

TEST(Grid, ConstructorRejectsBadArguments) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  expect_invalid({0, 10, 1, 1, 4, 3}, 11, "needs that many values, got 11");
  expect_invalid({0, 10, 1, 1, 4, 3}, 13, "got 13");
  expect_invalid({0, 10, 1, 1, 0, 3}, 0, "at least one row and one column");
  expect_invalid({0, 10, 1, 1, 4, 0}, 0, "at least one row and one column");
  expect_invalid({0, 10, 0, 1, 4, 3}, 12, "longitude step");
  expect_invalid({0, 10, -1, 1, 4, 3}, 12, "longitude step");
  expect_invalid({0, 10, inf, 1, 4, 3}, 12, "longitude step");
  expect_invalid({0, 10, 1, 0, 4, 3}, 12, "latitude step");
  expect_invalid({0, 10, 1, -0.5, 4, 3}, 12, "latitude step");
  expect_invalid({0, 10, 1, nan, 4, 3}, 12, "latitude step");
  expect_invalid({nan, 10, 1, 1, 4, 3}, 12, "origin");
  expect_invalid({0, inf, 1, 1, 4, 3}, 12, "origin");
  // rows·cols overflowing size_t must not pass the size check by wrapping around.
  const std::size_t big = std::size_t{1} << (sizeof(std::size_t) * 4);
  expect_invalid({0, 10, 1e-9, 1e-9, big, big}, 0, "needs that many values");
}

}  // namespace
}  // namespace plans
