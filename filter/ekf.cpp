#include "filter/ekf.hpp"

#include <cassert>
#include <cmath>

namespace plans::nav {
namespace {

double decay(double dt, const Markov& m) { return std::exp(-dt / m.tau_s); }
double markov_q(double dt, const Markov& m) { return m.variance * (1.0 - std::exp(-2.0 * dt / m.tau_s)); }

}  // namespace

ErrorStateEkf::ErrorStateEkf(GyroMode mode, const StateVector& x0, const StateMatrix& p0)
    : mode_(mode), x_(x0), p_(0.5 * (p0 + p0.transpose())) {
  if (!drift_state_active()) pin_drift();
}

void ErrorStateEkf::pin_drift() {
  x_(kGyroDrift) = 0.0;
  p_.row(kGyroDrift).setZero();
  p_.col(kGyroDrift).setZero();
}

StateMatrix ErrorStateEkf::transition(double dt, const DrMotion& m, const ProcessModel& model) const {
  StateMatrix phi = StateMatrix::Identity();
  phi(kMapHeight, kMapHeight) = decay(dt, model.map_height);
  phi(kBaroHeight, kBaroHeight) = decay(dt, model.baro_height);
  phi(kMagHeading, kMagHeading) = decay(dt, model.mag_heading);
  phi(kSpeedFactor, kSpeedFactor) = decay(dt, model.speed_factor);
  if (drift_state_active()) {
    const double e4 = decay(dt, model.gyro_drift);
    phi(kGyroDrift, kGyroDrift) = e4;
    phi(kGyroHeading, kGyroDrift) = model.gyro_drift.tau_s * (1.0 - e4);
    phi(kGyroHeading, kGyroHeading) = 1.0;
  } else {
    phi(kGyroDrift, kGyroDrift) = 0.0;
    phi(kGyroHeading, kGyroHeading) = decay(dt, model.gyro_heading);
  }
  // eq. 26: the secant form, so that PHI·x is the exact position-error growth
  // dt·S·[(1 + x6)·cos(θ + x5) − cos θ] to second order in x5.
  const double x5 = x_(kGyroHeading);
  const double ds = dt * m.speed_mps;
  phi(kNorth, kGyroHeading) = -ds * std::sin(m.heading_rad + x5 / 2);
  phi(kNorth, kSpeedFactor) = ds * std::cos(m.heading_rad + x5);
  phi(kEast, kGyroHeading) = ds * std::cos(m.heading_rad + x5 / 2);
  phi(kEast, kSpeedFactor) = ds * std::sin(m.heading_rad + x5);
  return phi;
}

StateVector ErrorStateEkf::process_noise(double dt, const ProcessModel& model) const {
  StateVector q = StateVector::Zero();
  q(kMapHeight) = markov_q(dt, model.map_height);
  q(kBaroHeight) = markov_q(dt, model.baro_height);
  q(kMagHeading) = markov_q(dt, model.mag_heading);
  if (drift_state_active()) {
    q(kGyroDrift) = markov_q(dt, model.gyro_drift);
  } else {
    q(kGyroHeading) = markov_q(dt, model.gyro_heading);
  }
  q(kSpeedFactor) = markov_q(dt, model.speed_factor);
  q(kNorth) = q(kEast) = model.position_walk_m2_per_s * dt;
  return q;
}

StateMatrix ErrorStateEkf::predict(double dt, const DrMotion& motion, const ProcessModel& model) {
  assert(dt >= 0.0);
  const StateMatrix phi = transition(dt, motion, model);
  x_ = phi * x_;
  p_ = phi * p_ * phi.transpose();
  p_.diagonal() += process_noise(dt, model);
  p_ = 0.5 * (p_ + p_.transpose());
  return phi;
}

UpdateOutcome ErrorStateEkf::update(double z, const MeasurementRow& h, double r, double gate_sigma) {
  assert(r > 0.0);
  UpdateOutcome out;
  const Eigen::Matrix<double, kStates, 1> ph = p_ * h.transpose();
  out.innovation = z - h.dot(x_);
  out.innovation_variance = h.dot(ph) + r;
  out.test_ratio = gate_sigma > 0.0
                       ? out.innovation * out.innovation / (gate_sigma * gate_sigma * out.innovation_variance)
                       : 0.0;
  if (out.test_ratio > 1.0) return out;
  const StateVector k = ph / out.innovation_variance;
  x_ += k * out.innovation;
  // Joseph form: P ← (I − K·H)·P·(I − K·H)ᵀ + K·R·Kᵀ, symmetric and positive semi-definite by
  // construction even when K is not exactly optimal.
  const StateMatrix a = StateMatrix::Identity() - k * h;
  p_ = a * p_ * a.transpose() + (r * k) * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose());
  if (!drift_state_active()) pin_drift();
  out.accepted = true;
  return out;
}

void ErrorStateEkf::set_mode(GyroMode mode, double drift_variance) {
  const bool was_dg = drift_state_active();
  mode_ = mode;
  if (drift_state_active() && !was_dg) {
    x_(kGyroDrift) = 0.0;
    p_(kGyroDrift, kGyroDrift) = drift_variance;
  } else if (!drift_state_active()) {
    pin_drift();
  }
}

double ErrorStateEkf::take(StateIndex i) {
  const double v = x_(i);
  x_(i) = 0.0;
  return v;
}

void ErrorStateEkf::reinitialise(StateIndex i, double variance) {
  x_(i) = 0.0;
  p_.row(i).setZero();
  p_.col(i).setZero();
  p_(i, i) = variance;
}

void ErrorStateEkf::add_position_noise(double variance_m2) {
  p_(kNorth, kNorth) += variance_m2;
  p_(kEast, kEast) += variance_m2;
}

}  // namespace plans::nav
