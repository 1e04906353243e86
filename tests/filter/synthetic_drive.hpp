// A synthetic drive for the navigator tests: a truth trajectory and sensors made from it with known
// errors, fed to a Navigator at 4 Hz.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>

#include "filter/gridref.hpp"
#include "filter/navigator.hpp"

namespace plans::nav::synthetic {

using geodesy::deg;
using geodesy::pi;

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

}  // namespace plans::nav::synthetic
