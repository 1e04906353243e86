// Dead reckoning from the odometer and the gyro (report §3.1; digest §2), with the closed-loop
// corrections the filter feeds back (position x7/x8, heading x5 through the heading adjustment,
// odometer scale x6).
//
// The odometer reports a cumulative pulse count (mod 2³²) and its own sensor time in ms (mod 2¹⁶), so
// speed is pulses × metres-per-pulse over the SENSOR's interval, immune to bus or scheduling jitter.
// The DR heading is the gyro heading plus the heading adjustment (rad, +cw from true north). With a
// known pitch the horizontal distance is D·cos p. A reverse flag makes the speed negative (motion along
// heading + π); a sensor-fault flag stops integration until a good reading re-establishes the baseline.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "filter/geodesy.hpp"

namespace plans::nav {

struct OdometerReading {
  std::uint32_t pulse_count = 0;     // cumulative, wraps mod 2³²
  std::uint16_t sensor_time_ms = 0;  // the odometer's own clock, wraps mod 65 536
  bool reverse = false;
  bool fault = false;
};

struct DeadReckoningConfig {
  double metres_per_pulse = 0.2094;  // Masstech TRIO, 8 pulses/rev (report §3.1); DMU: 0.0027
  geodesy::Ellipsoid ellipsoid = geodesy::Ellipsoid::wgs84();
  double max_interval_s = 5.0;   // a longer gap between readings re-establishes the baseline
  double max_speed_mps = 70.0;   // a faster reading is a counter glitch: rejected
};

enum class DrOutcome {
  integrated,     // distance travelled and position advanced
  baseline,       // first reading, or after a fault or a gap: nothing to integrate yet
  fault,          // the sensor flagged a fault: not integrated
  gap,            // interval over max_interval_s: baseline re-established
  implausible,    // zero interval, or speed over max_speed_mps: rejected (a second one in a row
                  // re-establishes the baseline: the counter was reset)
};
std::string_view name(DrOutcome outcome);

struct DrStepResult {
  DrOutcome outcome = DrOutcome::baseline;
  double dt_s = 0;         // sensor interval
  double distance_m = 0;   // horizontal distance along the DR heading (negative in reverse)
  double speed_mps = 0;    // distance / dt: the S of the filter's PHI
  double heading_rad = 0;  // the DR heading used: gyro + adjustment, wrapped to [0, 2π)
};

class DeadReckoner {
 public:
  DeadReckoner(const DeadReckoningConfig& config, const geodesy::Position& start,
               double heading_adjustment_rad = 0.0);

  // One odometer reading with the gyro heading at that time (raw gyro output, rad) and the pitch if
  // known (rad, +nose up).
  DrStepResult on_odometer(const OdometerReading& reading, double gyro_heading_rad,
                           std::optional<double> pitch_rad = std::nullopt);

  const geodesy::Position& position() const { return position_; }
  double metres_per_pulse() const { return metres_per_pulse_; }
  double heading_adjustment_rad() const { return adjustment_rad_; }
  double dr_heading_rad(double gyro_heading_rad) const;

  // Closed-loop feedback of the filter's estimates (all "true − DR"):
  void correct_position(double north_m, double east_m);  // x7, x8 in metres
  void correct_heading(double heading_error_rad);         // x5: adjustment += x5
  void correct_scale(double speed_factor);                // x6: metres/pulse ×= (1 + x6)
  void set_heading_adjustment(double rad) { adjustment_rad_ = rad; }
  void set_metres_per_pulse(double m) { metres_per_pulse_ = m; }  // a new calibration of the scale
  void set_position(const geodesy::Position& p) { position_ = p; }

 private:
  DeadReckoningConfig config_;
  geodesy::Position position_;
  double metres_per_pulse_;
  double adjustment_rad_;
  std::optional<OdometerReading> last_;
  int implausible_in_row_ = 0;
};

}  // namespace plans::nav
