// The Doppler fix (Gauss–Newton on north, east and the frequency offset) and its sensitivity to the
// supplied height and velocity.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "filter/transit.hpp"
#include "filter/transit_detail.hpp"

namespace plans::transit {

using detail::bad;

std::string_view name(FixStatus status) {
  switch (status) {
    case FixStatus::converged:
      return "converged";
    case FixStatus::too_few_counts:
      return "too_few_counts";
    case FixStatus::ill_conditioned:
      return "ill_conditioned";
    case FixStatus::diverged:
      return "diverged";
    case FixStatus::not_converged:
      return "not_converged";
  }
  return "?";
}

namespace {


// Model counts and their Jacobians: columns of jac_x (north_m, east_m, offset_mps), of jac_p
// (height_m, vn_mps, ve_mps).
struct Linearised {
  Eigen::VectorXd model;
  Eigen::MatrixXd jac_x, jac_p;
};

struct RangePoint {
  double range_m;
  Eigen::Vector3d d_pos;  // ∂ρ/∂(north, east, height)
};

RangePoint range_at(const PassGeometry& g, const ReceiverTrack& track, double t) {
  const ReceiverPoint p = receiver_point(g, track, t);
  const Eigen::Vector3d los = g.satellite_m(t) - p.position_m;
  const double rho = los.norm();
  const Eigen::Vector3d l = los / rho;
  return {rho, {-l.dot(p.d_north), -l.dot(p.d_east), -l.dot(p.d_height)}};
}

Linearised linearise(const PassGeometry& g, const std::vector<DopplerCount>& counts,
                     const ReceiverTrack& track, double offset_mps) {
  const auto k = static_cast<Eigen::Index>(counts.size());
  Linearised lin{Eigen::VectorXd(k), Eigen::MatrixXd(k, 3), Eigen::MatrixXd(k, 3)};
  for (Eigen::Index i = 0; i < k; ++i) {
    const auto& c = counts[static_cast<std::size_t>(i)];
    const RangePoint b = range_at(g, track, c.t_begin_s), e = range_at(g, track, c.t_end_s);
    const double dt = c.t_end_s - c.t_begin_s;
    lin.model(i) = e.range_m - b.range_m + offset_mps * dt;
    lin.jac_x.row(i) << e.d_pos(0) - b.d_pos(0), e.d_pos(1) - b.d_pos(1), dt;
    lin.jac_p.row(i) << e.d_pos(2) - b.d_pos(2), c.t_end_s * e.d_pos(0) - c.t_begin_s * b.d_pos(0),
        c.t_end_s * e.d_pos(1) - c.t_begin_s * b.d_pos(1);
  }
  return lin;
}

Eigen::VectorXd measured(const std::vector<DopplerCount>& counts) {
  Eigen::VectorXd m(static_cast<Eigen::Index>(counts.size()));
  for (std::size_t i = 0; i < counts.size(); ++i)
    m(static_cast<Eigen::Index>(i)) = counts[i].count_m;
  return m;
}

// Least squares through the column-normalised Jacobian (the offset column is ~100 s, the position
// columns ~0.1–1), which keeps the SVD accurate whatever the units.
struct ScaledLsq {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd;
  Eigen::Vector3d scale;
  double condition;
  Eigen::Matrix3d covariance;  // (JᵀJ)⁻¹
  double position_dop;
  explicit ScaledLsq(const Eigen::MatrixXd& jac) : scale(jac.colwise().norm().transpose()) {
    for (int j = 0; j < 3; ++j) {
      if (!(scale(j) > 0)) scale(j) = 1.0;
    }
    svd.compute(jac * scale.cwiseInverse().asDiagonal(), Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::Vector3d s = svd.singularValues();
    constexpr double inf = std::numeric_limits<double>::infinity();
    condition = s(2) > 0 ? s(0) / s(2) : inf;
    if (s(2) > 0) {
      const Eigen::Matrix3d w = scale.cwiseInverse().asDiagonal() * svd.matrixV();
      covariance = w * s.cwiseAbs2().cwiseInverse().asDiagonal() * w.transpose();
      position_dop = std::sqrt(covariance(0, 0) + covariance(1, 1));
    } else {
      covariance.setConstant(inf);
      position_dop = inf;
    }
  }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const {
    return scale.cwiseInverse().asDiagonal() * svd.solve(rhs);
  }
};

TransitSensitivity unusable(const PassGeometry& g) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  TransitSensitivity s;
  s.north_per_height = s.east_per_height = nan;
  s.north_per_vn_s = s.north_per_ve_s = s.east_per_vn_s = s.east_per_ve_s = nan;
  s.psi_rad = g.psi_rad();
  s.max_elevation_rad = g.pass().max_elevation_rad;
  s.intervals = std::max(0, static_cast<int>(g.boundaries_s().size()) - 1);
  s.pass_status = g.status();
  return s;
}

ReceiverTrack true_track(const PassGeometry& g, const TrueMotion& truth) {
  return {0.0, 0.0, g.pass().fix.height_m, truth.vn_mps, truth.ve_mps};
}

void validate_truth(const TrueMotion& t) {
  if (!std::isfinite(t.vn_mps)) bad("TrueMotion.vn_mps", t.vn_mps, "finite");
  if (!std::isfinite(t.ve_mps)) bad("TrueMotion.ve_mps", t.ve_mps, "finite");
  if (!std::isfinite(t.offset_mps)) bad("TrueMotion.offset_mps", t.offset_mps, "finite");
}

}  // namespace

std::vector<DopplerCount> simulate_counts(const PassGeometry& g, const ReceiverTrack& truth,
                                          double offset_mps) {
  std::vector<DopplerCount> counts;
  const auto& tb = g.boundaries_s();
  for (std::size_t i = 0; i + 1 < tb.size(); ++i) {
    const double rho_b = (g.satellite_m(tb[i]) - receiver_m(g, truth, tb[i])).norm();
    const double rho_e = (g.satellite_m(tb[i + 1]) - receiver_m(g, truth, tb[i + 1])).norm();
    counts.push_back({tb[i], tb[i + 1], rho_e - rho_b + offset_mps * (tb[i + 1] - tb[i])});
  }
  return counts;
}

FixSolution solve_fix(const PassGeometry& g, const std::vector<DopplerCount>& counts,
                      double supplied_height_m, double supplied_vn_mps, double supplied_ve_mps,
                      const SolverOptions& opt) {
  if (!std::isfinite(supplied_height_m)) bad("supplied_height_m", supplied_height_m, "finite");
  if (!std::isfinite(supplied_vn_mps)) bad("supplied_vn_mps", supplied_vn_mps, "finite");
  if (!std::isfinite(supplied_ve_mps)) bad("supplied_ve_mps", supplied_ve_mps, "finite");
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const auto& c = counts[i];
    const std::string at = "counts[" + std::to_string(i) + "]";
    if (!std::isfinite(c.count_m)) bad(at + ".count_m", c.count_m, "finite");
    if (!std::isfinite(c.t_begin_s)) bad(at + ".t_begin_s", c.t_begin_s, "finite");
    if (!(c.t_end_s > c.t_begin_s)) bad(at + ".t_end_s", c.t_end_s, "> t_begin_s, finite");
  }
  if (!std::isfinite(opt.start_north_m + opt.start_east_m + opt.start_offset_mps)) {
    bad("SolverOptions.start_*", opt.start_north_m + opt.start_east_m + opt.start_offset_mps,
        "finite");
  }

