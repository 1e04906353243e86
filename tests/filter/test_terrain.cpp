#include "filter/terrain.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace plans::terrain {
namespace {

using ::testing::HasSubstr;

constexpr float kNodata = -32768.0f;

// Coarse: 10° cells over lat 50..70, lon 0..30, all 1000 m.
Grid coarse_grid() { return Grid({0.0, 70.0, 10.0, 10.0, 3, 2}, std::vector<float>(6, 1000.0f), kNodata); }

// Fine: 0.5° cells over lat 60..61, lon 10..11, all 500 m except a hole in the NW cell
// (centre 60.75N, 10.25E).
Grid fine_grid() {
  std::vector<float> v(4, 500.0f);
  v[0] = kNodata;
  return Grid({10.0, 61.0, 0.5, 0.5, 2, 2}, v, kNodata);
}

ElevationMap two_tiles() { return ElevationMap({{"coarse", coarse_grid()}, {"fine", fine_grid()}}); }

TEST(ElevationMap, TilesAreSortedFinestFirst) {
  const ElevationMap map = two_tiles();
  ASSERT_EQ(map.tiles().size(), 2u);
  EXPECT_EQ(map.tiles()[0].name, "fine");
  EXPECT_EQ(map.tiles()[1].name, "coarse");
  EXPECT_FALSE(map.empty());
}

TEST(ElevationMap, FinerTileWinsWhereBothCover) {
  const ElevationMap map = two_tiles();
  const auto h = map.height(60.25, 10.75);
  ASSERT_TRUE(h);
  EXPECT_DOUBLE_EQ(h->height_msl_m, 500.0);
  EXPECT_EQ(map.tile_name(*h), "fine");
  // Whatever order the caller gives.
  const ElevationMap reversed({{"fine", fine_grid()}, {"coarse", coarse_grid()}});
  EXPECT_EQ(reversed.tile_name(*reversed.height(60.25, 10.75)), "fine");
}

TEST(ElevationMap, PointOnlyInTheCoarseTileFallsBackToIt) {
  const ElevationMap map = two_tiles();
  const auto h = map.height(55.0, 25.0);
  ASSERT_TRUE(h);
  EXPECT_DOUBLE_EQ(h->height_msl_m, 1000.0);
  EXPECT_EQ(map.tile_name(*h), "coarse");
}

TEST(ElevationMap, HoleInTheFineTileFallsBackToTheCoarse) {
  const ElevationMap map = two_tiles();
  const auto h = map.height(60.75, 10.25);
  ASSERT_TRUE(h);
  EXPECT_DOUBLE_EQ(h->height_msl_m, 1000.0);
  EXPECT_EQ(map.tile_name(*h), "coarse");
  // Interpolating towards the hole also counts as missing in the fine tile.
  EXPECT_EQ(map.tile_name(*map.height(60.5, 10.5)), "coarse");
}

TEST(ElevationMap, OutsideEveryTileIsNullopt) {
  const ElevationMap map = two_tiles();
  EXPECT_FALSE(map.height(45.0, 10.0));
  EXPECT_FALSE(map.height(60.0, -10.0));
  EXPECT_FALSE(map.height(std::numeric_limits<double>::quiet_NaN(), 10.0));
}

TEST(ElevationMap, EveryCoveringTileMissingIsNullopt) {
  std::vector<float> v(6, 1000.0f);
  v[0] = kNodata;  // cell lat 60..70, lon 0..10
  const ElevationMap map({{"coarse", Grid({0.0, 70.0, 10.0, 10.0, 3, 2}, v, kNodata)}});
  EXPECT_FALSE(map.height(65.0, 5.0));
  EXPECT_TRUE(map.height(55.0, 25.0));
}

TEST(ElevationMap, EmptyMapAnswersNothing) {
  const ElevationMap map({});
  EXPECT_TRUE(map.empty());
  EXPECT_FALSE(map.height(60.0, 10.0));
}

TEST(ElevationMap, EquallyFineTilesKeepTheGivenOrder) {
  const Grid a({0.0, 70.0, 10.0, 10.0, 3, 2}, std::vector<float>(6, 1.0f));
  const Grid b({0.0, 70.0, 10.0, 10.0, 3, 2}, std::vector<float>(6, 2.0f));
  const ElevationMap ab({{"a", a}, {"b", b}}), ba({{"b", b}, {"a", a}});
  EXPECT_EQ(ab.tile_name(*ab.height(60.0, 15.0)), "a");
  EXPECT_EQ(ba.tile_name(*ba.height(60.0, 15.0)), "b");
}

TEST(ElevationMap, SigmaIsThirtyMetresPlusTenPercent) {
  auto flat = [](float h) {
    return ElevationMap({{"flat", Grid({0.0, 10.0, 10.0, 10.0, 1, 1}, {h})}});
  };
  EXPECT_NEAR(flat(1000.0f).height(5.0, 5.0)->sigma_m, 130.0, 1e-9);
  EXPECT_NEAR(flat(-133.0f).height(5.0, 5.0)->sigma_m, 43.3, 1e-9);
  EXPECT_NEAR(flat(0.0f).height(5.0, 5.0)->sigma_m, 30.0, 1e-12);
  EXPECT_DOUBLE_EQ(flat(-133.0f).height(5.0, 5.0)->height_msl_m, -133.0);
}

TEST(ElevationMap, CustomErrorModel) {
  const ElevationMap map({{"flat", Grid({0.0, 10.0, 10.0, 10.0, 1, 1}, {2000.0f})}}, {5.0, 0.02});
  EXPECT_NEAR(map.height(5.0, 5.0)->sigma_m, 45.0, 1e-9);
  EXPECT_DOUBLE_EQ(map.error_model().base_m, 5.0);
  EXPECT_NEAR(ElevationMap({{"flat", Grid({0.0, 10.0, 10.0, 10.0, 1, 1}, {2000.0f})}}, {5.0, 0.0})
                  .height(5.0, 5.0)
                  ->sigma_m,
              5.0, 1e-12);
}

TEST(ElevationMap, RejectsABadErrorModel) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (const ErrorModel m : {ErrorModel{-1.0, 0.1}, ErrorModel{0.0, 0.1}, ErrorModel{nan, 0.1},
                             ErrorModel{30.0, -0.1}, ErrorModel{30.0, nan},
                             ErrorModel{30.0, std::numeric_limits<double>::infinity()}}) {
    try {
      ElevationMap map({}, m);
      ADD_FAILURE() << "accepted base " << m.base_m << " fraction " << m.fraction;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::isfinite(m.base_m) && m.base_m > 0 ? "fraction" : "base_m"));
    }
  }
}

}  // namespace
}  // namespace plans::terrain
