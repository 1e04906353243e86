// A Transit-type constellation: satellites on circular polar orbits (1 075 km, ≈ 107 min) with
// unevenly spaced nodes, and the passes a moving receiver sees (report §3.4; digest §6).
//
// Frames: the satellites move on fixed circles in an inertial frame that coincides with ECEF at
// t = 0; the earth turns under them at TransitModel::earth_rate_radps. Positions in ECEF metres.
// A pass is reported by its closest approach (maximum elevation seen from the receiver), the
// direction of travel and the side of the subpoint: exactly what $PPLTF carries and what
// transit::reconstruct_pass needs to rebuild the same orbit.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "filter/geodesy.hpp"
#include "filter/transit.hpp"
#include "sim/random.hpp"

namespace plans::sim {

struct Satellite {
  double node_rad = 0;  // right ascension of the ascending node in the t = 0 frame
  double u0_rad = 0;    // argument of latitude at t = 0
};

class Constellation {
 public:
  Constellation(std::vector<Satellite> satellites, const transit::TransitModel& model);
  // n satellites, nodes spread over 180° (a polar orbit covers both sides of the earth) with
  // uneven gaps (±40 % of the even spacing), random phases.
  static Constellation random(int n, const transit::TransitModel& model, Gaussian& rng);

  int size() const { return static_cast<int>(satellites_.size()); }
  const transit::TransitModel& model() const { return model_; }
  Eigen::Vector3d ecef_m(int k, double t_s) const;
  // Satellite k's latitude rises at t_s (northbound).
  bool northbound(int k, double t_s) const;

 private:
  std::vector<Satellite> satellites_;
  transit::TransitModel model_;
};

// ECEF of a geodetic position (height above the ellipsoid), m.
Eigen::Vector3d ecef_m(const geodesy::Ellipsoid& e, const geodesy::Position& p);
// Elevation of a point seen from a geodetic position, rad.
double elevation_rad(const geodesy::Ellipsoid& e, const geodesy::Position& from,
                     const Eigen::Vector3d& target_ecef_m);

// A pass at its closest approach, as the receiver reports it.
struct DetectedPass {
  int satellite = 0;
  double tca_s = 0;               // time of closest approach
  double max_elevation_rad = 0;
  transit::Direction direction = transit::Direction::northbound;
  transit::Side side = transit::Side::east;
  bool tracked = true;  // the receiver tracked it (see PassDetector); an untracked pass gives no fix
};

// Watches every satellite's elevation from the receiver every step_s and reports each pass once,
// a step after its maximum, refined to the maximum by a golden-section search.
// Passes whose maximum stays below mask_rad (the horizon mask) are not reported.
//
// Tracking, one satellite at a time: a Transit receiver has one tracking loop (the MX1107's "dual
// channel" is the two frequencies of one satellite, report §3.4). When a satellite rises above the
// mask and the receiver is free, it locks on if its almanac predicts a maximum elevation inside the
// fix window of the constellation's model (TransitModel::min/max_fix_elevation_rad), and stays with
// it until it sets; a pass that rises meanwhile is reported with tracked = false. At high latitude,
// where the polar orbits converge, passes overlap often: this is what keeps the report's fix interval
// at 30–50 min there although every satellite passes within sight on every orbit (docs/accuracy.md).
// With one_at_a_time = false every pass is tracked (a receiver with a loop per satellite).
class PassDetector {
 public:
  PassDetector(const Constellation& constellation, double step_s = 20.0,
               double mask_rad = 5.0 * geodesy::deg, bool one_at_a_time = true);
  double step_s() const { return step_s_; }
  // Call every step_s with the receiver's true position; returns the passes whose maximum just went by.
  std::vector<DetectedPass> update(double t_s, const geodesy::Position& receiver);
  // The maximum elevation of satellite k's pass in progress at t_s, seen from a fixed position (the
  // almanac's prediction), rad; the closest approach in *tca_s if given.
  double predicted_maximum_rad(int k, double t_s, const geodesy::Position& from,
                               double* tca_s = nullptr) const;

 private:
  const Constellation* constellation_;
  double step_s_, mask_rad_;
  bool one_at_a_time_;
  struct History {
    double t[3]{}, el[3]{};
    int n = 0;
    bool tracked = false;  // the pass in progress is the one the receiver tracks (or tracks all)
  };
  std::vector<History> history_;
  int tracking_ = -1;  // the satellite the receiver is locked on, −1: free
};

}  // namespace plans::sim
