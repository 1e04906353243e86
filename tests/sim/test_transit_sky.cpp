#include "sim/transit_sky.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/sensor_model.hpp"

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
  // Six satellites at 65°N: every pass above 5°, tracked or not (FixRate below counts the fixes).
  EXPECT_GT(passes, 24 * 60 / 50);
  EXPECT_LT(passes, 24 * 60 / 5);
}

// Times above the horizon mask around a closest approach, seen from a fixed receiver.
struct Visible {
  double rise_s, set_s;
};
Visible visible(const Constellation& c, int k, double tca_s, const geodesy::Position& rx) {
  const auto& e = c.model().ellipsoid;
  const double mask = c.model().elevation_mask_rad;
  Visible v{tca_s, tca_s};
  while (elevation_rad(e, rx, c.ecef_m(k, v.rise_s)) >= mask) v.rise_s -= 1;
  while (elevation_rad(e, rx, c.ecef_m(k, v.set_s)) >= mask) v.set_s += 1;
  return v;
}

TEST(PassDetector, TracksOneSatelliteAtATimeAndOnlyPassesPredictedInsideTheFixWindow) {
  const transit::TransitModel model;  // fix window 10–75°, mask 5°
  const geodesy::Position rx{74.7 * deg, -95 * deg, 0};  // near the pole every orbit is in sight
  int tracked = 0, lost = 0, lost_busy = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Gaussian rng(seed);
    const auto c = Constellation::random(5, model, rng);
    PassDetector d(c);
    std::vector<DetectedPass> all;
    for (double t = d.step_s(); t <= 24 * 3600.0; t += d.step_s()) {
      for (const auto& p : d.update(t, rx)) all.push_back(p);
    }
    std::vector<Visible> busy;
    for (const auto& p : all) {
      if (p.tracked) busy.push_back(visible(c, p.satellite, p.tca_s, rx));
    }
    for (std::size_t i = 1; i < busy.size(); ++i) EXPECT_GE(busy[i].rise_s, busy[i - 1].set_s - 20.0);
    for (const auto& p : all) {
      // The prediction from the rise is the maximum to 0.001° for a fixed receiver.
      const auto in_window = [&](double margin_rad) {
        return p.max_elevation_rad >= model.min_fix_elevation_rad + margin_rad &&
               p.max_elevation_rad <= model.max_fix_elevation_rad - margin_rad;
      };
      if (p.tracked) {
        ++tracked;
        EXPECT_TRUE(in_window(-1e-4)) << p.max_elevation_rad / deg;
        continue;
      }
      ++lost;
      // A usable pass is lost only because another was being tracked when it rose.
      if (!in_window(1e-4)) continue;
      ++lost_busy;
      const Visible v = visible(c, p.satellite, p.tca_s, rx);
      bool overlapped = false;
      for (const auto& b : busy) overlapped |= b.rise_s <= v.rise_s + 20.0 && b.set_s >= v.rise_s - 20.0;
      EXPECT_TRUE(overlapped) << "satellite " << p.satellite << " at " << p.tca_s;
    }
    // The same sky with a loop per satellite tracks every pass.
    PassDetector every(c, 20.0, model.elevation_mask_rad, false);
    for (double t = every.step_s(); t <= 24 * 3600.0; t += every.step_s()) {
      for (const auto& p : every.update(t, rx)) EXPECT_TRUE(p.tracked);
    }
  }
  EXPECT_GT(tracked, 3 * 24 * 60 / 50);
  EXPECT_GT(lost_busy, tracked / 4);  // near the pole, overlaps are what limits the fix rate
  EXPECT_GT(lost, lost_busy);         // and some passes are too high
}

TEST(PassDetector, PredictsTheMaximumOfAPassFromItsRise) {
  Gaussian rng(5);
  const transit::TransitModel model;
  const auto c = Constellation::random(5, model, rng);
  const geodesy::Position rx{65 * deg, -100 * deg, 0};
  PassDetector d(c, 20.0, model.elevation_mask_rad, false);
  int checked = 0;
  for (double t = d.step_s(); t <= 12 * 3600.0; t += d.step_s()) {
    for (const auto& p : d.update(t, rx)) {
      const Visible v = visible(c, p.satellite, p.tca_s, rx);
      double tca = 0;
      EXPECT_NEAR(d.predicted_maximum_rad(p.satellite, v.rise_s + 1, rx, &tca) / deg, p.max_elevation_rad / deg,
                  0.02);
      EXPECT_NEAR(tca, p.tca_s, 2.0);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}

// The report's Fig. 9 ("typical mean time between Transit fixes") and §3.4/§6.3: "in the Canadian arctic
// (latitude greater than 60 degrees), Transit fixes should occur on average about once every 30 to 50
// minutes", "~50 minutes (at 60 degrees latitude)", "about once every 90 minutes at low latitudes". The
// simulated sky (5 satellites, fix window 10–75°, one satellite at a time) over 20 random constellations
// of a day each, for a fixed receiver: the mean interval between passes it tracks.
double mean_interval_min(double lat_deg) {
  const SensorModel m;
  transit::TransitModel model;
  model.min_fix_elevation_rad = m.fixes.transit_min_elevation_deg * deg;
  model.max_fix_elevation_rad = m.fixes.transit_max_elevation_deg * deg;
  const geodesy::Position rx{lat_deg * deg, -100 * deg, 0};
  double sum_s = 0;
  int intervals = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Gaussian rng(seed);
    const auto c = Constellation::random(m.fixes.satellites, model, rng);
    PassDetector d(c);
    std::vector<double> tca;
    for (double t = d.step_s(); t <= 24 * 3600.0; t += d.step_s()) {
      for (const auto& p : d.update(t, rx)) {
        if (p.tracked) tca.push_back(p.tca_s);
      }
    }
    for (std::size_t i = 1; i < tca.size(); ++i) sum_s += tca[i] - tca[i - 1], ++intervals;
  }
  return sum_s / intervals / 60.0;
}

TEST(FixRate, IsTheReportsFigure9) {
  const double low = mean_interval_min(0), at30 = mean_interval_min(30), at60 = mean_interval_min(60),
               at65 = mean_interval_min(65), at70 = mean_interval_min(70), pole = mean_interval_min(74.7);
  std::printf("mean minutes between fixes: 0N %.1f, 30N %.1f, 60N %.1f, 65N %.1f, 70N %.1f, 74.7N %.1f\n", low,
              at30, at60, at65, at70, pole);
  EXPECT_NEAR(low, 90, 10);
  EXPECT_NEAR(at30, 90, 10);
  EXPECT_NEAR(at60, 50, 5);
  for (double x : {at65, at70, pole}) {
    EXPECT_GE(x, 30);
    EXPECT_LE(x, 50);
  }
  EXPECT_GT(at30, 1.5 * at65);  // polar orbits: fixes come more often at high latitude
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
