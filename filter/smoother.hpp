// Fixed-interval Rauch–Tung–Striebel smoothing of what the closed-loop error-state filter did
// (issue 11 item 4, docs/smoother.md).
//
// The filter is closed loop: after its updates the position and scale estimates x̂7, x̂8, x̂6 are
// folded into the dead-reckoning (DR) solution and set to zero, and a DG reset folds x̂5. Each fold
// moves the reference the error state is measured from, so the filter's estimates at two epochs are
// in two different frames. The smoother works per interval between two epochs k and k+1, with what
// the filter itself computed:
//
//   x_k, P_k          the filtered estimate at epoch k, after its fold (frame of the DR at k)
//   Φ_k               the product of every transition applied over the interval (predictions,
//                     mode changes, a heading reinitialisation)
//   x⁻, P⁻            the state just before the interval's first update, in the frame of the DR then
//                     (a fold made between the predictions, as a DG reset is, is already in x⁻: it
//                     is a known input, and RTS with a known input uses the filter's own x⁻)
//   x⁺, P_{k+1}       after the updates, before the final fold (same frame as x⁻)
//   x_{k+1}           after the fold: x⁺ − x_{k+1} is what was folded
//
// and the RTS step, with every quantity in the frame the filter had it in:
//
//   C_k     = P_k Φ_kᵀ (P⁻)⁻¹                     (on the states P⁻ does not pin at zero)
//   x^s_k   = x_k + C_k (x^s_{k+1} + (x⁺ − x_{k+1}) − x⁻)
//   P^s_k   = P_k + C_k (P^s_{k+1} − P⁻) C_kᵀ
//
// The fold adds the same vector to the reference and subtracts it from the estimate, and leaves P
// unchanged, so x^s_{k+1} + (x⁺ − x_{k+1}) is the smoothed estimate in the frame x⁻ was in. The
// smoothed solution at k is the filter's own solution at k moved by x^s_k − x_k.
//
// Late Transit fixes are fused by replay from a checkpoint (filter/late_fix.hpp): the replay
// produces again the intervals after the checkpoint, numbered on from it, and those replace the
// ones first recorded (chains() below). The result is the record of what the filter did in the end.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "filter/ekf.hpp"
#include "filter/nav_state.hpp"

namespace plans::nav {

// The filter's output at an epoch, to which the smoothed correction is applied.
struct EpochSolution {
  double lat_rad = 0, lon_rad = 0, height_m = 0;  // height above mean sea level
  double heading_rad = 0;                         // [0, 2π), +cw from true north
  double speed_mps = 0;
  GyroMode mode = GyroMode::gyrocompass;  // the status' mode (settling included)
  bool operator==(const EpochSolution&) const = default;
};

// One interval of the filter, from epoch sequence − 1 to epoch sequence (a start: epoch 0 of a run,
// where only x, p_post and the solution mean anything).
struct SmootherStep {
  std::int64_t sequence = 0;  // 0 for a start, then 1, 2, … within one run of the navigator
  bool start = false;
  bool updated = false;       // at least one update accepted (else x_post = x_pred, p_post = p_pred)
  double t_start_s = 0, t_s = 0;  // the filter's clock at the two epochs
  StateMatrix phi = StateMatrix::Identity();
  StateVector x_pred = StateVector::Zero();
  StateMatrix p_pred = StateMatrix::Zero();
  StateVector x_post = StateVector::Zero();
  StateMatrix p_post = StateMatrix::Zero();
  StateVector x = StateVector::Zero();  // after the fold
  EpochSolution solution;
  bool operator==(const SmootherStep&) const = default;
};

// Records the intervals as the filter runs. The navigator tells it every operation on the EKF; it
// closes an interval before a transition that follows an update (so that every interval is
// "transitions, then updates"), and before the first transition after each whole multiple of
// interval_s of the filter's clock (the smoothed track's spacing).
class StepRecorder {
 public:
  explicit StepRecorder(double interval_s = 1.0) : interval_s_(interval_s) {}

  // Epoch 0 of a run: the estimate the filter starts from.
  void start(double t_s, const ErrorStateEkf& ekf, const EpochSolution& solution);
  bool started() const { return started_; }
  // True if the interval must be closed at now_s before the next transition.
  bool due(double now_s) const;
  void close(double now_s, const ErrorStateEkf& ekf, const EpochSolution& solution);
  // After a transition x ← A·x (P ← A·P·Aᵀ + Q): A is Φ for a prediction, the identity when only
  // noise was added, the identity with a zero on the diagonal for a state pinned or reinitialised.
  void transition(const StateMatrix& a, const ErrorStateEkf& ekf);
  void updated() { updated_ = updated_ || started_; }
  // After ekf.take(i) returned value: folded into the reference.
  void folded(StateIndex i, double value, const ErrorStateEkf& ekf);

  // The intervals closed since the last call, oldest first.
  std::vector<SmootherStep> take_steps() { return std::exchange(out_, {}); }

 private:
  double interval_s_;
  bool started_ = false;
  bool updated_ = false;
  std::int64_t sequence_ = 0;
  double t_start_s_ = 0;
  StateMatrix phi_ = StateMatrix::Identity();
  StateVector x_pred_ = StateVector::Zero();
  StateMatrix p_pred_ = StateMatrix::Zero();
  StateVector folded_ = StateVector::Zero();  // folded since the first update
  std::vector<SmootherStep> out_;
};

// The chains of intervals in what was stored, in storage order: a later interval with the same or an
// earlier sequence number replaces the ones from that number on (a replay), a start begins a new
// chain, and an interval whose predecessor is missing begins one too (as its own epoch 0).
std::vector<std::vector<SmootherStep>> chains(std::span<const SmootherStep> stored);
// The same as indices into `stored`.
std::vector<std::vector<std::size_t>> chain_indices(std::span<const SmootherStep> stored);

struct SmoothedEpoch {
  double t_s = 0;
  StateVector x_filtered, x_smoothed;  // in the frame of the DR solution at t_s (after the fold)
  StateMatrix p_filtered, p_smoothed;
};

// RTS over one chain (chains()): one epoch per step, the first step being epoch 0.
std::vector<SmoothedEpoch> smooth(std::span<const SmootherStep> chain);
// The same over the chain stored[indices[0]], stored[indices[1]], … (chain_indices), without a copy.
std::vector<SmoothedEpoch> smooth(std::span<const SmootherStep> stored, std::span<const std::size_t> indices);

// The filter's solution at an epoch moved by the smoothed correction x_smoothed − x_filtered
// (position by x7, x8 on the ellipsoid, heading by x5, speed by x6).
EpochSolution smoothed_solution(const EpochSolution& filtered, const SmoothedEpoch& e);

}  // namespace plans::nav
