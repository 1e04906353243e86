// A synthetic drive for the navigator tests: a truth trajectory and sensors made from it with known
// errors, fed to a Navigator at 4 Hz.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>

#include "filter/gridref.hpp"
#include "filter/navigator.hpp"
#include "sim/random.hpp"

namespace plans::nav::synthetic {

using geodesy::deg;
using geodesy::pi;

using sim::Gaussian;
using sim::GaussMarkov;

// A vehicle driving a constant true heading and speed, with an odometer of known scale error and a gyro
// of known heading error and drift; it feeds a Navigator at 4 Hz.
struct Drive {
  NavigatorConfig config;
  geodesy::Position truth;
  double heading_rad;
  double speed_mps;
  double gyro_error_rad = 0;        // x5 = true − gyro at t = 0
  double gyro_drift_rad_per_s = 0;  // gyro output drifts +cw at this rate
  double odometer_over_read = 0;    // odometer distance = true · (1 + this)
  double t = 0;
  double pulse_carry = 0;
  std::uint32_t pulses = 0;
  std::uint16_t sensor_ms = 0;
  Navigator nav;

  Drive(NavigatorConfig c, geodesy::Position start, double heading, double speed, GyroMode mode)
      : config(with_mode(c, mode)), truth(start), heading_rad(heading), speed_mps(speed),
        nav(config, start, 0.0, nullptr, nullptr) {}

  static NavigatorConfig with_mode(NavigatorConfig c, GyroMode mode) {
    c.initial_mode = mode;
    return c;
  }
  double gyro_heading() const { return heading_rad - gyro_error_rad + gyro_drift_rad_per_s * t; }

  void step() {
    const double dt = 0.25;
    t += dt;
    truth = geodesy::dr_step(config.dr.ellipsoid, truth, speed_mps * std::cos(heading_rad),
                             speed_mps * std::sin(heading_rad), dt);
    pulse_carry += speed_mps * dt * (1 + odometer_over_read) / config.dr.metres_per_pulse;
    const auto whole = static_cast<std::uint32_t>(pulse_carry);
    pulse_carry -= whole;
    pulses += whole;
    sensor_ms = static_cast<std::uint16_t>(sensor_ms + 250);
    nav.on_gyro(t, gyro_heading(), config.initial_mode);
    nav.on_odometer(t, {pulses, sensor_ms});
  }
  void run(double seconds, const std::function<void()>& every_30s = {}) {
    const int steps = static_cast<int>(seconds / 0.25);
    for (int i = 0; i < steps; ++i) {
      step();
      if (every_30s && static_cast<int>(std::round(t * 4)) % 120 == 0) every_30s();
    }
  }
  double heading_error_deg() const {
    return std::remainder(heading_rad - nav.solution().heading_rad, 2 * pi) / deg;
  }
  double position_error_m() const {
    const auto s = nav.solution().position;
    return gridref::geodesic_inverse(truth.lat_rad / deg, truth.lon_rad / deg, s.lat_rad / deg,
                                     s.lon_rad / deg).distance_m;
  }
};

// Random gyro and odometer errors drawn from the navigator's own initial covariance and process model
// (NavigatorConfig, ekf.hpp), for Monte Carlo consistency tests. Call before_step() before every
// Drive::step(): it sets gyro_error_rad and odometer_over_read for that step.
//  - GC mode: x5 is the Gauss–Markov gyrocompass error, τ = T5, M5 = (gyrocompass_error/cos lat)²
//    (the navigator's scaling, same 0.05 floor on cos lat), starting from N(0, initial_heading²).
//  - DG mode: x4 is Gauss–Markov (T4, M4) from N(0, initial_drift²) and x5 integrates it with the
//    filter's PHI54 = T4(1 − e^{−dt/T4}), from N(0, initial_heading²); no heading white noise.
//  - Odometer: x6, the error of the odometer scale the navigator is using NOW (nominal at the start,
//    then corrected by every fed-back x̂6), is Gauss–Markov (T6, M6) from N(0, initial_scale²): the
//    process the closed-loop filter models. (A raw odometer error that is Markov about the nominal
//    scale is not that process once x̂6 has been folded in: the corrected scale's error then no longer
//    decays to zero.)
struct RandomErrors {
  GyroMode mode;
  double dg_drift_rad_per_s = 0;  // x4 (DG)
  GaussMarkov gc_heading;         // x5 (GC)
  double dg_heading_rad = 0;      // x5 (DG), relative to the raw gyro
  double speed_factor = 0;        // x6 at the start

  RandomErrors(const NavigatorConfig& c, GyroMode m, Gaussian& n01)
      : mode(m),
        dg_drift_rad_per_s(c.initial_drift_sigma_rad_per_s * n01()),
        gc_heading{c.process.gyro_heading.tau_s, c.initial_heading_sigma_rad * n01()},
        dg_heading_rad(gc_heading.x),
        speed_factor(c.initial_scale_sigma * n01()) {}

  // Sets the Drive's errors for t = 0 (call once, before the first before_step()).
  void start(Drive& d) const {
    d.gyro_error_rad = gc_heading.x;
    d.odometer_over_read = 1.0 / (1.0 + speed_factor) - 1.0;
  }

  void before_step(Drive& d, Gaussian& n01) {
    const double dt = 0.25;
    const auto& c = d.config;
    if (mode == GyroMode::directional) {
      const double t4 = c.process.gyro_drift.tau_s;
      dg_heading_rad += t4 * (1.0 - std::exp(-dt / t4)) * dg_drift_rad_per_s;
      GaussMarkov drift{t4, dg_drift_rad_per_s};
      dg_drift_rad_per_s = drift.step(dt, c.process.gyro_drift.variance, n01);
      d.gyro_error_rad = dg_heading_rad;
    } else {
      const double s5 = c.gyrocompass_error_rad / std::max(std::cos(d.truth.lat_rad), 0.05);
      d.gyro_error_rad = gc_heading.step(dt, s5 * s5, n01);
    }
    // The navigator's current scale relative to nominal, and x6 = (true − odometer)/odometer with it.
    const double corrected = d.nav.dead_reckoner().metres_per_pulse() / c.dr.metres_per_pulse;
    GaussMarkov x6{c.process.speed_factor.tau_s, 1.0 / ((1.0 + d.odometer_over_read) * corrected) - 1.0};
    x6.step(dt, c.process.speed_factor.variance, n01);
    d.odometer_over_read = 1.0 / ((1.0 + x6.x) * corrected) - 1.0;
  }
};

}  // namespace plans::nav::synthetic
