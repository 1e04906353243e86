// Orbit reconstruction and pass geometry (filter/transit_pass.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "filter/transit.hpp"
#include "tests/filter/transit_test_models.hpp"

namespace plans::transit {
namespace {

using namespace test;

// ---------------------------------------------------------------------------------------------
// Orbit and pass geometry

TEST(TransitOrbit, PeriodIsAbout107MinutesAndTheOrbitCloses) {
  const TransitModel m;
  EXPECT_NEAR(m.period_s() / 60.0, 107.0, 1.0);
  EXPECT_NEAR(m.period_s(), 6394.3, 0.5);  // 2π·√(7 446 km³/μ)
  // In the inertial frame the satellite is back where it started after one period.
  const auto g = reconstruct_pass(pass_at(65, 45), no_rotation());
  EXPECT_LT((g.satellite_m(m.period_s()) - g.satellite_m(0.0)).norm(), 1e-3);
  EXPECT_GT((g.satellite_m(m.period_s() / 2) - g.satellite_m(0.0)).norm(), 14.0e6);
}

TEST(TransitOrbit, AltitudeAndSpeedAreConstant) {
  for (const bool rot : {false, true}) {
    TransitModel m;
    m.earth_rotation = rot;
    const auto g = reconstruct_pass(pass_at(65, 30), m);
    ASSERT_TRUE(g.usable());
    const double v_kepler = std::sqrt(m.mu_m3ps2 / m.orbit_radius_m());
    for (double t = -900; t <= 900; t += 37.5) {
      EXPECT_NEAR(g.satellite_m(t).norm() - 6371.0e3, 1075.0e3, 1e-6) << t;
      // In the rotating frame the speed gains the frame's ω × r; without rotation it is Kepler's.
      const Eigen::Vector3d v_inertial =
          g.satellite_velocity_mps(t) +
          (rot ? m.earth_rate_radps : 0.0) * Eigen::Vector3d::UnitZ().cross(g.satellite_m(t));
      EXPECT_NEAR(v_inertial.norm(), v_kepler, 1e-6) << t;
      // The velocity is the derivative of the position.
      const Eigen::Vector3d fd = (g.satellite_m(t + 1e-3) - g.satellite_m(t - 1e-3)) / 2e-3;
      EXPECT_LT((fd - g.satellite_velocity_mps(t)).norm(), 1e-4) << t;
    }
  }
}

TEST(TransitOrbit, ClosestApproachAtTimeZeroWithRequestedElevationDirectionAndSide) {
  for (const double lat : {-40.0, 0.0, 30.0, 65.0, 75.0}) {
    for (const double alpha : {30.0, 45.0, 60.0, 85.0}) {
      for (const double incl : {90.0, 82.0, 99.0}) {
        int exist = 0;
        for (const auto dir : {Direction::northbound, Direction::southbound}) {
          for (const auto side : {Side::east, Side::west}) {
            TransitModel m;
            m.inclination_rad = incl * deg;
            const auto g = reconstruct_pass(pass_at(lat, alpha, dir, side), m);
            SCOPED_TRACE(testing::Message()
                         << "lat " << lat << " alpha " << alpha << " dir " << static_cast<int>(dir)
                         << " side " << static_cast<int>(side) << " incl " << incl);
            // A polar orbit offers all four passes; an inclined one near its turning latitude
            // only two (at 75°N, α = 30°, i = 99°: northbound-west and southbound-east, checked by
            // brute force over the node and phase).
            if (incl != 90.0 && g.status() == PassStatus::no_such_pass) continue;
            ASSERT_NE(g.status(), PassStatus::no_such_pass);
            ++exist;
            EXPECT_NEAR(g.elevation_rad(0.0), alpha * deg, 1e-9);
            // The maximum over the pass.
            for (double t = g.window_begin_s(); t <= g.window_end_s(); t += 5.0) {
              if (std::abs(t) > 1e-9) {
                EXPECT_LT(g.elevation_rad(t), alpha * deg) << t;
              }
            }
            EXPECT_LT(g.elevation_rad(1.0), alpha * deg);
            EXPECT_LT(g.elevation_rad(-1.0), alpha * deg);
            // Minimum range within 2 s of the maximum elevation (header's claim; they differ
            // because the geodetic vertical is not the geocentric one: 1.1 s at worst here).
            double t_min = -5.0;
            for (double t = -5.0; t <= 5.0; t += 0.01) {
              if (range_m(g, t) < range_m(g, t_min)) t_min = t;
            }
            EXPECT_LT(std::abs(t_min), 2.0);
            // Direction of travel: the latitude (ECEF z) rising or falling.
            EXPECT_EQ(g.satellite_velocity_mps(0.0).z() > 0, dir == Direction::northbound);
            // Side: the satellite's line of sight has an east component of the requested sign.
            const double lon = -100.0 * deg;
            const Eigen::Vector3d east{-std::sin(lon), std::cos(lon), 0.0};
            EXPECT_EQ(east.dot(g.satellite_m(0.0) - g.fix_m()) > 0, side == Side::east);
            EXPECT_EQ(std::sin(g.psi_rad()) > 0, side == Side::east);
          }
        }
        EXPECT_GE(exist, incl == 90.0 ? 4 : 2) << lat << " " << alpha << " " << incl;
      }
    }
  }
}

TEST(TransitOrbit, WindowIsTheElevationMaskOrEightMinutes) {
  const auto low = reconstruct_pass(pass_at(65, 15));
  EXPECT_NEAR(low.elevation_rad(low.window_end_s()), 5.0 * deg, 1e-9);
  EXPECT_NEAR(low.elevation_rad(low.window_begin_s()), 5.0 * deg, 1e-9);
  EXPECT_LT(low.window_end_s(), 480.0);
  ASSERT_EQ(low.boundaries_s().size(), 5u);  // −240 … 240 s: four 2-minute counts
  EXPECT_DOUBLE_EQ(low.boundaries_s().front(), -240.0);

  // A pass higher than 5° at ±8 min (the 5° mask is reached at ~±7.9 min for α = 89°,
  // so look at a lower mask).
  TransitModel m;
  m.elevation_mask_rad = 1.0 * deg;
  const auto high = reconstruct_pass(pass_at(65, 70), m);
  EXPECT_DOUBLE_EQ(high.window_end_s(), 480.0);
  EXPECT_DOUBLE_EQ(high.window_begin_s(), -480.0);
  EXPECT_EQ(high.boundaries_s().size(), 9u);  // −480 … 480 s: 8 counts

  m.interval_phase_s = 30.0;
  const auto shifted = reconstruct_pass(pass_at(65, 70), m);
  EXPECT_DOUBLE_EQ(shifted.boundaries_s().front(), -450.0);
  EXPECT_EQ(shifted.boundaries_s().size(), 8u);
}

TEST(TransitOrbit, ImpossibleAndUnsuitablePassesAreReported) {
  // At 75°N a polar orbit passes within 15° of arc (the pole): the lowest possible α is ~23.4°.
  EXPECT_EQ(reconstruct_pass(pass_at(75, 15)).status(), PassStatus::no_such_pass);
  EXPECT_EQ(reconstruct_pass(pass_at(75, 22)).status(), PassStatus::no_such_pass);
  EXPECT_EQ(reconstruct_pass(pass_at(75, 25)).status(), PassStatus::usable);
  EXPECT_EQ(reconstruct_pass(pass_at(65, 8)).status(), PassStatus::too_low);
  EXPECT_EQ(reconstruct_pass(pass_at(65, 80)).status(), PassStatus::too_high);
  TransitModel m;
  m.interval_s = 300.0;
  EXPECT_EQ(reconstruct_pass(pass_at(65, 15), m).status(), PassStatus::too_few_intervals);
  m = flat(30.0);  // i = 30° never reaches 65°N
  EXPECT_EQ(reconstruct_pass(pass_at(65, 45), m).status(), PassStatus::no_such_pass);

  const auto s = sensitivity(pass_at(75, 15));
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.pass_status, PassStatus::no_such_pass);
  EXPECT_TRUE(std::isnan(s.east_per_height));
  EXPECT_TRUE(std::isnan(s.east_per_vn_s));
  EXPECT_EQ(sensitivity(pass_at(65, 80)).pass_status, PassStatus::too_high);
  EXPECT_EQ(name(PassStatus::too_high), "too_high");
}

TEST(TransitOrbit, BadInputsThrowNamingTheValue) {
  auto message = [](const TransitPass& p, const TransitModel& m = {}) -> std::string {
    try {
      (void)reconstruct_pass(p, m);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  for (const double a : {0.0, -5.0, 90.0, 95.0, nan}) {
    const std::string what = message(pass_at(65, a));
    EXPECT_NE(what.find("max_elevation_rad"), std::string::npos) << a << ": " << what;
  }
  EXPECT_NE(message(pass_at(nan, 45)).find("fix.lat_rad"), std::string::npos);
  EXPECT_NE(message(pass_at(90, 45)).find("fix.lat_rad"), std::string::npos);
  EXPECT_NE(message(pass_at(65, 45, Direction::northbound, Side::east, nan)).find("fix.lon_rad"),
            std::string::npos);
  EXPECT_NE(message(pass_at(65, 45, Direction::northbound, Side::east, 0, nan)).find("height_m"),
            std::string::npos);
  TransitModel m;
  m.interval_s = 0.0;
  EXPECT_NE(message(pass_at(65, 45), m).find("interval_s"), std::string::npos);
  m = TransitModel{};
  m.inclination_rad = pi;
  EXPECT_NE(message(pass_at(65, 45), m).find("inclination_rad"), std::string::npos);
  EXPECT_THROW((void)report_eq19(nan, 0.0), std::invalid_argument);
  EXPECT_THROW((void)sensitivity(pass_at(65, 45), {}, TrueMotion{nan, 0, 0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace plans::transit
