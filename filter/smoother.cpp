#include "filter/smoother.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <utility>

#include "filter/geodesy.hpp"

namespace plans::nav {

namespace {

double wrap_two_pi(double a) {
  const double w = std::fmod(a, 2.0 * geodesy::pi);
  return w < 0 ? w + 2.0 * geodesy::pi : w;
}

// C = P·Φᵀ·(P⁻)⁻¹ on the states P⁻ does not pin at zero (a pinned state, x4 in gyrocompass mode, has
// a zero row and column in P⁻ and so in Φ·P: its column of C is zero). The solve is made on P⁻
// scaled to unit diagonal, since the states' variances span twenty orders of magnitude.
StateMatrix gain(const StateMatrix& p, const StateMatrix& phi, const StateMatrix& p_pred) {
  int active[kStates];
  int n = 0;
  for (int i = 0; i < kStates; ++i) {
    if (p_pred(i, i) > 0.0) active[n++] = i;
  }
  StateMatrix c = StateMatrix::Zero();
  if (n == 0) return c;
  const StateMatrix phi_p = phi * p;  // rows: the predicted states; (P·Φᵀ)ᵀ
  Eigen::MatrixXd m(n, n), rhs(n, kStates);
  Eigen::VectorXd d(n);
  for (int a = 0; a < n; ++a) d(a) = 1.0 / std::sqrt(p_pred(active[a], active[a]));
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) m(a, b) = d(a) * p_pred(active[a], active[b]) * d(b);
    for (int j = 0; j < kStates; ++j) rhs(a, j) = d(a) * phi_p(active[a], j);
  }
  const Eigen::MatrixXd ct = m.ldlt().solve(rhs);  // rows a: (D·Cᵀ) for the active states
  for (int a = 0; a < n; ++a) {
    for (int j = 0; j < kStates; ++j) c(j, active[a]) = d(a) * ct(a, j);
  }
  return c;
}

}  // namespace

void StepRecorder::start(double t_s, const ErrorStateEkf& ekf, const EpochSolution& solution) {
  started_ = true;
  sequence_ = 0;
  SmootherStep s;
  s.sequence = sequence_++;
  s.start = true;
  s.t_start_s = s.t_s = t_s;
  s.x_pred = s.x_post = s.x = ekf.x();
  s.p_pred = s.p_post = ekf.P();
  s.solution = solution;
  out_.push_back(s);
  t_start_s_ = t_s;
  updated_ = false;
  phi_.setIdentity();
  x_pred_ = ekf.x();
  p_pred_ = ekf.P();
  folded_.setZero();
}

bool StepRecorder::due(double now_s) const {
  if (!started_) return false;
  if (updated_) return true;
  return interval_s_ > 0 && now_s > t_start_s_ &&
         std::floor(now_s / interval_s_) > std::floor(t_start_s_ / interval_s_);
}

void StepRecorder::close(double now_s, const ErrorStateEkf& ekf, const EpochSolution& solution) {
  if (!started_) return;
  SmootherStep s;
  s.sequence = sequence_++;
  s.updated = updated_;
  s.t_start_s = t_start_s_;
  s.t_s = now_s;
  s.phi = phi_;
  s.x_pred = x_pred_;
  s.p_pred = p_pred_;
  s.x = ekf.x();
  s.x_post = updated_ ? StateVector(ekf.x() + folded_) : x_pred_;
  s.p_post = updated_ ? ekf.P() : p_pred_;
  s.solution = solution;
  out_.push_back(s);
  t_start_s_ = now_s;
  updated_ = false;
  phi_.setIdentity();
  x_pred_ = ekf.x();
  p_pred_ = ekf.P();
  folded_.setZero();
}

void StepRecorder::transition(const StateMatrix& a, const ErrorStateEkf& ekf) {
  if (!started_) return;
  phi_ = a * phi_;
  x_pred_ = ekf.x();
  p_pred_ = ekf.P();
}

void StepRecorder::folded(StateIndex i, double value, const ErrorStateEkf& ekf) {
  if (!started_) return;
  if (updated_) {
    folded_(i) += value;
  } else {
    x_pred_ = ekf.x();  // a known input between the transitions: x⁻ is the filter's own
  }
}

std::vector<std::vector<std::size_t>> chain_indices(std::span<const SmootherStep> stored) {
  std::vector<std::vector<std::size_t>> out;
  for (std::size_t i = 0; i < stored.size(); ++i) {
    const SmootherStep& s = stored[i];
    if (!s.start && !out.empty()) {
      auto& chain = out.back();
      while (!chain.empty() && stored[chain.back()].sequence >= s.sequence) chain.pop_back();
      if (!chain.empty() && stored[chain.back()].sequence == s.sequence - 1) {
        chain.push_back(i);
        continue;
      }
      if (chain.empty()) out.pop_back();
    }
    out.push_back({i});  // a start, or an interval without its predecessor: its own epoch 0
  }
  return out;
}

std::vector<std::vector<SmootherStep>> chains(std::span<const SmootherStep> stored) {
  std::vector<std::vector<SmootherStep>> out;
  for (const auto& indices : chain_indices(stored)) {
    auto& chain = out.emplace_back();
    chain.reserve(indices.size());
    for (const std::size_t i : indices) chain.push_back(stored[i]);
  }
  return out;
}

std::vector<SmoothedEpoch> smooth(std::span<const SmootherStep> chain) {
  std::vector<std::size_t> indices(chain.size());
  for (std::size_t k = 0; k < indices.size(); ++k) indices[k] = k;
  return smooth(chain, indices);
}

std::vector<SmoothedEpoch> smooth(std::span<const SmootherStep> stored, std::span<const std::size_t> indices) {
  std::vector<SmoothedEpoch> out(indices.size());
  if (indices.empty()) return out;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const SmootherStep& s = stored[indices[k]];
    out[k].t_s = s.t_s;
    out[k].x_filtered = s.x;
    out[k].p_filtered = s.p_post;
  }
  out.back().x_smoothed = out.back().x_filtered;
  out.back().p_smoothed = out.back().p_filtered;
  for (std::size_t k = indices.size() - 1; k-- > 0;) {
    const SmootherStep& next = stored[indices[k + 1]];
    const SmoothedEpoch& later = out[k + 1];
    SmoothedEpoch& e = out[k];
    const StateMatrix c = gain(e.p_filtered, next.phi, next.p_pred);
    const StateVector d = later.x_smoothed + (next.x_post - next.x) - next.x_pred;
    e.x_smoothed = e.x_filtered + c * d;
    const StateMatrix p = e.p_filtered + c * (later.p_smoothed - next.p_pred) * c.transpose();
    e.p_smoothed = 0.5 * (p + p.transpose());
  }
  return out;
}

EpochSolution smoothed_solution(const EpochSolution& f, const SmoothedEpoch& e) {
  const StateVector d = e.x_smoothed - e.x_filtered;
  EpochSolution s = f;
  const geodesy::Position p = geodesy::dr_step(geodesy::Ellipsoid::wgs84(), {f.lat_rad, f.lon_rad, f.height_m},
                                               d(kNorth), d(kEast), 1.0);
  s.lat_rad = p.lat_rad;
  s.lon_rad = p.lon_rad;
  s.heading_rad = wrap_two_pi(f.heading_rad + d(kGyroHeading));
  const double scale = 1.0 + e.x_filtered(kSpeedFactor);
  s.speed_mps = scale != 0.0 ? f.speed_mps * (1.0 + e.x_smoothed(kSpeedFactor)) / scale : f.speed_mps;
  return s;
}

}  // namespace plans::nav
