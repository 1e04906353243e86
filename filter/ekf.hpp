// The PLANS error-state extended Kalman filter core (report §6.2–6.4): propagation with the report's
// transition matrix PHI (eq. 25–27) and process noise Q_i = M_i(1 − e^{−2dt/T_i}) (eq. 29), and scalar
// measurement updates in Joseph form with a χ² innovation gate. Which measurement, how its H row and
// noise are formed, and the closed-loop feedback into the DR solution live above this class.
#pragma once

#include "filter/nav_state.hpp"

namespace plans::nav {

// A first-order Gauss–Markov process: correlation time and steady-state variance (the report's T_i, M_i).
struct Markov {
  double tau_s = 3600.0;
  double variance = 0.0;
};

// Process-noise model of the states (report eq. 28–30). M in the state's unit squared. The defaults
// and where each comes from are in docs/filter-tuning.md; the navigator replaces M1 (map), M3
// (declination) and M5 (gyrocompass) with their position-dependent values as it goes.
struct ProcessModel {
  Markov map_height{6000.0, 50.0 * 50.0};            // x1: ~60 km map resolution at 10 m/s
  Markov baro_height{302400.0, 100.0 * 100.0};       // x2: weather, half a week
  Markov mag_heading{3600.0, 0.02 * 0.02};           // x3: hourly field variation
  Markov gyro_drift{36000.0, 4.848e-6 * 4.848e-6};   // x4: 1°/h
  Markov gyro_heading{43200.0, 0.0175 * 0.0175};     // x5 in GC mode: 1°/cos(lat), 12 h
  Markov speed_factor{3600.0, 0.01 * 0.01};          // x6: ~1 % of distance
  double position_walk_m2_per_s = 0.0;               // white noise on x7, x8
};

// The DR motion over the step: odometer speed S (m/s, ≥ 0 or negative in reverse) and DR heading θ
// (rad, +cw from true north), the quantities PHI75…PHI86 depend on.
struct DrMotion {
  double speed_mps = 0.0;
  double heading_rad = 0.0;
};

struct UpdateOutcome {
  bool accepted = false;
  double innovation = 0.0;           // z − H·x
  double innovation_variance = 0.0;  // H·P·Hᵀ + R
  double test_ratio = 0.0;           // innovation² / (gate² · innovation_variance); > 1 is rejected
};

class ErrorStateEkf {
 public:
  // mode must be gyrocompass or directional (settling and off propagate as gyrocompass: the heading
  // states are simply not measured). In GC mode x4 is pinned: x4 = 0 with zero variance and covariance.
  ErrorStateEkf(GyroMode mode, const StateVector& x0, const StateMatrix& p0);

  const StateVector& x() const { return x_; }
  const StateMatrix& P() const { return p_; }
  GyroMode mode() const { return mode_; }
  bool drift_state_active() const { return mode_ == GyroMode::directional; }

  // PHI over dt_s (eq. 25–27) at the current estimate of x5.
  StateMatrix transition(double dt_s, const DrMotion& motion, const ProcessModel& model) const;
  // The diagonal of Q over dt_s (eq. 29).
  StateVector process_noise(double dt_s, const ProcessModel& model) const;

  // x ← PHI·x, P ← PHI·P·PHIᵀ + Q. dt_s ≥ 0. Returns the PHI it used (for the smoother's record).
  StateMatrix predict(double dt_s, const DrMotion& motion, const ProcessModel& model);

  // One scalar measurement z = H·x + v, var(v) = r > 0. Rejected (state untouched) when the innovation
  // fails the gate: innovation² > gate_sigma² · (H·P·Hᵀ + R). gate_sigma ≤ 0 disables the gate.
  UpdateOutcome update(double z, const MeasurementRow& h, double r, double gate_sigma);

  // Switch gyro mode. Entering DG unpins x4 with variance drift_variance; leaving it pins x4 at 0.
  void set_mode(GyroMode mode, double drift_variance);

  // Closed loop: return the estimate of state i and set it to zero, for the caller to fold into the DR
  // solution (position, heading adjustment, odometer scale). The covariance is unchanged: the error of
  // the corrected solution is what the state's variance already describes.
  double take(StateIndex i);

  // Start state i afresh: estimate 0, the given variance, no correlation with the others (used when
  // the heading adjustment is first set from the magnetic heading).
  void reinitialise(StateIndex i, double variance);

  // Add white process noise to the position states (odometer-invalid mode: the vehicle may move).
  void add_position_noise(double variance_m2);

 private:
  void pin_drift();

  GyroMode mode_;
  StateVector x_;
  StateMatrix p_;
};

}  // namespace plans::nav
