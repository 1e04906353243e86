// Synthetic PLANS sensor traffic: the six frames of the contract's CAN layout as a vehicle driving
// a gentle slalom would send them, in time order, at a chosen total frame rate. Every frame is
// valid (encoded by bridges/can's codec: CRC-8, rolling counter +1 per frame and ID), and the
// sensors agree with each other and with the motion: the odometer's pulses and clock follow the
// distance driven, the gyro's heading and turn rate the path, the flux valve and MAG3 the magnetic
// field seen at that heading and attitude, the barometer the height. A filter fed with it dead-
// reckons along the path with every sensor healthy.
//
// Used by bench/can_flood (the flood of bench/can_load_in_uml.sh), bench/bench_can_ingest and the
// socketcan tests. Header-only; needs plans_can (the encoder).
#pragma once

#include "bridges/can/codec.hpp"
#include "bridges/can/frames.hpp"
#include "bridges/can/raw_frame.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>

namespace plans::socketcan::testing {

// The main field where the vehicle drives, nT, in the local north-east-down frame (what
// geomag::MagneticModel::evaluate gives as x_nt, y_nt, z_nt). The default is about the field at
// 65° N 100° W (declination ≈ +7°, steep inclination).
struct FieldNed {
  double north_nt = 8'600.0;
  double east_nt = 1'060.0;
  double down_nt = 58'400.0;
};

struct TrafficConfig {
  double frames_per_s = 8000.0;  // all six IDs together, frames/s, in (0, kMaxFramesPerS]
  std::uint32_t base_id = can::Layout::kDefaultBaseId;
  double speed_mps = 10.0;            // along the path, m/s, [0, 60]
  double metres_per_pulse = 0.2094;   // the odometer's scale (plansd's default), m, > 0
  double start_heading_deg = 45.0;    // true heading at t = 0, deg, clockwise from north
  double slalom_amplitude_deg = 20.0; // the heading swings ± this much around the start heading
  double slalom_period_s = 120.0;     // ... over this period, s, > 0
  double height_m = 150.0;            // above mean sea level, for the barometer, m
  FieldNed field;
};

// The highest total rate: twice a saturated 1 Mbit/s bus (≈ 8 000 8-byte frames/s).
inline constexpr double kMaxFramesPerS = 20'000.0;
// The odometer's highest rate: one 0.2 m pulse within less than ~3 ms reads as a speed beyond
// the dead reckoner's 70 m/s plausibility limit, and its millisecond clock must advance between
// frames; 250 Hz (4 ms) stays clear of both. Its share of a faster bus goes to the other sensors.
inline constexpr double kMaxOdometerHz = 250.0;

// Frames per second of each message, in can::MessageKind order.
using TrafficRates = std::array<double, can::kMessageCount>;

// How a total rate is shared: odometer and baro 1/32 each (the odometer at most kMaxOdometerHz),
// the rest to gyro, attitude, MAG3 and flux valve in the proportions 8 : 8 : 7 : 7 — at 8 000
// frames/s: 250, 2 000, 1 750, 1 750, 2 000, 250.
inline TrafficRates traffic_rates(double frames_per_s) {
  const double odometer = std::min(frames_per_s / 32.0, kMaxOdometerHz);
  const double baro = frames_per_s / 32.0;
  const double rest = (frames_per_s - odometer - baro) / 30.0;
  return {odometer, 8 * rest, 7 * rest, 7 * rest, 8 * rest, baro};
}

// Throws std::invalid_argument naming the field and the allowed range.
inline void check_traffic_config(const TrafficConfig& c) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("traffic: " + what); };
  if (!(c.frames_per_s > 0.0 && c.frames_per_s <= kMaxFramesPerS))
    fail("frames_per_s " + std::to_string(c.frames_per_s) + " is outside (0, " +
         std::to_string(static_cast<int>(kMaxFramesPerS)) + "]");
  if (!(c.speed_mps >= 0.0 && c.speed_mps <= 60.0))
    fail("speed_mps " + std::to_string(c.speed_mps) + " is outside [0, 60]");
  if (!(c.metres_per_pulse > 0.0)) fail("metres_per_pulse must be > 0");
  if (!(c.slalom_period_s > 0.0)) fail("slalom_period_s must be > 0");
  if (!std::isfinite(c.start_heading_deg) || !std::isfinite(c.slalom_amplitude_deg) ||
      !std::isfinite(c.height_m))
    fail("start_heading_deg, slalom_amplitude_deg and height_m must be finite");
  (void)can::Layout(c.base_id);  // throws for a base whose six IDs do not fit 11 bits
}

// One frame and when the sensor sent it, seconds since the traffic started.
struct TimedFrame {
  double t_s = 0.0;
  can::RawFrame frame;
  can::MessageKind kind = can::MessageKind::odometer;
};

class PlansTraffic {
 public:
  // Throws std::invalid_argument (check_traffic_config) before anything is built from `config`.
  explicit PlansTraffic(TrafficConfig config = {})
      : config_((check_traffic_config(config), config)), layout_(config.base_id),
        rates_(traffic_rates(config.frames_per_s)) {
    // Staggered starts, so that the streams interleave from the first frame on.
    for (std::size_t i = 0; i < can::kMessageCount; ++i) {
      start_s_[i] = static_cast<double>(i) / (static_cast<double>(can::kMessageCount) * config.frames_per_s);
      next_s_[i] = start_s_[i];
    }
  }

