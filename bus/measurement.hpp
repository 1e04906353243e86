// What travels on the bus: plain timestamped measurements, SI units, one struct per kind. The bridges'
// decoders (CAN frames, NMEA sentences) produce them; the filter thread consumes them in time order.
//
// Time: BusClock, one monotonic clock for ordering. Live it is CLOCK_MONOTONIC (the kernel receive
// time of a frame or line); in a replay it is the recording's timestamps, a virtual clock. Absolute
// time (UTC) comes only from the receiver, as UtcTick.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "bus/snapshot.hpp"
#include "filter/dead_reckoning.hpp"
#include "filter/nav_state.hpp"
#include "filter/transit.hpp"

namespace plans::bus {

// The bus clock: microseconds since an arbitrary origin, monotonic. It has no now(): the daemon
// maps CLOCK_MONOTONIC onto it, a replay its recorded timestamps.
struct BusClock {
  using rep = std::int64_t;
  using period = std::micro;
  using duration = std::chrono::microseconds;
  using time_point = std::chrono::time_point<BusClock>;
  static constexpr bool is_steady = true;
};
using BusTime = BusClock::time_point;

inline double seconds(BusTime t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }
inline BusTime bus_time(double seconds) {
  return BusTime(std::chrono::microseconds(static_cast<std::int64_t>(std::llround(seconds * 1e6))));
}

struct OdometerSample {
  nav::OdometerReading reading;  // cumulative pulses, sensor ms, reverse, fault
};
struct GyroSample {
  double heading_rad = 0;  // [0, 2π), clockwise from true north (GC) or the gyro's reference (DG)
  nav::GyroMode mode = nav::GyroMode::off;
  bool settled = false;
  bool fault = false;
};
struct MagneticHeadingSample {  // a flux valve, or a levelled 3-axis magnetometer
  double magnetic_heading_rad = 0;  // clockwise from magnetic north, uncalibrated
  bool fault = false;
};
struct MagneticFieldSample {  // MAG3: vehicle frame, x forward, y right, z down
  double bx_nt = 0, by_nt = 0, bz_nt = 0;
  bool fault = false;
};
struct AttitudeSample {
  double pitch_rad = 0;  // + nose up
  double roll_rad = 0;   // + right side down
  bool fault = false;
};
struct BaroSample {
  double pressure_pa = 0;
  double temperature_c = 0;
  bool fault = false;
};
struct GnssPosition {
  double lat_rad = 0, lon_rad = 0;
  std::optional<double> height_msl_m;
  double hdop = 1, vdop = 1;
  std::optional<nav::Navigator::GnssSigma> sigma;  // from GST when the receiver sends it
};
struct GnssVelocity {
  double vn_mps = 0, ve_mps = 0;
};
struct TransitFix {
  UtcTime closest_approach;  // $PPLTF's time; the filter maps it onto the bus clock
  double lat_rad = 0, lon_rad = 0;
  double max_elevation_rad = 0;
  transit::Direction direction = transit::Direction::northbound;
  transit::Side side = transit::Side::east;
  std::optional<double> static_sigma_m;
};
struct UtcTick {  // the receiver's UTC at this bus time (RMC, ZDA, or GGA with a known date)
  UtcTime utc;
};
// A frame or sentence that was received but rejected (CRC, length, checksum, syntax, value), or a
// rolling-counter jump: counted in the sensor's health, never fused.
struct Rejected {
  SensorId sensor = SensorId::odometer;
  std::string cause;
  bool counter_only = false;  // a counter jump: the frame itself was delivered
};

using Payload = std::variant<OdometerSample, GyroSample, MagneticHeadingSample, MagneticFieldSample,
                             AttitudeSample, BaroSample, GnssPosition, GnssVelocity, TransitFix, UtcTick,
                             Rejected>;

struct Measurement {
  BusTime time;
  Payload payload;
  // false for the second and later measurements one frame or sentence produced (an RMC gives its
  // UTC and a velocity): the health counts frames, not measurements.
  bool counts_as_frame = true;
};

// The sensor a measurement belongs to, for the health accounting.
SensorId sensor_of(const Payload& p);

}  // namespace plans::bus