  FixSolution sol;
  sol.north_m = opt.start_north_m;
  sol.east_m = opt.start_east_m;
  sol.offset_mps = opt.start_offset_mps;
  if (counts.size() < 3) {
    sol.status = FixStatus::too_few_counts;
    return sol;
  }
  const Eigen::VectorXd m = measured(counts);
  auto track = [&](const FixSolution& s) {
    return ReceiverTrack{s.north_m, s.east_m, supplied_height_m, supplied_vn_mps, supplied_ve_mps};
  };
  auto cost = [&](const FixSolution& s) {
    return (linearise(g, counts, track(s), s.offset_mps).model - m).squaredNorm();
  };

  sol.status = FixStatus::not_converged;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    const Linearised lin = linearise(g, counts, track(sol), sol.offset_mps);
    const Eigen::VectorXd r = lin.model - m;
    const ScaledLsq lsq(lin.jac_x);
    sol.condition = lsq.condition;
    sol.position_dop = lsq.position_dop;
    if (!(lsq.position_dop <= g.model().max_position_dop)) {
      sol.status = FixStatus::ill_conditioned;
      break;
    }
    Eigen::Vector3d dx = lsq.solve(-r);
    // Halve a step that makes the fit worse (far from the solution); near it the full step is
    // taken.
    const double c0 = r.squaredNorm();
    FixSolution trial = sol;
    for (int halvings = 0; halvings <= 8; ++halvings, dx *= 0.5) {
      trial = sol;
      trial.north_m += dx(0);
      trial.east_m += dx(1);
      trial.offset_mps += dx(2);
      if (cost(trial) <= c0 || std::hypot(dx(0), dx(1)) < 1e-3) break;
    }
    sol.north_m = trial.north_m;
    sol.east_m = trial.east_m;
    sol.offset_mps = trial.offset_mps;
    sol.iterations = it;
    if (!(std::hypot(sol.north_m, sol.east_m) < opt.divergence_m)) {
      sol.status = FixStatus::diverged;
      break;
    }
    if (std::hypot(dx(0), dx(1)) < opt.tolerance_m) {
      sol.status = FixStatus::converged;
      break;
    }
  }
  const Linearised lin = linearise(g, counts, track(sol), sol.offset_mps);
  sol.rms_residual_m =
      std::sqrt((lin.model - m).squaredNorm() / static_cast<double>(counts.size()));
  const ScaledLsq lsq(lin.jac_x);
  sol.condition = lsq.condition;
  sol.position_dop = lsq.position_dop;
  sol.unit_covariance = lsq.covariance;
  if (sol.status == FixStatus::converged && !(lsq.position_dop <= g.model().max_position_dop)) {
    sol.status = FixStatus::ill_conditioned;
  }
  return sol;
}

