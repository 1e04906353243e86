// Doppler counts, the fix solver and its sensitivities (filter/transit_fix.cpp).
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
// Receiver model, counts, solver

TEST(TransitFix, ReceiverPartialsAreTheDerivatives) {
  for (const auto& m : {TransitModel{}, flat()}) {
    const auto g = reconstruct_pass(pass_at(65, 45), m);
    const ReceiverTrack t{120.0, -340.0, 350.0, 6.0, -8.0};
    const double time = 300.0, h = 1e-3;
    const ReceiverPoint p = receiver_point(g, t, time);
    ReceiverTrack n = t, e = t, u = t, vn = t;
    n.north_m += h;
    e.east_m += h;
    u.height_m += h;
    vn.vn_mps += h;
    EXPECT_LT(((receiver_m(g, n, time) - p.position_m) / h - p.d_north).norm(), 1e-5);
    EXPECT_LT(((receiver_m(g, e, time) - p.position_m) / h - p.d_east).norm(), 1e-5);
    EXPECT_LT(((receiver_m(g, u, time) - p.position_m) / h - p.d_height).norm(), 1e-5);
    EXPECT_LT(((receiver_m(g, vn, time) - p.position_m) / h - time * p.d_north).norm(), 1e-3);
    // Metres north/east are metres on the ground at the fix (scale fixed at the fix's latitude and
    // height, so 1 920 m further north an east metre is cos-shorter by 6·10⁻⁴).
    const ReceiverPoint at_fix = receiver_point(g, {0, 0, 200, 0, 0}, 0.0);
    EXPECT_NEAR(at_fix.d_north.norm(), 1.0, 1e-12);
    EXPECT_NEAR(at_fix.d_east.norm(), 1.0, 1e-12);
    EXPECT_NEAR(p.d_east.norm(), 1.0, m.earth == EarthModel::flat ? 1e-12 : 1e-3);
    EXPECT_NEAR((receiver_m(g, {0, 0, 200, 0, 0}, 0.0) - g.fix_m()).norm(), 0.0, 1e-6);
  }
}

TEST(TransitFix, CountsAreRangeDifferencesPlusOffset) {
  const auto g = reconstruct_pass(pass_at(65, 45));
  const ReceiverTrack truth{0, 0, 200, 3, 4};
  const auto c0 = simulate_counts(g, truth, 0.0);
  const auto c1 = simulate_counts(g, truth, 10.0);
  ASSERT_EQ(c0.size(), g.boundaries_s().size() - 1);
  for (std::size_t i = 0; i < c0.size(); ++i) {
    EXPECT_DOUBLE_EQ(c0[i].t_end_s - c0[i].t_begin_s, 120.0);
    EXPECT_NEAR(c1[i].count_m - c0[i].count_m, 1200.0, 1e-6);
    const double rb =
        (g.satellite_m(c0[i].t_begin_s) - receiver_m(g, truth, c0[i].t_begin_s)).norm();
    const double re = (g.satellite_m(c0[i].t_end_s) - receiver_m(g, truth, c0[i].t_end_s)).norm();
    EXPECT_DOUBLE_EQ(c0[i].count_m, re - rb);
  }
  // Approaching before closest approach, receding after.
  EXPECT_LT(c0.front().count_m, 0.0);
  EXPECT_GT(c0.back().count_m, 0.0);
}

TEST(TransitFix, RecoversTheTruePositionFromKilometresAway) {
  for (const auto& m : {TransitModel{}, no_rotation(), flat()}) {
    for (const double alpha : {12.0, 30.0, 45.0, 70.0}) {
      for (const auto side : {Side::east, Side::west}) {
        const auto g = reconstruct_pass(pass_at(65, alpha, Direction::southbound, side), m);
        ASSERT_TRUE(g.usable());
        const ReceiverTrack truth{0, 0, 200, 7.0, -7.0};
        const auto counts = simulate_counts(g, truth, 25.0);
        SolverOptions opt;
        opt.start_north_m = 3000.0;
        opt.start_east_m = -4000.0;
        const auto sol = solve_fix(g, counts, 200, 7.0, -7.0, opt);
        ASSERT_TRUE(sol.converged()) << name(sol.status) << " alpha " << alpha;
        EXPECT_LT(std::hypot(sol.north_m, sol.east_m), 1.0);
        EXPECT_LT(std::hypot(sol.north_m, sol.east_m), 1e-4);  // in fact
        EXPECT_NEAR(sol.offset_mps, 25.0, 1e-6);
        EXPECT_LE(sol.iterations, 8);
        EXPECT_LT(sol.rms_residual_m, 1e-6);
        EXPECT_LT(sol.position_dop, 50.0);
      }
    }
  }
}

