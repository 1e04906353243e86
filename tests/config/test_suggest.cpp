// "Did you mean" (daemon/config/suggest.cpp).
#include <gtest/gtest.h>

#include <array>
#include <string_view>

#include "daemon/config/suggest.hpp"

namespace plans::config::detail {
namespace {

TEST(EditDistance, CountsEditsAndTranspositions) {
  EXPECT_EQ(edit_distance("", ""), 0U);
  EXPECT_EQ(edit_distance("abc", ""), 3U);
  EXPECT_EQ(edit_distance("gnss_postion", "gnss_position"), 1U);  // deletion
  EXPECT_EQ(edit_distance("baud", "buad"), 1U);                   // transposition
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3U);
  EXPECT_EQ(edit_distance("Lat_Deg", "lat_deg"), 0U);  // case is ignored
}

TEST(Closest, SuggestsOnlyPlausibleTypos) {
  constexpr std::array<std::string_view, 4> known{"gnss_position", "gnss_velocity", "transit",
                                                  "drift"};
  EXPECT_EQ(closest("gnss_postion", known), "gnss_position");
  EXPECT_EQ(closest("gnss_velocty", known), "gnss_velocity");
  EXPECT_EQ(closest("trasnit", known), "transit");
  EXPECT_EQ(closest("drift", known), "drift");
  EXPECT_FALSE(closest("altitude", known).has_value());
  EXPECT_FALSE(closest("x", known).has_value());
  EXPECT_FALSE(closest("anything", std::span<const std::string_view>{}).has_value());
}

TEST(Closest, TiesGoToTheEarlierCandidate) {
  constexpr std::array<std::string_view, 2> known{"gyro", "baro"};
  EXPECT_EQ(closest("xaro", known), "baro");
  EXPECT_EQ(closest("garo", known), "gyro");  // one from each: the first wins
}

}  // namespace
}  // namespace plans::config::detail
