// Doppler (Transit-type) position fixes and their sensitivity to the supplied height and velocity
// (report §3.4, eq. 18–19; digest §6, §7 rows z5/z6).
//
// A Transit receiver integrates the Doppler count of one satellite pass over consecutive intervals
// (2 min): each count is the change of the satellite–receiver range over the interval plus an
// unknown constant frequency offset times the interval. Told its height and its velocity during the
// pass, it solves by least squares for its position at closest approach (north, east) and that
// offset. Wrong supplied height or velocity moves the fix linearly:
//   [dN; dE] = [N_h; E_h]·dH + [[N_vn, N_ve]; [E_vn, E_ve]]·[dVn; dVe]
// This module reconstructs a pass from what the receiver reports (its fix, the maximum elevation α,
// the direction of travel, the side of the subpoint), simulates the counts, solves the fix by
// Gauss–Newton and differentiates the solution (implicit differentiation of the normal equations,
// exact at a zero-residual solution; central differences of the full solver as a cross-check).
//
// Units and frames: SI throughout (m, s, rad, m/s). Latitude geodetic on WGS84, longitude +east,
// height above the ellipsoid +up. Fix offsets are metres north/east in the local level frame of the
// pass's fix position: north_m = (M + h0)·Δlat, east_m = (N + h0)·cos lat0·Δlon, with M, N the
// meridional and prime-vertical radii at lat0 and h0 the height of TransitPass::fix (the frame's
// scale, fixed for a pass; the supplied height does not change it). t = 0 is closest approach.
//
// SIGN CONVENTION. Error of a supplied quantity = supplied − true; fix error = fix − true:
// north_per_height = ∂(fix north − true north)/∂(supplied height − true height), m/m;
// north_per_vn_s = ∂(fix north − true north)/∂(supplied Vn − true Vn), m per m/s (= s).
// In the flat-earth limit the height term is −tan α·(cos ψ, sin ψ): a supplied height that is too
// high pushes the fix AWAY from the subpoint (believed nearer the satellite's altitude, the
// receiver needs a larger cross-track distance to see the same Doppler curve). On the real geometry
// the direction stays within 0.2° of that and the magnitude is 1.4–2.5 × tan α (tested; the orbit
// curves down over a pass). The report words eq. 19 as (true − Transit) per (true − supplied
// height), the same ratio as ours, with a + sign: the solver says −, so eq. 19 holds as the
// filter's H51/H61 below.
//
// Filter rows (digest §7; state = true − estimate; z5 = Transit lat − DR lat, z6 likewise). With
// D the matrix above, Transit fix = true + D·(supplied − true) and DR position = true − (x7, x8).
// If the supplied height's error state is x1 (true − supplied) and the supplied velocity is the DR
// velocity (speed S, heading θ: true − supplied velocity = G·(x5, x6), G = [[−S sin θ, S cos θ],
// [S cos θ, S sin θ]]), then z5 = −N_h·x1 − [N_vn, N_ve]·G·(x5, x6) + x7 (z6 likewise), i.e.
//   H51 = −N_h, H61 = −E_h, [[H55, H56], [H65, H66]] = h·G with h = −[[N_vn, N_ve], [E_vn, E_ve]].
// filter_rows() returns these (H51, H61, h11..h22), so the digest's formulas apply unchanged
// (tested against a simulated Transit − DR measurement).
//
// Models (TransitModel::earth):
//  - ellipsoid: the receiver on WGS84, fixed in ECEF; the satellite on a circular orbit of radius
//    orbit_sphere_radius_m + orbit_altitude_m (6 371 km mean earth radius + 1 075 km), period from
//    Kepler (2π·√(r³/μ) = 106.6 min), in an inertial frame that coincides with ECEF at t = 0; the
//    earth turns under it at earth_rate_radps (earth_rotation = false stops it). No light time,
//    refraction or orbit perturbations: the dynamic errors do not depend on them.
//  - flat: a flat earth (east-north-up frame at the fix's ground point, ground at height 0), the
//    satellite on a straight track at height orbit_altitude_m and the Kepler speed √(μ/r), heading
//    along the ground track of an orbit of the given inclination at the fix latitude
//    (sin A = cos i / cos lat: due north/south for a polar orbit), no rotation. There the height
//    term is exactly −tan α·(cos ψ, sin ψ) (tested to 1e-6).
//
// Pass placement (ellipsoid): the orbit's node Ω and argument of latitude u0 at t = 0 are found by
// a 2-D Newton iteration on [elevation(0) − α, d elevation/dt(0)], started from the spherical,
// non-rotating solution: the orbit plane at cross-track angle γ from the fix, cos(α + γ) =
// R·cos α / r, of which there are four (two node longitudes for each sign of the cross-track
// offset), sorted by direction and side. A pass with no such plane is no_such_pass: a polar orbit
// never passes farther from the fix than the pole, so at 75°N α ≥ 23.4°; an inclined orbit near its
// turning latitude offers only two of the four direction/side combinations. Closest approach means
// maximum elevation at the fix (within 2 s of minimum range: the geodetic vertical is not the
// geocentric one). ψ is the geodesic azimuth from the fix to the geodetic subpoint at t = 0.
//
// Measurements: the usable pass is the time around t = 0 where the elevation at the fix exceeds
// elevation_mask_rad (5°), cut to ±max_half_window_s (8 min), whichever is shorter. Count
// boundaries are the times interval_phase_s + k·interval_s inside it (default k·120 s, symmetric
// about t = 0); each count spans two consecutive boundaries. The receiver moves in the local level
// frame at constant velocity: lat(t) = lat0 + (north_m + vn·t)/(M + h0),
// lon(t) = lon0 + (east_m + ve·t)/((N + h0)·cos lat0), height constant (over ±8 min at 10 m/s a
// 5 km rhumb segment, the same kind of straight segment the filter's DR supplies).
#pragma once