TEST(TransitFix, NoiseScatterMatchesThePredictedCovariance) {
  // 1 m of count noise gives ~4 m rms at α = 45° (DOP ≈ 4); the report's 50 m static error comes
  // from refraction and the orbit, not the count.
  const auto g = reconstruct_pass(pass_at(65, 45));
  const ReceiverTrack truth{0, 0, 200, 0, 0};
  const auto clean = simulate_counts(g, truth, 0.0);
  std::mt19937_64 rng(948);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int trials = 600;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  for (int k = 0; k < trials; ++k) {
    auto counts = clean;
    for (auto& c : counts) c.count_m += noise(rng);
    const auto sol = solve_fix(g, counts, 200, 0, 0);
    ASSERT_TRUE(sol.converged());
    const Eigen::Vector2d e{sol.north_m, sol.east_m};
    scatter += e * e.transpose() / trials;
    predicted = sol.unit_covariance;
  }
  const double rms = std::sqrt(scatter.trace());
  const double dop = std::sqrt(predicted(0, 0) + predicted(1, 1));
  EXPECT_NEAR(rms / dop, 1.0, 0.08);
  EXPECT_GT(dop, 2.0);
  EXPECT_LT(dop, 8.0);
}

TEST(TransitFix, TooFewCountsIllConditionedAndDivergingAreReported) {
  const auto g = reconstruct_pass(pass_at(65, 45));
  auto counts = simulate_counts(g, {0, 0, 200, 0, 0}, 0.0);
  const std::vector<DopplerCount> two(counts.begin(), counts.begin() + 2);
  EXPECT_EQ(solve_fix(g, two, 200, 0, 0).status, FixStatus::too_few_counts);

  // Overhead passes: the cross-track position is unobservable (DOP ~ 100 at α = 89°).
  TransitModel m;
  m.max_fix_elevation_rad = 89.99 * deg;
  for (const double alpha : {88.0, 89.0, 89.9}) {
    for (const auto& model : {m, [&] {
                                auto n = m;
                                n.earth_rotation = false;
                                return n;
                              }()}) {
      const auto over = reconstruct_pass(pass_at(65, alpha), model);
      ASSERT_TRUE(over.usable());
      const auto sol = solve_fix(over, simulate_counts(over, {0, 0, 200, 0, 0}, 0.0), 200, 0, 0);
      EXPECT_EQ(sol.status, FixStatus::ill_conditioned) << alpha << " dop " << sol.position_dop;
      EXPECT_FALSE(sensitivity(over).ok());
      EXPECT_EQ(sensitivity(over).fix_status, FixStatus::ill_conditioned);
    }
  }
  // Starting 1 000 km away the iteration is lost.
  SolverOptions far;
  far.start_east_m = 1000.0e3;
  const auto lost = solve_fix(g, counts, 200, 0, 0, far);
  EXPECT_FALSE(lost.converged());
  EXPECT_TRUE(lost.status == FixStatus::diverged || lost.status == FixStatus::ill_conditioned)
      << name(lost.status);

  auto message = [&](double h, const std::vector<DopplerCount>& c) -> std::string {
    try {
      (void)solve_fix(g, c, h, 0, 0);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(nan, counts).find("supplied_height_m"), std::string::npos);
  counts[2].count_m = nan;
  EXPECT_NE(message(200, counts).find("counts[2].count_m"), std::string::npos);
  EXPECT_THROW((void)solve_fix(g, two, 200, nan, 0), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Sensitivities

TEST(TransitSensitivity, ImplicitDifferentiationAgreesWithFiniteDifferences) {
  for (const auto& m : {TransitModel{}, no_rotation(), flat(80.0)}) {
    for (const double lat : {65.0, 75.0}) {
      for (const double alpha : {30.0, 45.0, 60.0, 75.0}) {
        for (const auto dir : {Direction::northbound, Direction::southbound}) {
          const auto g = reconstruct_pass(pass_at(lat, alpha, dir, Side::west), m);
          const TrueMotion truth{4.0, 9.0, 30.0};
          const auto a = sensitivity(g, truth);
          const auto f = sensitivity_by_differences(g, truth);
          ASSERT_TRUE(a.ok() && f.ok()) << lat << " " << alpha;
          const Eigen::Matrix<double, 2, 3> am = a.matrix(), fm = f.matrix();
          for (int j = 0; j < 3; ++j) {
            const double scale = am.col(j).norm();
            EXPECT_LT((am.col(j) - fm.col(j)).norm(), 1e-4 * scale)
                << "lat " << lat << " alpha " << alpha << " col " << j << "\n"
                << am << "\n"
                << fm;
          }
        }
      }
    }
  }
}

TEST(TransitSensitivity, FlatEarthHeightTermIsTanAlphaAwayFromTheSubpoint) {
  for (const double incl : {90.0, 60.0, 110.0}) {
    for (const double alpha : {10.0, 15.0, 30.0, 45.0, 60.0, 75.0}) {
      for (const auto dir : {Direction::northbound, Direction::southbound}) {
        for (const auto side : {Side::east, Side::west}) {
          const auto s = sensitivity(pass_at(30, alpha, dir, side), flat(incl));
          ASSERT_TRUE(s.ok()) << name(s.pass_status) << " " << name(s.fix_status);
          const HeightTerm eq19 = report_eq19(alpha * deg, s.psi_rad);
          const double t = std::tan(alpha * deg);
          // Fix error per supplied-height error = −tan α·(cos ψ, sin ψ) …
          EXPECT_NEAR(s.north_per_height, -std::cos(s.psi_rad) * t, 1e-6 * t);
          EXPECT_NEAR(s.east_per_height, -std::sin(s.psi_rad) * t, 1e-6 * t);
          // … so the filter's H51, H61 are the report's eq. 19.
          const TransitRows rows = filter_rows(s);
          EXPECT_NEAR(rows.h51, eq19.north, 1e-6 * t);
          EXPECT_NEAR(rows.h61, eq19.east, 1e-6 * t);
          // The subpoint is perpendicular to the track: due east/west for a polar orbit.
          if (incl == 90.0) {
            EXPECT_NEAR(s.psi_rad, side == Side::east ? pi / 2 : 3 * pi / 2, 1e-12);
          }
        }
      }
    }
  }
  // A case worked by hand: i = 60° at 30°N, northbound, east: track azimuth asin(0.5/cos 30°) =
  // 35.26°, ψ = 125.26°, α = 45° → H51 = cos ψ = −0.5774, H61 = sin ψ = 0.8165.
  const auto s = sensitivity(pass_at(30, 45), flat(60.0));
  EXPECT_NEAR(s.psi_rad / deg, 125.264, 1e-3);
  EXPECT_NEAR(filter_rows(s).h51, -0.57735, 1e-5);
  EXPECT_NEAR(filter_rows(s).h61, 0.81650, 1e-5);
}

TEST(TransitSensitivity, RealHeightTermIsLargerThanTanAlpha) {
  // |∂fix/∂h| / tan α on the real geometry (WGS84 receiver, curved orbit, earth rotating),
  // northbound, subpoint east (α = 15° does not exist at 75°N for a polar orbit):
  //   α       15°    30°    45°    60°
  //   65°N   2.493  1.718  1.472  1.393
  //   75°N     —    1.726  1.479  1.401
  // (1.62, 1.38, 1.29 at 30/45/60° with the rotation off, at either latitude). The direction stays
  // within 0.2° of ψ + 180°, as in the flat-earth form.
  struct Row {
    double lat, alpha, ratio;
  };
  for (const Row r :
       {Row{65, 15, 2.493}, Row{65, 30, 1.718}, Row{65, 45, 1.472}, Row{65, 60, 1.393},
        Row{75, 30, 1.726}, Row{75, 45, 1.479}, Row{75, 60, 1.401}}) {
    const auto s = sensitivity(pass_at(r.lat, r.alpha));
    ASSERT_TRUE(s.ok());
    const double t = std::tan(r.alpha * deg);
    const double ratio = std::hypot(s.north_per_height, s.east_per_height) / t;
    EXPECT_GT(ratio, 1.2) << r.lat << " " << r.alpha;
    EXPECT_NEAR(ratio, r.ratio, 0.01) << r.lat << " " << r.alpha;
    const double away = std::atan2(-s.east_per_height, -s.north_per_height);
    EXPECT_NEAR(std::remainder(away - s.psi_rad, 2 * pi), 0.0, 0.5 * deg);
  }
  // Rotation off: the same ratio at any latitude.
  const auto a = sensitivity(pass_at(65, 45), no_rotation());
  const auto b = sensitivity(pass_at(75, 45), no_rotation());
  EXPECT_NEAR(std::hypot(a.north_per_height, a.east_per_height),
              std::hypot(b.north_per_height, b.east_per_height), 2e-3);
  EXPECT_NEAR(std::hypot(a.north_per_height, a.east_per_height), 1.384, 2e-3);
}

TEST(TransitSensitivity, OneKnotNorthSouthMovesTheFixAboutAFifthOfAMileAcrossTrack) {
  // 65°N: dE = 366, 442, 618 m per knot at α = 30, 45, 60° (dN 145, 128, 123 m);
  // 75°N: dE = 223, 372, 584 m (dN 159, 188, 187 m). Classical figure: 0.2 nmi = 370 m.
  for (const double lat : {65.0, 75.0}) {
    for (const double alpha : {30.0, 45.0, 60.0}) {
      for (const auto dir : {Direction::northbound, Direction::southbound}) {
        for (const auto side : {Side::east, Side::west}) {
          const auto s = sensitivity(pass_at(lat, alpha, dir, side));
          ASSERT_TRUE(s.ok());
          const double de = s.east_per_vn_s * knot_mps, dn = s.north_per_vn_s * knot_mps;
          EXPECT_GT(std::abs(de), 150.0) << lat << " " << alpha;
          EXPECT_LT(std::abs(de), 700.0) << lat << " " << alpha;
          EXPECT_GT(std::abs(de), std::abs(dn)) << lat << " " << alpha;
        }
      }
    }
  }
  const auto s = sensitivity(pass_at(75, 45));
  EXPECT_NEAR(s.east_per_vn_s * knot_mps, 372.0, 2.0);
  EXPECT_NEAR(s.east_per_vn_s * knot_mps / 1852.0, 0.2, 0.01);
}

// Mirror symmetries. Reflection in the fix's meridian plane swaps east and west passes and maps
// (E, Ve) → (−E, −Ve); it also reverses the earth's spin, so it is exact only without rotation
// (for a polar orbit, zero true velocity). Time reversal t → −t swaps northbound and southbound
// with V → −V and offset → −offset; the counts are negated and reversed, which leaves the
// least-squares fix unchanged: height column equal, velocity columns negated. It too reverses the
// spin. Both together preserve the spin: northbound-east and southbound-west are exact mirrors with
// rotation.
Eigen::Matrix<double, 2, 3> reflect_east_west(Eigen::Matrix<double, 2, 3> s) {
  s(1, 0) = -s(1, 0);  // E per H
  s(0, 2) = -s(0, 2);  // N per Ve
  s(1, 1) = -s(1, 1);  // E per Vn
  return s;
}
Eigen::Matrix<double, 2, 3> reverse_time(Eigen::Matrix<double, 2, 3> s) {
  s.rightCols<2>() *= -1.0;
  return s;
}

TEST(TransitSensitivity, MirrorSymmetries) {
  for (const double lat : {-40.0, 65.0, 75.0}) {
    for (const double alpha : {30.0, 45.0, 60.0, 75.0}) {
      SCOPED_TRACE(testing::Message() << "lat " << lat << " alpha " << alpha);
      for (const bool rot : {false, true}) {
        TransitModel m;
        m.earth_rotation = rot;
        auto sens = [&](Direction d, Side s) {
          const auto r = sensitivity(pass_at(lat, alpha, d, s), m);
          EXPECT_TRUE(r.ok());
          return r.matrix();
        };
        const auto ne = sens(Direction::northbound, Side::east);
        const auto nw = sens(Direction::northbound, Side::west);
        const auto se = sens(Direction::southbound, Side::east);
        const auto sw = sens(Direction::southbound, Side::west);
        const double scale = ne.norm();
        EXPECT_LT((sw - reverse_time(reflect_east_west(ne))).norm(), 1e-9 * scale);
        // Rotation off: each mirror alone is exact. On: the receiver's 200 m/s eastward speed in
        // the inertial frame breaks them by 6–25 % of the matrix norm (growing with α).
        const double tol = rot ? 0.3 : 1e-9;
        EXPECT_LT((nw - reflect_east_west(ne)).norm(), tol * scale);
        EXPECT_LT((se - reverse_time(ne)).norm(), tol * scale);
        if (rot) {
          EXPECT_GT((nw - reflect_east_west(ne)).norm(), 0.03 * scale);
        }
      }
    }
  }
}

TEST(TransitSensitivity, FilterRowsPredictTheTransitMinusDrMeasurement) {
  // A DR vehicle (speed S, heading θ from odometer and gyro) with error states x1 (true − supplied
  // height), x5 (true − gyro heading), x6 (speed scale), x7/x8 (true − DR position): the solver's
  // fix minus the DR position must be z5 = H51·x1 + H55·x5 + H56·x6 + x7, z6 likewise (digest §7).
  const double s_dr = 10.0, th = 40.0 * deg;
  // Errors small enough that the second-order terms (S·x5²/2 ≈ 1e-4 m/s) move the fix < 0.3 m.
  const double x1 = 30.0, x5 = 0.005, x6 = 0.004, x7 = 100.0, x8 = -50.0;
  const double vn_true = s_dr * (1 + x6) * std::cos(th + x5),
               ve_true = s_dr * (1 + x6) * std::sin(th + x5);
  const double vn_dr = s_dr * std::cos(th), ve_dr = s_dr * std::sin(th);
  for (const double alpha : {30.0, 60.0}) {
    const auto g = reconstruct_pass(pass_at(65, alpha, Direction::southbound, Side::east));
    const double h_true = g.pass().fix.height_m;
    const auto counts = simulate_counts(g, {0, 0, h_true, vn_true, ve_true}, 12.0);
    const auto fix = solve_fix(g, counts, h_true - x1, vn_dr, ve_dr);
    ASSERT_TRUE(fix.converged());
    const double z5 = fix.north_m - (0.0 - x7), z6 = fix.east_m - (0.0 - x8);

    const TransitRows r = filter_rows(sensitivity(g, {vn_true, ve_true, 12.0}));
    Eigen::Matrix2d h, gmat;
    h << r.h11, r.h12, r.h21, r.h22;
    gmat << -s_dr * std::sin(th), s_dr * std::cos(th), s_dr * std::cos(th), s_dr * std::sin(th);
    const Eigen::Matrix2d hx = h * gmat;  // [[H55, H56], [H65, H66]]
    const double z5_pred = r.h51 * x1 + hx(0, 0) * x5 + hx(0, 1) * x6 + x7;
    const double z6_pred = r.h61 * x1 + hx(1, 0) * x5 + hx(1, 1) * x6 + x8;
    EXPECT_NEAR(z5, z5_pred, 0.3) << alpha;
    EXPECT_NEAR(z6, z6_pred, 0.3) << alpha;
    // Both blocks matter: the wrong sign on either would miss by twice its part (> 10 m).
    const Eigen::Vector2d height_part{r.h51 * x1, r.h61 * x1};
    const Eigen::Vector2d velocity_part = hx * Eigen::Vector2d{x5, x6};
    EXPECT_GT(height_part.norm(), 5.0) << alpha;
    EXPECT_GT(velocity_part.norm(), 5.0) << alpha;
  }
}

}  // namespace
}  // namespace plans::transit
