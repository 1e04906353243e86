#include "filter/dead_reckoning.hpp"

#include <cmath>

namespace plans::nav {

std::string_view name(DrOutcome outcome) {
  switch (outcome) {
    case DrOutcome::integrated: return "integrated";
    case DrOutcome::baseline: return "baseline";
    case DrOutcome::fault: return "fault";
    case DrOutcome::gap: return "gap";
    case DrOutcome::implausible: return "implausible";
  }
  return "?";
}

DeadReckoner::DeadReckoner(const DeadReckoningConfig& config, const geodesy::Position& start,
                           double heading_adjustment_rad)
    : config_(config),
      position_(start),
      metres_per_pulse_(config.metres_per_pulse),
      adjustment_rad_(heading_adjustment_rad) {}

double DeadReckoner::dr_heading_rad(double gyro_heading_rad) const {
  const double h = std::fmod(gyro_heading_rad + adjustment_rad_, 2.0 * geodesy::pi);
  return h < 0 ? h + 2.0 * geodesy::pi : h;
}

DrStepResult DeadReckoner::on_odometer(const OdometerReading& reading, double gyro_heading_rad,
                                       std::optional<double> pitch_rad) {
  DrStepResult r;
  r.heading_rad = dr_heading_rad(gyro_heading_rad);
  if (reading.fault) {
    last_.reset();
    implausible_in_row_ = 0;
    r.outcome = DrOutcome::fault;
    return r;
  }
  if (!last_) {
    last_ = reading;
    r.outcome = DrOutcome::baseline;
    return r;
  }
  // Unsigned subtraction is exact across the counters' wrap.
  const std::uint32_t pulses = reading.pulse_count - last_->pulse_count;
  const auto ms = static_cast<std::uint16_t>(reading.sensor_time_ms - last_->sensor_time_ms);
  r.dt_s = ms / 1000.0;
  if (r.dt_s > config_.max_interval_s) {
    last_ = reading;
    r.outcome = DrOutcome::gap;
    return r;
  }
  double distance = pulses * metres_per_pulse_;
  if (r.dt_s <= 0.0 || distance / r.dt_s > config_.max_speed_mps) {
    // One glitched reading keeps the old baseline, so the next good one spans both intervals; a
    // second in a row means the counter itself jumped (a reset): start again from here.
    if (++implausible_in_row_ >= 2) {
      last_ = reading;
      implausible_in_row_ = 0;
    }
    r.outcome = DrOutcome::implausible;
    return r;
  }
  implausible_in_row_ = 0;
  last_ = reading;
  if (pitch_rad) distance *= std::cos(*pitch_rad);
  if (reading.reverse) distance = -distance;
  r.distance_m = distance;
  r.speed_mps = distance / r.dt_s;
  position_ = geodesy::dr_step(config_.ellipsoid, position_, r.speed_mps * std::cos(r.heading_rad),
                               r.speed_mps * std::sin(r.heading_rad), r.dt_s);
  r.outcome = DrOutcome::integrated;
  return r;
}

void DeadReckoner::correct_position(double north_m, double east_m) {
  // A displacement of (north, east) metres is one DR step of that velocity over 1 s, which also
  // handles the pole.
  position_ = geodesy::dr_step(config_.ellipsoid, position_, north_m, east_m, 1.0);
}

void DeadReckoner::correct_heading(double heading_error_rad) { adjustment_rad_ += heading_error_rad; }

void DeadReckoner::correct_scale(double speed_factor) { metres_per_pulse_ *= 1.0 + speed_factor; }

}  // namespace plans::nav
