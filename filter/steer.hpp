// Steering along a route of waypoints: where the vehicle is relative to the active leg, the heading
// that brings it back onto the leg, the bow-tie indicator of the report's control and display unit,
// and when a waypoint counts as reached. Pure geometry on the WGS84 ellipsoid through GeographicLib
// (Geodesic::WGS84(), GeodesicLine): no sphere anywhere, no I/O, no clock.
//
// Conventions: latitudes and longitudes in degrees (WGS84 geodetic); azimuths, bearings and headings
// in degrees clockwise from true north, in [0, 360); signed angle differences in (−180, 180];
// distances in metres along geodesics. A leg is the geodesic from `from` to `to`.
#pragma once

#include <optional>
#include <string_view>

namespace plans::steer {

struct GeoPoint {
  GeoPoint() = default;
  GeoPoint(double lat, double lon) : lat_deg(lat), lon_deg(lon) {}
  double lat_deg = 0;  // [-90, 90]
  double lon_deg = 0;  // any finite value (taken modulo 360)
};

// Angle differences: a − b wrapped into (−180, 180]; an azimuth into [0, 360).
double wrap_pm180(double deg);
double wrap_0_360(double deg);

// The geodesic inverse problem, with the start azimuth in [0, 360).
struct Inverse {
  double distance_m = 0;
  double azimuth_deg = 0;        // at the start, [0, 360)
  double final_azimuth_deg = 0;  // at the end (the direction of travel there), [0, 360)
};
Inverse inverse(GeoPoint a, GeoPoint b);

// The foot of the perpendicular from `at` onto the geodesic through `from` and `to` (extended beyond
// both ends when `at` lies before or past the leg). Found iteratively on the ellipsoid: from a foot
// estimate P on the line, the geodesic P → at makes an angle γ with the line; the foot moves along
// the line by atan(tan(σ)·cos γ) (σ = the distance P → at over the Earth's mean radius, the exact
// step on a sphere) until the step is under 0.1 mm. The geodesic from the foot to `at` then meets the
// leg at a right angle, so its length is the cross-track distance.
struct Foot {
  double along_track_m = 0;   // from `from` to the foot along the leg; < 0 before it, > leg length past `to`
  double cross_track_m = 0;   // from the foot to `at`; + right of the leg (seen travelling from → to)
  double track_azimuth_deg = 0;  // the leg's azimuth at the foot, [0, 360)
  double leg_length_m = 0;
  int iterations = 0;
};
// Throws std::invalid_argument when from and to are the same point (a leg needs a direction).
Foot foot_on_leg(GeoPoint from, GeoPoint to, GeoPoint at);

// The bow-tie: which way to turn and how hard, from the course deviation (heading − desired).
// Level by |deviation|: 0 below 2°, 1 from 2°, 2 from 5°, 3 from 10°, 4 from 20°, 5 from 45°. Level 0
// is "on_course"; a positive deviation (heading right of the desired heading) is "left".
enum class Turn { on_course, left, right };
std::string_view name(Turn t);
struct BowTie {
  Turn steer = Turn::on_course;
  int level = 0;  // 0..5
};
inline constexpr double kBowTieLevelsDeg[5] = {2.0, 5.0, 10.0, 20.0, 45.0};  // the lower edges of levels 1..5
BowTie bow_tie(double course_deviation_deg);

struct GuidanceConfig {
  // The desired heading aims at the point this far ahead of the foot along the leg (or at `to` when
  // that is nearer): on the leg it is the leg's own azimuth; far off it, a course that closes on
  // the leg at an angle instead of running beside it. 100 m suits a land vehicle at tens of km/h:
  // an error of 10 m across the track asks for a correction of 6°.
  double lookahead_m = 100.0;
  // Below this speed over ground there is no ETA: the time to go would be noise over the speed's.
  double min_speed_for_eta_mps = 0.5;
};

struct Guidance {
  double distance_m = 0;            // from the vehicle to `to`, geodesic
  double bearing_deg = 0;           // of `to` from the vehicle, [0, 360)
  double desired_heading_deg = 0;   // towards the look-ahead point, [0, 360)
  double course_deviation_deg = 0;  // heading − desired, (−180, 180]; NaN without a heading
  double cross_track_m = 0;         // + right of the leg
  double along_track_m = 0;         // from `from` to the foot
  double leg_length_m = 0;
  std::optional<double> eta_s;      // distance / speed; none below min_speed_for_eta_mps
  BowTie bow_tie;                   // on_course, level 0 without a heading
};
// heading_deg: the vehicle's true heading (NaN when not known); speed_mps: over ground.
Guidance guide(GeoPoint from, GeoPoint to, GeoPoint at, double heading_deg, double speed_mps,
               const GuidanceConfig& config = {});

// Has the vehicle at `at` reached `to`, the end of the leg from `from`? Inside arrival_radius_m of it,
// or past the bisector of the turn at `to` between this leg and the next (towards `next`): the line
// through `to` that halves the angle between the two legs, crossed when the azimuth from `to` to the
// vehicle lies within 90° of the mean of the inbound course (the leg's azimuth at `to`) and the
// outbound one (of the next leg at `to`). For the last leg (no next) the bisector is the line through
// `to` perpendicular to the inbound course; for a reversal (next leg straight back) only the radius
// counts, since the bisector would then be the track itself.
enum class Arrival { none, radius, bisector };
std::string_view name(Arrival a);
Arrival arrival(GeoPoint from, GeoPoint to, std::optional<GeoPoint> next, GeoPoint at, double arrival_radius_m);

}  // namespace plans::steer
