#include "filter/geodesy.hpp"

#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>

#include <cmath>

namespace plans::geodesy {
namespace {

constexpr double kWgs84A = 6378137.0;

TEST(Ellipsoid, Wgs84AndWgs72Parameters) {
  const auto w84 = Ellipsoid::wgs84();
  const auto w72 = Ellipsoid::wgs72();
  EXPECT_DOUBLE_EQ(w84.a_m, kWgs84A);
  EXPECT_NEAR(w84.b_m(), 6356752.314245, 1e-6);
  EXPECT_NEAR(w84.e2(), 0.00669437999014, 1e-14);
  EXPECT_DOUBLE_EQ(w72.a_m, 6378135.0);
  EXPECT_NEAR(w72.b_m(), 6356750.520016, 1e-6);
}

// The report writes the radii with E = a²/b² − 1; both forms must agree.
TEST(Ellipsoid, RadiiMatchTheReportsSecondForm) {
  for (const auto ell : {Ellipsoid::wgs84(), Ellipsoid::wgs72()}) {
    const double a = ell.a_m, b = ell.b_m(), E = a * a / (b * b) - 1.0;
    for (double lat_deg : {-90.0, -65.0, -0.0, 0.0, 30.0, 45.0, 65.0, 75.0, 89.999, 90.0}) {
      const double c2 = std::pow(std::cos(lat_deg * deg), 2);
      const double rn = a * a / (b * std::pow(1.0 + E * c2, 1.5));
      const double re = a * a / (b * std::sqrt(1.0 + E * c2));
      EXPECT_NEAR(ell.meridional_radius_m(lat_deg * deg), rn, 1e-6) << lat_deg;
      EXPECT_NEAR(ell.prime_vertical_radius_m(lat_deg * deg), re, 1e-6) << lat_deg;
    }
  }
}

TEST(Ellipsoid, RadiiAtEquatorAndPole) {
  const auto ell = Ellipsoid::wgs84();
  const double a = ell.a_m, b = ell.b_m();
  EXPECT_NEAR(ell.meridional_radius_m(0), b * b / a, 1e-6);  // a(1−e²)
  EXPECT_NEAR(ell.prime_vertical_radius_m(0), a, 1e-9);
  EXPECT_NEAR(ell.meridional_radius_m(pi / 2), a * a / b, 1e-6);
  EXPECT_NEAR(ell.prime_vertical_radius_m(pi / 2), a * a / b, 1e-6);  // equal at the pole
}

TEST(WrapLon, EdgeTable) {
  EXPECT_DOUBLE_EQ(wrap_lon_rad(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_lon_rad(pi), -pi);  // [-π, π)
  EXPECT_DOUBLE_EQ(wrap_lon_rad(-pi), -pi);
  EXPECT_NEAR(wrap_lon_rad(3 * pi / 2), -pi / 2, 1e-15);
  EXPECT_NEAR(wrap_lon_rad(-3 * pi / 2), pi / 2, 1e-15);
  EXPECT_NEAR(wrap_lon_rad(7 * pi + 0.25), -pi + 0.25, 1e-12);
}

TEST(DrStep, NorthAndEastStepsUseTheRadiiOfCurvature) {
  const auto ell = Ellipsoid::wgs84();
  const Position p{65 * deg, -100 * deg, 300.0};
  const auto n = dr_step(ell, p, 10.0, 0.0, 1.0);
  EXPECT_NEAR((n.lat_rad - p.lat_rad) * (ell.meridional_radius_m(p.lat_rad) + 300.0), 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(n.lon_rad, p.lon_rad);
  EXPECT_DOUBLE_EQ(n.height_m, 300.0);
  const auto e = dr_step(ell, p, 0.0, 10.0, 1.0);
  EXPECT_DOUBLE_EQ(e.lat_rad, p.lat_rad);
  EXPECT_NEAR((e.lon_rad - p.lon_rad) * (ell.prime_vertical_radius_m(p.lat_rad) + 300.0) *
                  std::cos(p.lat_rad),
              10.0, 1e-9);
}

// A long DR track at 4 Hz heading north-east from 65°N agrees with the exact geodesic distance.
TEST(DrStep, IntegratedTrackMatchesGeodesicDistance) {
  const auto ell = Ellipsoid::wgs84();
  Position p{65 * deg, -100 * deg, 0.0};
  const Position start = p;
  const double speed = 10.0, dt = 0.25;
  double travelled = 0;
  for (int i = 0; i < 4 * 3600; ++i) {  // one hour, heading 045° (a rhumb line)
    p = dr_step(ell, p, speed * std::cos(pi / 4), speed * std::sin(pi / 4), dt);
    travelled += speed * dt;
  }
  double s12 = 0;
  GeographicLib::Geodesic::WGS84().Inverse(start.lat_rad / deg, start.lon_rad / deg, p.lat_rad / deg,
                                           p.lon_rad / deg, s12);
  // A rhumb line of 36 km is longer than the geodesic by a few metres at most.
  EXPECT_LT(std::abs(s12 - travelled), 5.0);
  EXPECT_LE(s12, travelled + 0.01);
}

TEST(DrStep, PitchCorrectionScalesHorizontalSpeedByCosPitch) {
  const auto ell = Ellipsoid::wgs84();
  const Position p{45 * deg, 10 * deg, 0.0};
  const double pitch = 16 * deg;  // the report's 4 % example
  const auto level = dr_step(ell, p, 10.0, 0.0, 1.0);
  const auto sloped = dr_step(ell, p, 10.0, 0.0, 1.0, pitch);
  const double ratio = (sloped.lat_rad - p.lat_rad) / (level.lat_rad - p.lat_rad);
  EXPECT_NEAR(ratio, std::cos(pitch), 1e-9);
  EXPECT_NEAR(1.0 - ratio, 0.039, 0.001);
  EXPECT_EQ(dr_step(ell, p, 10.0, 0.0, 1.0, 0.0).lat_rad, level.lat_rad);
}

TEST(DrStep, WgsChoiceMatters) {
  const Position p{65 * deg, 0, 0};
  const auto a = dr_step(Ellipsoid::wgs84(), p, 1000.0, 0.0, 1.0);
  const auto b = dr_step(Ellipsoid::wgs72(), p, 1000.0, 0.0, 1.0);
  EXPECT_NE(a.lat_rad, b.lat_rad);
  EXPECT_NEAR(a.lat_rad, b.lat_rad, 1e-9);
}

TEST(DrStep, CrossesTheAntimeridianBothWays) {
  const auto ell = Ellipsoid::wgs84();
  Position p{70 * deg, (180.0 - 1e-5) * deg, 0};
  const auto east = dr_step(ell, p, 0.0, 10.0, 1.0);
  EXPECT_LT(east.lon_rad, -pi + 1e-4);
  EXPECT_GE(east.lon_rad, -pi);
  p.lon_rad = (-180.0 + 1e-5) * deg;
  const auto west = dr_step(ell, p, 0.0, -10.0, 1.0);
  EXPECT_GT(west.lon_rad, pi - 1e-4);
  EXPECT_LT(west.lon_rad, pi);
}

TEST(DrStep, PlusAndMinusZeroLatitudeGiveTheSameStep) {
  const auto ell = Ellipsoid::wgs84();
  const auto a = dr_step(ell, {0.0, 0.0, 0.0}, 3.0, 4.0, 1.0);
  const auto b = dr_step(ell, {-0.0, -0.0, 0.0}, 3.0, 4.0, 1.0);
  EXPECT_DOUBLE_EQ(a.lat_rad, b.lat_rad);
  EXPECT_DOUBLE_EQ(a.lon_rad, b.lon_rad);
}

// Just outside and just inside the polar-plane radius the two methods must agree.
TEST(DrStep, PolarPlaneAgreesWithRateEquationsAtTheSwitch) {
  const auto ell = Ellipsoid::wgs84();
  const double rp = ell.meridional_radius_m(pi / 2);
  for (double lat_sign : {1.0, -1.0}) {
    for (double heading_deg : {0.0, 37.0, 90.0, 180.0, 250.0}) {
      const double lat = lat_sign * (pi / 2 - 1.001 * polar_plane_radius_m / rp);
      const Position p{lat, 0.7, 0.0};
      const double vn = 10 * std::cos(heading_deg * deg), ve = 10 * std::sin(heading_deg * deg);
      const auto eq = dr_step(ell, p, vn, ve, 1.0);
      Position q = p;
      q.lat_rad = lat_sign * (pi / 2 - 0.999 * polar_plane_radius_m / rp);
      // Compare the displacement (north, east) in metres from each method's start.
      const auto pl = dr_step(ell, q, vn, ve, 1.0);
      const double rn_p = ell.meridional_radius_m(p.lat_rad), rn_q = ell.meridional_radius_m(q.lat_rad);
      const double dn_eq = (eq.lat_rad - p.lat_rad) * rn_p;
      const double dn_pl = (pl.lat_rad - q.lat_rad) * rn_q;
      const double de_eq = (eq.lon_rad - p.lon_rad) * ell.prime_vertical_radius_m(p.lat_rad) *
                           std::cos(p.lat_rad);
      const double de_pl = (pl.lon_rad - q.lon_rad) * ell.prime_vertical_radius_m(q.lat_rad) *
                           std::cos(q.lat_rad);
      // The rate equations follow the latitude circle, the plane its tangent: s²/(2ρ) apart.
      const double second_order = 10.0 * 10.0 / (2 * polar_plane_radius_m);
      EXPECT_NEAR(dn_eq, dn_pl, 1.05 * second_order) << lat_sign << " " << heading_deg;
      EXPECT_NEAR(de_eq, de_pl, 1.05 * second_order) << lat_sign << " " << heading_deg;
    }
  }
}

TEST(DrStep, DrivingNorthOverTheNorthPoleComesOutHeadingSouthOnTheFarMeridian) {
  const auto ell = Ellipsoid::wgs84();
  const double rp = ell.meridional_radius_m(pi / 2);
  Position p{pi / 2 - 100.0 / rp, 30 * deg, 0};  // 100 m short of the pole on 30°E
  p = dr_step(ell, p, 150.0, 0.0, 1.0);          // 150 m north: 50 m past it
  EXPECT_NEAR((pi / 2 - p.lat_rad) * rp, 50.0, 1e-6);
  EXPECT_NEAR(p.lon_rad, -150 * deg, 1e-9);
}

TEST(DrStep, SouthPoleCrossingAndStartingExactlyOnAPole) {
  const auto ell = Ellipsoid::wgs84();
  const double rp = ell.meridional_radius_m(pi / 2);
  Position p{-pi / 2 + 100.0 / rp, 0.0, 0};
  p = dr_step(ell, p, -150.0, 0.0, 1.0);  // south over the pole
  EXPECT_NEAR((p.lat_rad + pi / 2) * rp, 50.0, 1e-6);
  EXPECT_NEAR(std::abs(p.lon_rad), pi, 1e-9);

  // At the north pole, "north" along meridian 0 leads down meridian 180; "east" along 90°E... of the
  // meridian lon: east of meridian 0 at the pole is the direction of 90°E.
  const Position pole{pi / 2, 0.0, 0};
  const auto n = dr_step(ell, pole, 10.0, 0.0, 1.0);
  EXPECT_NEAR((pi / 2 - n.lat_rad) * rp, 10.0, 1e-6);
  EXPECT_NEAR(std::abs(n.lon_rad), pi, 1e-9);
  const auto e = dr_step(ell, pole, 0.0, 10.0, 1.0);
  EXPECT_NEAR(e.lon_rad, pi / 2, 1e-9);
  const auto stay = dr_step(ell, pole, 0.0, 0.0, 1.0);
  EXPECT_EQ(stay.lat_rad, pole.lat_rad);
  EXPECT_EQ(stay.lon_rad, pole.lon_rad);
}

// Circling the north pole at 1 km radius (constant true heading east, so no 1/cos lat singularity in
// sight). In the pole's plane each step is a straight tangent of length s, so after N steps the radius is
// sqrt(ρ0² + N·s²): the first-order (Euler) error of the report's step, which halves with dt.
TEST(DrStep, CircleAroundThePoleGrowsOnlyByTheEulerError) {
  const auto ell = Ellipsoid::wgs84();
  const double rp = ell.meridional_radius_m(pi / 2);
  for (double dt : {0.25, 0.125}) {
    Position p{pi / 2 - 1000.0 / rp, 0.0, 0};
    const double v = 5.0;
    const int steps = static_cast<int>(2 * pi * 1000.0 / (v * dt));
    for (int i = 0; i < steps; ++i) p = dr_step(ell, p, 0.0, v, dt);
    const double expected = std::sqrt(1e6 + steps * (v * dt) * (v * dt));
    EXPECT_NEAR((pi / 2 - p.lat_rad) * rp, expected, 0.01) << dt;
    EXPECT_NEAR(expected - 1000.0, dt == 0.25 ? 3.92 : 1.96, 0.01);
    // Each tangent step turns the radius by atan(s/ρ_k).
    double turned = 0;
    for (int k = 0; k < steps; ++k) turned += std::atan(v * dt / std::sqrt(1e6 + k * (v * dt) * (v * dt)));
    EXPECT_NEAR(wrap_lon_rad(p.lon_rad), wrap_lon_rad(turned), 1e-6);
    EXPECT_NEAR(wrap_lon_rad(p.lon_rad), 0.0, 0.02);  // about one full turn
  }
}

}  // namespace
}  // namespace plans::geodesy