#include <Eigen/Dense>
#include <string_view>
#include <vector>

#include "filter/geodesy.hpp"

namespace plans::transit {

enum class Direction { northbound, southbound };  // satellite's latitude rising / falling at t = 0
enum class Side { east, west };  // subpoint at closest approach east/west of the fix
enum class EarthModel { ellipsoid, flat };

struct TransitModel {
  EarthModel earth = EarthModel::ellipsoid;
  bool earth_rotation = true;  // ellipsoid only
  geodesy::Ellipsoid ellipsoid = geodesy::Ellipsoid::wgs84();
  double inclination_rad = 90.0 * geodesy::deg;  // (0, π); 90° = polar
  double orbit_altitude_m = 1075.0e3;            // above the orbit's reference sphere
  double orbit_sphere_radius_m = 6371.0e3;       // mean earth radius
  double mu_m3ps2 = 3.986004418e14;              // earth's gravitational parameter
  double earth_rate_radps = 7.2921159e-5;
  double interval_s = 120.0;      // Doppler count interval
  double interval_phase_s = 0.0;  // count boundaries at phase + k·interval
  double elevation_mask_rad = 5.0 * geodesy::deg;
  double max_half_window_s = 480.0;  // usable pass at most ±8 min
  // Transit receivers rejected very low passes (refraction, few counts) and very high ones (the
  // cross-track position becomes unobservable overhead): passes outside this α range are reported.
  double min_fix_elevation_rad = 10.0 * geodesy::deg;
  double max_fix_elevation_rad = 75.0 * geodesy::deg;
  int min_intervals = 4;  // three unknowns, one redundant count
  // Largest position dilution of precision the solver accepts: √(σn² + σe²) of the fix per metre of
  // count noise, from (JᵀJ)⁻¹. About 4 at α = 45°, 9 at 75°, 14–21 for the short 4-count passes at
  // α = 15–10°; overhead the cross-track position becomes unobservable and it grows like tan α
  // (without rotation; with it the worst is near α = 87.5°, about 180 at 88°).
  double max_position_dop = 50.0;