Eigen::Matrix<double, 2, 3> TransitSensitivity::matrix() const {
  Eigen::Matrix<double, 2, 3> h;
  h << north_per_height, north_per_vn_s, north_per_ve_s, east_per_height, east_per_vn_s,
      east_per_ve_s;
  return h;
}

namespace {

// The receiver's true track over the pass, its noise-free counts, and a solver started at the true
// frequency offset: the point at which both sensitivities differentiate the solution.
struct NoiseFreePass {
  ReceiverTrack track;
  std::vector<DopplerCount> counts;
  SolverOptions options;
};
NoiseFreePass noise_free_pass(const PassGeometry& g, const TrueMotion& truth) {
  NoiseFreePass p;
  p.track = true_track(g, truth);
  p.counts = simulate_counts(g, p.track, truth.offset_mps);
  p.options.start_offset_mps = truth.offset_mps;
  return p;
}

// s with its six derivatives from the 2×3 matrix d(north, east)/d(height, vn, ve).
TransitSensitivity with_derivative(TransitSensitivity s, const Eigen::Ref<const Eigen::MatrixXd>& d) {
  s.north_per_height = d(0, 0);
  s.north_per_vn_s = d(0, 1);
  s.north_per_ve_s = d(0, 2);
  s.east_per_height = d(1, 0);
  s.east_per_vn_s = d(1, 1);
  s.east_per_ve_s = d(1, 2);
  return s;
}

}  // namespace

TransitSensitivity sensitivity(const PassGeometry& g, const TrueMotion& truth) {
  validate_truth(truth);
  TransitSensitivity s = unusable(g);
  if (!g.usable()) return s;
  const auto [tr, counts, opt] = noise_free_pass(g, truth);
  const FixSolution sol = solve_fix(g, counts, tr.height_m, tr.vn_mps, tr.ve_mps, opt);
  s.fix_status = sol.status;
  if (!sol.converged()) return s;
  // At the zero-residual solution the second-order term of the normal equations vanishes, so
  // dx/dp = −J⁺·∂r/∂p is the exact derivative of the least-squares solution.
  const Linearised lin = linearise(g, counts, tr, truth.offset_mps);
  const Eigen::MatrixXd dx = -ScaledLsq(lin.jac_x).solve(lin.jac_p);
  return with_derivative(s, dx);
}

TransitSensitivity sensitivity(const TransitPass& pass, const TransitModel& model,
                               const TrueMotion& truth) {
  return sensitivity(reconstruct_pass(pass, model), truth);
}

TransitSensitivity sensitivity_by_differences(const PassGeometry& g, const TrueMotion& truth,
                                              double height_step_m, double velocity_step_mps) {
  validate_truth(truth);
  if (!(height_step_m > 0) || !std::isfinite(height_step_m)) {
    bad("height_step_m", height_step_m, "> 0, finite");
  }
  if (!(velocity_step_mps > 0) || !std::isfinite(velocity_step_mps)) {
    bad("velocity_step_mps", velocity_step_mps, "> 0, finite");
  }
  TransitSensitivity s = unusable(g);
  if (!g.usable()) return s;
  const auto [tr, counts, opt] = noise_free_pass(g, truth);
  Eigen::Matrix<double, 2, 3> d;
  s.fix_status = FixStatus::converged;
  for (int j = 0; j < 3; ++j) {
    const double step = j == 0 ? height_step_m : velocity_step_mps;
    Eigen::Vector2d side[2];
    for (int k = 0; k < 2; ++k) {
      const double sgn = k == 0 ? 1.0 : -1.0;
      const FixSolution sol = solve_fix(g, counts, tr.height_m + (j == 0 ? sgn * step : 0.0),
                                        tr.vn_mps + (j == 1 ? sgn * step : 0.0),
                                        tr.ve_mps + (j == 2 ? sgn * step : 0.0), opt);
      if (!sol.converged()) s.fix_status = sol.status;
      side[k] = {sol.north_m, sol.east_m};
    }
    d.col(j) = (side[0] - side[1]) / (2.0 * step);
  }
  if (s.fix_status != FixStatus::converged) return s;
  return with_derivative(s, d);
}

TransitRows filter_rows(const TransitSensitivity& s) {
  return {-s.north_per_height, -s.east_per_height, -s.north_per_vn_s,
          -s.north_per_ve_s,   -s.east_per_vn_s,   -s.east_per_ve_s};
}

HeightTerm report_eq19(double max_elevation_rad, double psi_rad) {
  if (!(std::isfinite(max_elevation_rad) && max_elevation_rad > 0 &&
        max_elevation_rad < geodesy::pi / 2)) {
    bad("max_elevation_rad", max_elevation_rad, "in (0, pi/2)");
  }
  if (!std::isfinite(psi_rad)) bad("psi_rad", psi_rad, "finite");
  const double t = std::tan(max_elevation_rad);
  return {std::cos(psi_rad) * t, std::sin(psi_rad) * t};
}

}  // namespace plans::transit
