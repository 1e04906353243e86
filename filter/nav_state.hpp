// The PLANS error state (report §6.1, digest §7): what each of the eight states means, its unit and
// its sign. Every state is "true − sensor (or DR)", the Markov (time-correlated) part only; the white
// parts of the errors are measurement noise.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string_view>

namespace plans::nav {

// Indices into the state vector (0-based; the report's x1 is index 0).
enum StateIndex : int {
  kMapHeight = 0,    // x1  true height above geoid − map height, m, +up
  kBaroHeight,       // x2  true height above geoid − barometric height, m, +up
  kMagHeading,       // x3  true heading − magnetic heading, rad, +cw from north
  kGyroDrift,        // x4  gyro drift rate state (DG mode only; pinned at 0 in GC mode), rad/s. It is
                     //     the rate at which x5 grows, dx5/dt = x4 (the report's PHI54 = T4(1−e^{−dt/T4})),
                     //     so a gyro output drifting clockwise at d rad/s has x4 = −d; z4 = −x4 agrees.
  kGyroHeading,      // x5  true heading − gyro heading, rad, +cw
  kSpeedFactor,      // x6  (true speed − odometer speed)/odometer speed, dimensionless, +forward
  kNorth,            // x7  true latitude − DR latitude, expressed in m, +north
  kEast,             // x8  true longitude − DR longitude, expressed in m, +east
};
inline constexpr int kStates = 8;

using StateVector = Eigen::Matrix<double, kStates, 1>;
using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
using MeasurementRow = Eigen::Matrix<double, 1, kStates>;

// Names used in status output and state traces.
inline constexpr std::array<std::string_view, kStates> state_names{
    "map_height_m", "baro_height_m", "mag_heading_rad", "gyro_drift_rad_per_s",
    "gyro_heading_rad", "speed_factor", "north_m", "east_m"};

enum class GyroMode {
  off,            // no gyro heading
  settling,       // gyrocompass settling: heading not yet usable for fusion
  gyrocompass,    // GC: bounded Markov heading error x5, x4 removed
  directional,    // DG: drifting heading, drift-rate state x4
};
// "off", "settling", "gyrocompass", "directional": the API's, the database's and the logs' names.
constexpr std::string_view name(GyroMode mode) {
  switch (mode) {
    case GyroMode::off: return "off";
    case GyroMode::settling: return "settling";
    case GyroMode::gyrocompass: return "gyrocompass";
    case GyroMode::directional: return "directional";
  }
  return "?";
}

}  // namespace plans::nav