  double orbit_radius_m() const { return orbit_sphere_radius_m + orbit_altitude_m; }
  double mean_motion_radps() const;  // √(μ/r³)
  double period_s() const;           // 2π/n, about 6 394 s
};

// What the receiver reports about a pass.
struct TransitPass {
  geodesy::Position fix;           // receiver position at closest approach, t = 0
  double max_elevation_rad = 0.0;  // α, (0, π/2)
  Direction direction = Direction::northbound;
  Side side = Side::east;
};

enum class PassStatus {
  usable,
  no_such_pass,  // α impossible at this latitude and inclination (α < 23.4° at 75°N, i = 90°)
  too_low,       // α < min_fix_elevation_rad
  too_high,      // α > max_fix_elevation_rad
  too_few_intervals,  // fewer than min_intervals counts in the usable pass
};
std::string_view name(PassStatus status);

// The reconstructed pass. Positions are in ECEF (ellipsoid model) or in the east-north-up frame of
// the fix's ground point (flat model), m.
class PassGeometry {
 public:
  const TransitPass& pass() const { return pass_; }
  const TransitModel& model() const { return model_; }
  PassStatus status() const { return status_; }
  bool usable() const { return status_ == PassStatus::usable; }

  Eigen::Vector3d satellite_m(double t_s) const;
  Eigen::Vector3d satellite_velocity_mps(double t_s) const;  // in the same (rotating) frame
  Eigen::Vector3d fix_m() const { return fix_m_; }           // the fix position
  Eigen::Vector3d up() const { return up_; }                 // geodetic vertical at the fix
  double elevation_rad(double t_s) const;                    // of the satellite seen from the fix
  double psi_rad() const { return psi_rad_; }  // bearing to the subpoint at t = 0, [0, 2π)
  double window_begin_s() const { return window_begin_s_; }  // usable pass (elevation mask, ±8 min)
  double window_end_s() const { return window_end_s_; }
  const std::vector<double>& boundaries_s() const { return boundaries_s_; }  // count boundaries
  // Ellipsoid model: the orbit's right ascension of the node in the t = 0 frame and argument of
  // latitude at t = 0, rad.
  double node_rad() const { return node_rad_; }
  double arg_latitude0_rad() const { return u0_rad_; }

