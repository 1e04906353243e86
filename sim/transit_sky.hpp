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
};

// Watches every satellite's elevation from the receiver every step_s and reports each pass once,
// a step after its maximum, refined to the maximum by a golden-section search.
// Passes whose maximum stays below min_elevation_rad are not reported.
class PassDetector {
 public:
  PassDetector(const Constellation& constellation, double step_s = 20.0,
               double min_elevation_rad = 5.0 * geodesy::deg);
  double step_s() const { return step_s_; }
  // Call every step_s with the receiver's true position; returns the passes whose maximum just went by.
  std::vector<DetectedPass> update(double t_s, const geodesy::Position& receiver);

 private:
  const Constellation* constellation_;
  double step_s_, min_elevation_rad_;
  struct History {
    double t[3]{}, el[3]{};
    int n = 0;
  };
  std::vector<History> history_;
};

}  // namespace plans::sim
