#include "sim/transit_sky.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace plans::sim {
namespace {

using geodesy::deg;

TEST(Constellation, SatellitesFlyCircularPolarOrbitsOfTheReportsPeriod) {
  Gaussian rng(3);
  const transit::TransitModel model;
  const auto c = Constellation::random(6, model, rng);
  EXPECT_EQ(c.size(), 6);
  EXPECT_NEAR(model.period_s() / 60.0, 106.6, 0.2);  // ≈ 107 min at 1 075 km
  for (int k = 0; k < c.size(); ++k) {
    for (double t : {0.0, 1000.0, 5000.0}) {
      EXPECT_NEAR(c.ecef_m(k, t).norm(), model.orbit_radius_m(), 1e-6);
    }
    // Polar: without earth rotation the orbit returns to the same point after one period.
    transit::TransitModel still = model;
    still.earth_rotation = false;
    Gaussian again(3);
    const auto s = Constellation::random(6, still, again);
    EXPECT_LT((s.ecef_m(k, model.period_s()) - s.ecef_m(k, 0)).norm(), 1e-3);
    // And it passes over the pole: |z| reaches the orbit radius.
    double zmax = 0;
    for (double t = 0; t < model.period_s(); t += 10) zmax = std::max(zmax, std::abs(s.ecef_m(k, t).z()));
    EXPECT_GT(zmax, 0.9999 * model.orbit_radius_m());
  }
}

TEST(Constellation, NeedsASatellite) {
  Gaussian rng(1);
  EXPECT_THROW(Constellation::random(0, {}, rng), std::invalid_argument);
}

TEST(PassDetector, FindsEveryMaximumAndItsElevationDirectionAndSide) {
  Gaussian rng(11);
  const transit::TransitModel model;
  const auto c = Constellation::random(6, model, rng);
  const geodesy::Position rx{65 * deg, -100 * deg, 0};
  PassDetector d(c);
  int passes = 0;
  for (double t = d.step_s(); t <= 24 * 3600.0; t += d.step_s()) {
    for (const auto& p : d.update(t, rx)) {
      ++passes;
      // The maximum by dense search around the reported closest approach.
      double best = -1, best_t = 0;
      for (double u = p.tca_s - 60; u <= p.tca_s + 60; u += 0.1) {
        const double el = elevation_rad(model.ellipsoid, rx, c.ecef_m(p.satellite, u));
        if (el > best) best = el, best_t = u;
      }
      EXPECT_NEAR(p.tca_s, best_t, 2.0);
      EXPECT_NEAR(p.max_elevation_rad / deg, best / deg, 0.05);
      // Rebuilding the pass from what the receiver reports finds the same satellite.
      if (p.max_elevation_rad > 12 * deg && p.max_elevation_rad < 80 * deg) {
        const auto g = transit::reconstruct_pass({rx, p.max_elevation_rad, p.direction, p.side}, model);
        ASSERT_NE(g.status(), transit::PassStatus::no_such_pass);
        EXPECT_LT((g.satellite_m(0) - c.ecef_m(p.satellite, p.tca_s)).norm(), 20e3)
            << "alpha " << p.max_elevation_rad / deg;
      }
    }
  }
  // Six satellites at 65°N: the report's "30–50 min above 60°" counts usable passes; all passes above
  // 5° come more often.
  EXPECT_GT(passes, 24 * 60 / 50);
  EXPECT_LT(passes, 24 * 60 / 5);
}

TEST(Elevation, OverheadIsNinetyAndTheHorizonZero) {
  const auto e = geodesy::Ellipsoid::wgs84();
  const geodesy::Position p{0, 0, 0};
  EXPECT_NEAR(elevation_rad(e, p, Eigen::Vector3d(7e6, 0, 0)) / deg, 90.0, 1e-9);
  EXPECT_NEAR(elevation_rad(e, p, Eigen::Vector3d(e.a_m, 1e6, 0)) / deg, 0.0, 1e-9);
  const geodesy::Position np{90 * deg, 0, 0};
  EXPECT_NEAR(elevation_rad(e, np, Eigen::Vector3d(0, 0, 8e6)) / deg, 90.0, 1e-6);
}

}  // namespace
}  // namespace plans::sim