  const TrafficConfig& config() const { return config_; }
  const TrafficRates& rates() const { return rates_; }
  // Frames of each message produced so far.
  const std::array<std::uint64_t, can::kMessageCount>& counts() const { return sent_; }

  // The next frame in time order (ties: layout order).
  TimedFrame next() {
    std::size_t k = 0;
    for (std::size_t i = 1; i < can::kMessageCount; ++i)
      if (next_s_[i] < next_s_[k]) k = i;
    const double t = next_s_[k];
    const auto kind = static_cast<can::MessageKind>(k);
    ++sent_[k];
    // From the stream's start rather than accumulated, so that a long run does not drift.
    next_s_[k] = start_s_[k] + static_cast<double>(sent_[k]) / rates_[k];
    return {t, frame_at(kind, t), kind};
  }

  // The truth at t (seconds since start), for tests and for the filter's expected track.
  double heading_deg(double t_s) const {
    const double w = 2 * std::numbers::pi / config_.slalom_period_s;
    return wrap360(config_.start_heading_deg + config_.slalom_amplitude_deg * std::sin(w * t_s));
  }
  double turn_rate_dps(double t_s) const {
    const double w = 2 * std::numbers::pi / config_.slalom_period_s;
    return config_.slalom_amplitude_deg * w * std::cos(w * t_s);
  }
  double pitch_deg(double t_s) const { return 2.0 * std::sin(2 * std::numbers::pi * t_s / 60.0); }
  double roll_deg(double t_s) const { return 1.0 * std::sin(2 * std::numbers::pi * t_s / 45.0); }
  double distance_m(double t_s) const { return config_.speed_mps * t_s; }
  // Magnetic heading: true heading minus the declination of the field.
  double magnetic_heading_deg(double t_s) const {
    return wrap360(heading_deg(t_s) - std::atan2(config_.field.east_nt, config_.field.north_nt) * 180.0 / std::numbers::pi);
  }
  // ICAO standard atmosphere below 11 km.
  double pressure_pa() const { return 101'325.0 * std::pow(1.0 - 2.25577e-5 * config_.height_m, 5.25588); }

 private:
  static double wrap360(double deg) {
    deg = std::fmod(deg, 360.0);
    if (deg < 0.0) deg += 360.0;
    return deg >= 360.0 ? 0.0 : deg;
  }
  static std::int16_t i16(double v) {
    return static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L));
  }

  can::RawFrame frame_at(can::MessageKind kind, double t) {
    const auto counter = static_cast<std::uint8_t>(sent_[static_cast<std::size_t>(kind)] - 1);
    constexpr double rad = std::numbers::pi / 180.0;
    switch (kind) {
      case can::MessageKind::odometer: {
        can::Odometer m;
        m.pulse_count = static_cast<std::uint32_t>(
            static_cast<std::uint64_t>(std::floor(distance_m(t) / config_.metres_per_pulse)));
        m.sensor_time_ms = static_cast<std::uint16_t>(static_cast<std::uint64_t>(std::llround(t * 1000.0)));
        return can::encode(layout_, m, counter);
      }
      case can::MessageKind::gyro: {
        can::Gyro m;
        m.heading_deg = heading_deg(t);
        m.turn_rate_dps = turn_rate_dps(t);
        m.mode = can::GyroMode::gyrocompass;
        m.settled = true;
        return can::encode(layout_, m, counter);
      }
      case can::MessageKind::fluxvalve: {
        constexpr double kAmplitude = 30'000.0;
        const double h = magnetic_heading_deg(t) * rad;
        can::Fluxvalve m;
        m.sin_raw = i16(kAmplitude * std::sin(h));
        m.cos_raw = i16(kAmplitude * std::cos(h));
        return can::encode(layout_, m, counter);
      }
      case can::MessageKind::mag3: {
        // The NED field in the body frame: yaw, then pitch, then roll (x forward, y right, z down),
        // the rotation the filter's tilt compensation undoes.
        const double psi = heading_deg(t) * rad, theta = pitch_deg(t) * rad, phi = roll_deg(t) * rad;
        const FieldNed& f = config_.field;
        const double x1 = f.north_nt * std::cos(psi) + f.east_nt * std::sin(psi);
        const double y1 = -f.north_nt * std::sin(psi) + f.east_nt * std::cos(psi);
        const double z1 = f.down_nt;
        const double x2 = x1 * std::cos(theta) - z1 * std::sin(theta);
        const double z2 = x1 * std::sin(theta) + z1 * std::cos(theta);
        can::Mag3 m;
        m.bx_nt = x2;
        m.by_nt = y1 * std::cos(phi) + z2 * std::sin(phi);
        m.bz_nt = -y1 * std::sin(phi) + z2 * std::cos(phi);
        return can::encode(layout_, m, counter);
      }
      case can::MessageKind::attitude: {
        can::Attitude m;
        m.pitch_deg = pitch_deg(t);
        m.roll_deg = roll_deg(t);
        return can::encode(layout_, m, counter);
      }
      case can::MessageKind::baro: {
        can::Baro m;
        m.pressure_pa = pressure_pa();
        m.temperature_c = -10.0;
        return can::encode(layout_, m, counter);
      }
    }
    return {};
  }

  TrafficConfig config_;
  can::Layout layout_;
  TrafficRates rates_;
  std::array<double, can::kMessageCount> start_s_{};
  std::array<double, can::kMessageCount> next_s_{};
  std::array<std::uint64_t, can::kMessageCount> sent_{};
};

}  // namespace plans::socketcan::testing
