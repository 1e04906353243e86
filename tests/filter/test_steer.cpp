// The steering geometry against GeographicLib's own GeodSolve program (run as a process: an
// independent build of the reference solution, not the library calls steer.cpp makes), and
// cross-track, bisector and radius arrival on cases whose answers follow from symmetry.
#include "filter/steer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "filter/gridref.hpp"

namespace plans::steer {
namespace {

struct Leg {
  const char* what;
  GeoPoint a, b;
};

// Across the antimeridian, near the pole (89.9°N, where UPS applies), and from 0.5 m to 2 000 km.
const std::vector<Leg> kLegs = {
    {"across the antimeridian eastbound", {0.0, 179.5}, {0.5, -179.5}},
    {"across the antimeridian westbound", {-10.0, -179.99}, {10.0, 179.99}},
    {"over the pole at 89.9N", {89.9, 0.0}, {89.9, 180.0}},
    {"near the pole at 89.9N", {89.9, 10.0}, {89.95, -100.0}},
    {"0.5 m", {48.0, 11.0}, {48.0 + 0.5 / 111200.0, 11.0}},
    {"0.5 m east", {-33.0, 151.0}, {-33.0, 151.0 + 0.5 / 93400.0}},
    {"1 km", {60.0, 25.0}, {60.005, 25.015}},
    {"100 km", {-45.0, 170.0}, {-45.6, 171.0}},
    {"2 000 km", {40.0, -100.0}, {52.0, -80.0}},
    {"2 000 km southern", {-60.0, 10.0}, {-75.0, 40.0}},
};

struct Reference {
  double azi1_deg, azi2_deg, s12_m;
};

// GeodSolve -i: "lat1 lon1 lat2 lon2" per line in, "azi1 azi2 s12" per line out; -p 9 gives the
// distance to 1e-9 m and the azimuths to 1e-14°.
std::vector<Reference> geodsolve(const std::vector<Leg>& legs) {
  const auto input = std::filesystem::temp_directory_path() / ("plans-steer-" + std::to_string(::getpid()) + ".txt");
  {
    std::ofstream f(input);
    f.precision(17);
    for (const auto& l : legs) f << l.a.lat_deg << " " << l.a.lon_deg << " " << l.b.lat_deg << " " << l.b.lon_deg << "\n";
  }
  const std::string cmd = "/usr/bin/GeodSolve -i -p 9 < '" + input.string() + "'";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  if (p != nullptr) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    EXPECT_EQ(::pclose(p), 0) << cmd;
  }
  std::filesystem::remove(input);
  std::istringstream in(out);
  std::vector<Reference> r;
  Reference x{};
  while (in >> x.azi1_deg >> x.azi2_deg >> x.s12_m) r.push_back(x);
  return r;
}

double azimuth_error(double a, double b) { return std::abs(wrap_pm180(a - b)); }

TEST(Steer, DistanceAndAzimuthsMatchGeodSolve) {
  ASSERT_TRUE(std::filesystem::exists("/usr/bin/GeodSolve")) << "install geographiclib-tools";
  const auto ref = geodsolve(kLegs);
  ASSERT_EQ(ref.size(), kLegs.size());
  for (std::size_t i = 0; i < kLegs.size(); ++i) {
    SCOPED_TRACE(kLegs[i].what);
    const Inverse inv = inverse(kLegs[i].a, kLegs[i].b);
    EXPECT_NEAR(inv.distance_m, ref[i].s12_m, 1e-3);
    EXPECT_LT(azimuth_error(inv.azimuth_deg, ref[i].azi1_deg), 1e-6) << inv.azimuth_deg << " " << ref[i].azi1_deg;
    EXPECT_LT(azimuth_error(inv.final_azimuth_deg, ref[i].azi2_deg), 1e-6);
    EXPECT_GE(inv.azimuth_deg, 0.0);
    EXPECT_LT(inv.azimuth_deg, 360.0);
    // From the start of the leg, the guidance's distance and bearing are the geodesic's, and the
    // vehicle is on the leg.
    const Guidance g = guide(kLegs[i].a, kLegs[i].b, kLegs[i].a, NAN, 0.0);
    EXPECT_NEAR(g.distance_m, ref[i].s12_m, 1e-3);
    EXPECT_NEAR(g.leg_length_m, ref[i].s12_m, 1e-3);
    EXPECT_LT(azimuth_error(g.bearing_deg, ref[i].azi1_deg), 1e-6);
    EXPECT_NEAR(g.cross_track_m, 0.0, 1e-3);
    EXPECT_NEAR(g.along_track_m, 0.0, 1e-3);
  }
}

TEST(Steer, AngleWrapping) {
  EXPECT_EQ(wrap_pm180(180.0), 180.0);
  EXPECT_EQ(wrap_pm180(-180.0), 180.0);  // (−180, 180]
  EXPECT_EQ(wrap_pm180(540.0), 180.0);
  EXPECT_DOUBLE_EQ(wrap_pm180(-190.0), 170.0);
  EXPECT_DOUBLE_EQ(wrap_pm180(359.0), -1.0);
  EXPECT_EQ(wrap_0_360(-1e-18), 0.0);
  EXPECT_DOUBLE_EQ(wrap_0_360(-90.0), 270.0);
  EXPECT_DOUBLE_EQ(wrap_0_360(720.5), 0.5);
}

// The equator is a geodesic and meridians cross it at right angles, so the foot of a point north of
// an eastbound equatorial leg is on its meridian, the cross-track distance is the meridian arc and
// the point is left of the track.
TEST(Steer, CrossTrackFromTheEquatorIsTheMeridianArc) {
  const GeoPoint from(0, 0), to(0, 1);
  for (double lat : {0.01, -0.01, 0.5, -2.0}) {
    SCOPED_TRACE(lat);
    const Foot f = foot_on_leg(from, to, GeoPoint(lat, 0.4));
    const double arc = gridref::geodesic_inverse(0, 0.4, lat, 0.4).distance_m;
    EXPECT_NEAR(f.cross_track_m, lat > 0 ? -arc : arc, 1e-3);  // north of an eastbound leg: left
    EXPECT_NEAR(f.along_track_m, gridref::geodesic_inverse(0, 0, 0, 0.4).distance_m, 1e-3);
    EXPECT_NEAR(f.track_azimuth_deg, 90.0, 1e-9);
  }
  // Beyond the end and before the start the leg is extended.
  EXPECT_NEAR(foot_on_leg(from, to, GeoPoint(0.01, 1.5)).along_track_m, gridref::geodesic_inverse(0, 0, 0, 1.5).distance_m, 1e-3);
  EXPECT_LT(foot_on_leg(from, to, GeoPoint(0.01, -0.5)).along_track_m, 0.0);
}

// Over the pole: the leg runs north up meridian 0 and down meridian 180, the pole is the foot of
// any point on meridian 90°E, which is right of the track there.
TEST(Steer, CrossTrackOverThePole) {
  const GeoPoint from(89.9, 0), to(89.9, 180);
  const Foot f = foot_on_leg(from, to, GeoPoint(89.95, 90));
  EXPECT_NEAR(f.along_track_m, gridref::geodesic_inverse(89.9, 0, 90, 0).distance_m, 1e-3);
  EXPECT_NEAR(f.cross_track_m, gridref::geodesic_inverse(90, 0, 89.95, 90).distance_m, 1e-3);
  EXPECT_NEAR(foot_on_leg(from, to, GeoPoint(89.95, -90)).cross_track_m, -f.cross_track_m, 1e-3);
}

// On any leg, the foot is where the geodesic to the point meets the leg at a right angle, and no
// other point of the leg is nearer.
TEST(Steer, TheFootIsPerpendicularAndNearest) {
  struct Case {
    GeoPoint from, to, at;
  };
  const Case cases[] = {
      {{10, 20}, {11, 20}, {10.5, 20.1}},            // a meridian leg (no symmetry for the foot)
      {{40, -100}, {52, -80}, {47, -88}},            // 2 000 km, a point some 100 km off
      {{0, 179.5}, {0.5, -179.5}, {0.3, 179.9}},     // across the antimeridian
      {{-60, 10}, {-75, 40}, {-70, 15}},
      {{60, 25}, {60.005, 25.015}, {60.0031, 25.0069}},  // 1 km leg, metres off
  };
  for (const auto& c : cases) {
    const Foot f = foot_on_leg(c.from, c.to, c.at);
    EXPECT_LT(f.iterations, 20);
    const Inverse leg = inverse(c.from, c.to);
    const GeoPoint foot = [&] {
      const auto p = gridref::geodesic_direct(c.from.lat_deg, c.from.lon_deg, leg.azimuth_deg, f.along_track_m);
      return GeoPoint(p.lat_deg, p.lon_deg);
    }();
    const Inverse to_at = inverse(foot, c.at);
    EXPECT_NEAR(std::abs(f.cross_track_m), to_at.distance_m, 1e-3);
    EXPECT_NEAR(std::abs(wrap_pm180(to_at.azimuth_deg - f.track_azimuth_deg)), 90.0, 1e-6);
    for (double ds : {-1.0, 1.0}) {
      const auto p = gridref::geodesic_direct(c.from.lat_deg, c.from.lon_deg, leg.azimuth_deg, f.along_track_m + ds);
      EXPECT_GT(inverse(GeoPoint(p.lat_deg, p.lon_deg), c.at).distance_m, to_at.distance_m);
    }
  }
}

TEST(Steer, BowTieLevels) {
  struct Case {
    double deviation;
    Turn turn;
    int level;
  };
  const Case cases[] = {{0, Turn::on_course, 0},  {1.99, Turn::on_course, 0}, {-1.99, Turn::on_course, 0},
                        {2, Turn::left, 1},       {-2, Turn::right, 1},       {4.9, Turn::left, 1},
                        {5, Turn::left, 2},       {-9.9, Turn::right, 2},     {10, Turn::left, 3},
                        {-20, Turn::right, 4},    {44.9, Turn::left, 4},      {45, Turn::left, 5},
                        {180, Turn::left, 5},     {-179, Turn::right, 5}};
  for (const auto& c : cases) {
    const BowTie b = bow_tie(c.deviation);
    EXPECT_EQ(b.steer, c.turn) << c.deviation;
    EXPECT_EQ(b.level, c.level) << c.deviation;
  }
  EXPECT_EQ(bow_tie(NAN).level, 0);
  EXPECT_EQ(name(Turn::on_course), "on_course");
}

TEST(Steer, DesiredHeadingClosesOnTheLeg) {
  const GeoPoint from(0, 0), to(0, 1);
  const double start_to_end = inverse(from, to).distance_m;
  // On the leg: the leg's azimuth; the deviation is heading − desired.
  Guidance g = guide(from, to, GeoPoint(0, 0.2), 100.0, 10.0);
  EXPECT_NEAR(g.desired_heading_deg, 90.0, 1e-6);
  EXPECT_NEAR(g.course_deviation_deg, 10.0, 1e-6);
  EXPECT_EQ(g.bow_tie.steer, Turn::left);
  EXPECT_EQ(g.bow_tie.level, 3);
  ASSERT_TRUE(g.eta_s);
  EXPECT_NEAR(*g.eta_s, g.distance_m / 10.0, 1e-9);
  // 10 m right (south) of an eastbound leg: aim at the point 100 m ahead, atan(10/100) to the left.
  const auto south = gridref::geodesic_direct(0, 0.2, 180, 10);
  g = guide(from, to, GeoPoint(south.lat_deg, south.lon_deg), 90.0, 0.2);
  EXPECT_NEAR(g.cross_track_m, 10.0, 1e-3);
  EXPECT_NEAR(g.desired_heading_deg, 90.0 - std::atan2(10.0, 100.0) * 180 / M_PI, 0.01);
  EXPECT_GT(g.course_deviation_deg, 0);  // heading right of desired: steer left
  EXPECT_FALSE(g.eta_s);                 // 0.2 m/s: too slow to say
  // Nearer to the waypoint than the look-ahead: the waypoint's bearing.
  g = guide(from, to, GeoPoint(0.0003, 1.0 - 30.0 / 111319.0), 0.0, 5.0);
  EXPECT_NEAR(g.desired_heading_deg, g.bearing_deg, 1e-12);
  EXPECT_NEAR(g.along_track_m, start_to_end - 30.0, 0.01);
  EXPECT_TRUE(std::isnan(guide(from, to, from, NAN, 5.0).course_deviation_deg));
  EXPECT_THROW(guide(from, from, to, 0, 0), std::invalid_argument);
}

GeoPoint from_point(GeoPoint p, double azimuth_deg, double distance_m) {
  const auto q = gridref::geodesic_direct(p.lat_deg, p.lon_deg, azimuth_deg, distance_m);
  return GeoPoint(q.lat_deg, q.lon_deg);
}

TEST(Steer, ArrivalInsideTheRadius) {
  const GeoPoint from(0, 0), to(0, 1), next(0, 2);
  EXPECT_EQ(arrival(from, to, next, from_point(to, 200, 49.9), 50), Arrival::radius);
  EXPECT_EQ(arrival(from, to, next, from_point(to, 260, 50.1), 50), Arrival::none);
  EXPECT_EQ(arrival(from, to, std::nullopt, from_point(to, 200, 49.9), 50), Arrival::radius);
}

TEST(Steer, ArrivalPastTheBisector) {
  // Straight on: the bisector is the perpendicular through the waypoint.
  const GeoPoint from(0, 0), to(0, 1);
  EXPECT_EQ(arrival(from, to, GeoPoint(0, 2), from_point(to, 20, 500), 50), Arrival::bisector);
  EXPECT_EQ(arrival(from, to, GeoPoint(0, 2), from_point(to, 340, 500), 50), Arrival::none);
  // A right turn to the north: inbound 90°, outbound 0°, the bisector runs 135°/315° through the
  // waypoint and is passed on the side of azimuth 45°.
  const GeoPoint north(1, 1);
  EXPECT_EQ(arrival(from, to, north, from_point(to, 120, 500), 50), Arrival::bisector);
  EXPECT_EQ(arrival(from, to, north, from_point(to, 320, 500), 50), Arrival::bisector);
  EXPECT_EQ(arrival(from, to, north, from_point(to, 150, 500), 50), Arrival::none);
  EXPECT_EQ(arrival(from, to, north, from_point(to, 300, 500), 50), Arrival::none);
  // The last leg: past the perpendicular to the inbound course.
  EXPECT_EQ(arrival(from, to, std::nullopt, from_point(to, 100, 500), 50), Arrival::bisector);
  EXPECT_EQ(arrival(from, to, std::nullopt, from_point(to, 190, 500), 50), Arrival::none);
  // Straight back: only the radius counts.
  EXPECT_EQ(arrival(from, to, from, from_point(to, 90, 500), 50), Arrival::none);
  EXPECT_EQ(arrival(from, to, from, from_point(to, 90, 40), 50), Arrival::radius);
  // Over the pole: the leg's inbound course at the end is south (180°) along meridian 180.
  EXPECT_EQ(arrival(GeoPoint(89.9, 0), GeoPoint(89.9, 180), std::nullopt, GeoPoint(89.8, 180), 50), Arrival::bisector);
  EXPECT_EQ(arrival(GeoPoint(89.9, 0), GeoPoint(89.9, 180), std::nullopt, GeoPoint(89.95, 180), 50), Arrival::none);
}

}  // namespace
}  // namespace plans::steer