 private:
  friend PassGeometry reconstruct_pass(const TransitPass&, const TransitModel&);
  TransitPass pass_;
  TransitModel model_;
  PassStatus status_ = PassStatus::no_such_pass;
  Eigen::Vector3d fix_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();
  double node_rad_ = 0, u0_rad_ = 0;
  Eigen::Vector3d flat_start_m_ = Eigen::Vector3d::Zero();  // flat: satellite at t = 0
  Eigen::Vector3d flat_velocity_mps_ = Eigen::Vector3d::Zero();
  double psi_rad_ = 0;
  double window_begin_s_ = 0, window_end_s_ = 0;
  std::vector<double> boundaries_s_;
};

// Reconstructs the pass. Throws std::invalid_argument, naming the field and its value, for α
// outside (0, π/2), a latitude outside (−π/2, π/2), non-finite values or an unusable model
// (interval ≤ 0, inclination outside (0, π), …). A pass that is impossible or unsuitable for a fix
// is not an error: status() says why (and the geometry is still filled in when the pass exists).
PassGeometry reconstruct_pass(const TransitPass& pass, const TransitModel& model = {});

// A receiver trajectory in the pass's local level frame: position at t = 0 offset by (north_m,
// east_m) from the pass's fix, constant height, constant velocity.
struct ReceiverTrack {
  double north_m = 0, east_m = 0;
  double height_m = 0;
  double vn_mps = 0, ve_mps = 0;
};
// The receiver's position at t_s and its partial derivatives (m per m); ∂/∂vn = t·d_north,
// ∂/∂ve = t·d_east.
struct ReceiverPoint {
  Eigen::Vector3d position_m, d_north, d_east, d_height;
};
ReceiverPoint receiver_point(const PassGeometry& geometry, const ReceiverTrack& track, double t_s);
inline Eigen::Vector3d receiver_m(const PassGeometry& geometry, const ReceiverTrack& track,
                                  double t_s) {
  return receiver_point(geometry, track, t_s).position_m;
}

// One integrated Doppler count: ρ(t_end) − ρ(t_begin) + offset·(t_end − t_begin), m. The offset is
// the receiver's frequency offset expressed as a range rate (offset × wavelength), m/s.
struct DopplerCount {
  double t_begin_s = 0, t_end_s = 0;
  double count_m = 0;
};
// Noise-free counts over the pass's boundaries for a receiver moving along `truth`.
std::vector<DopplerCount> simulate_counts(const PassGeometry& geometry, const ReceiverTrack& truth,
                                          double offset_mps);

enum class FixStatus { converged, too_few_counts, ill_conditioned, diverged, not_converged };
std::string_view name(FixStatus status);

struct FixSolution {
  FixStatus status = FixStatus::not_converged;
  double north_m = 0, east_m = 0;  // fix offset from the pass's fix position (local level frame)
  double offset_mps = 0;           // solved frequency offset
  int iterations = 0;
  double rms_residual_m = 0;
  double condition = 0;     // of the column-normalised Jacobian at the solution
  double position_dop = 0;  // √(σn² + σe²) per metre of count noise, see max_position_dop
  // (JᵀJ)⁻¹ for (north_m, east_m, offset_mps): the fix covariance per unit count variance (m²/m²).
  Eigen::Matrix3d unit_covariance = Eigen::Matrix3d::Zero();
  bool converged() const { return status == FixStatus::converged; }
};

struct SolverOptions {
  double start_north_m = 0, start_east_m = 0, start_offset_mps = 0;
  int max_iterations = 30;
  double tolerance_m = 1e-6;      // stop when the position step is below this (the
                                  // rounding of 3 000 km ranges moves the fix by ~1e-8 m)
  double divergence_m = 200.0e3;  // give up when the fix wanders this far from the pass's fix
};

// Gauss–Newton fix from counts, given the supplied height and velocity (held constant over the
// pass). Throws std::invalid_argument for non-finite inputs; too few counts, a poorly conditioned
// geometry or a diverging iteration come back in status (with the last iterate).
FixSolution solve_fix(const PassGeometry& geometry, const std::vector<DopplerCount>& counts,
                      double supplied_height_m, double supplied_vn_mps, double supplied_ve_mps,
                      const SolverOptions& options = {});

// The true motion during the pass (the sensitivities are linearised about it).
struct TrueMotion {
  double vn_mps = 0, ve_mps = 0;
  double offset_mps = 0;
};

// Fix error per supplied-quantity error, sign convention at the top of this file. The values are
// NaN unless ok().
struct TransitSensitivity {
  double north_per_height = 0, east_per_height = 0;  // m/m
  double north_per_vn_s = 0, north_per_ve_s = 0;     // m per m/s
  double east_per_vn_s = 0, east_per_ve_s = 0;
  double psi_rad = 0;  // bearing to the subpoint at closest approach
  double max_elevation_rad = 0;
  int intervals = 0;
  PassStatus pass_status = PassStatus::no_such_pass;
  FixStatus fix_status = FixStatus::not_converged;

  bool ok() const {
    return pass_status == PassStatus::usable && fix_status == FixStatus::converged;
  }
  // Rows (north, east), columns (height, Vn, Ve).
  Eigen::Matrix<double, 2, 3> matrix() const;
};

// Implicit differentiation of the normal equations at the true solution: dx = −(JᵀJ)⁻¹Jᵀ·∂r/∂p.
TransitSensitivity sensitivity(const PassGeometry& geometry, const TrueMotion& truth = {});
TransitSensitivity sensitivity(const TransitPass& pass, const TransitModel& model = {},
                               const TrueMotion& truth = {});
// Central differences of the full solver (solve with each supplied quantity ± step); a cross-check.
TransitSensitivity sensitivity_by_differences(const PassGeometry& geometry,
                                              const TrueMotion& truth = {},
                                              double height_step_m = 1.0,
                                              double velocity_step_mps = 0.05);

// The digest's z5/z6 coefficients (state = true − estimate): H51 = −north_per_height, H61 =
// −east_per_height, h = −(velocity block); see the top of this file.
struct TransitRows {
  double h51 = 0, h61 = 0;
  double h11 = 0, h12 = 0, h21 = 0, h22 = 0;
};
TransitRows filter_rows(const TransitSensitivity& s);

// The report's eq. 19 closed form of the height term in the filter's sign:
// (cos ψ·tan α, sin ψ·tan α) = (H51, H61). Exact for the flat model; the real geometry gives a
// larger magnitude (1.4–2.5×).
struct HeightTerm {
  double north = 0, east = 0;
};
HeightTerm report_eq19(double max_elevation_rad, double psi_rad);

}  // namespace plans::transit
