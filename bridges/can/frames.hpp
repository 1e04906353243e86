// The six PLANS sensor messages, decoded. One struct per CAN message of the contract's layout
// (docs/interfaces.md "CAN"; bridges/plans.dbc is the same layout for CAN tools). Every frame is 8 bytes,
// little-endian; byte 6 low nibble is the rolling counter, its high nibble the flags, byte 7 the
// CRC-8/SAE-J1850 (see codec.hpp). Scales below are those of the wire; the decoded fields carry the
// physical value in the unit their name says.
//
// Frames: the vehicle frame is x forward, y right, z down. Angles are in degrees. Headings are
// clockwise from north (which north: see each message).
#pragma once

#include "bridges/can/raw_frame.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string_view>
#include <variant>

namespace plans::can {

/// The messages in layout order: the CAN ID of a message is the layout's base ID + its value.
enum class MessageKind : std::uint8_t { odometer = 0, gyro = 1, fluxvalve = 2, mag3 = 3, attitude = 4, baro = 5 };
inline constexpr std::size_t kMessageCount = 6;

/// Lower-case name of a message ("odometer", "gyro", "fluxvalve", "mag3", "attitude", "baro"): the
/// sensor keys of the health API; the DBC names the messages the same in upper case.
constexpr std::string_view to_string(MessageKind kind) {
  switch (kind) {
    case MessageKind::odometer: return "odometer";
    case MessageKind::gyro: return "gyro";
    case MessageKind::fluxvalve: return "fluxvalve";
    case MessageKind::mag3: return "mag3";
    case MessageKind::attitude: return "attitude";
    case MessageKind::baro: return "baro";
  }
  return "?";
}

/// base+0, ODOMETER. Bytes 0–3 u32 cumulative pulse count (wraps mod 2³²), bytes 4–5 u16 sensor time
/// in ms (wraps mod 65 536), byte 6 bit 4 reverse, bit 5 sensor fault.
struct Odometer {
  std::uint32_t pulse_count = 0;     // cumulative pulses since the sensor started, mod 2³²; counts up
                                     // whichever way the vehicle moves (see `reverse`)
  std::uint16_t sensor_time_ms = 0;  // the sensor's own clock when it latched pulse_count, ms, mod 65 536
  bool reverse = false;              // the vehicle moved backwards during the last interval
  bool fault = false;                // the sensor reports a fault
  std::uint8_t counter = 0;          // rolling counter 0–15 as received (decode); encode takes it separately

  friend bool operator==(const Odometer&, const Odometer&) = default;
};

/// Pulses between two odometer frames, right across the 2³² wrap (`later` must be the newer frame
/// and less than 2³² pulses apart, which at any vehicle speed is years).
constexpr std::uint32_t pulses_between(const Odometer& earlier, const Odometer& later) {
  return static_cast<std::uint32_t>(later.pulse_count - earlier.pulse_count);
}
/// Sensor time between two odometer frames, ms, across the 65 536 ms wrap (valid for gaps < 65.5 s).
constexpr std::uint16_t sensor_ms_between(const Odometer& earlier, const Odometer& later) {
  return static_cast<std::uint16_t>(later.sensor_time_ms - earlier.sensor_time_ms);
}

/// The gyro's operating mode (byte 4 of GYRO). Values above 3 are rejected as bad_value.
enum class GyroMode : std::uint8_t { off = 0, settling = 1, gyrocompass = 2, directional = 3 };

/// "off", "settling", "gyrocompass", "directional" (also the DBC's VAL_ descriptions).
constexpr std::string_view to_string(GyroMode mode) {
  switch (mode) {
    case GyroMode::off: return "off";
    case GyroMode::settling: return "settling";
    case GyroMode::gyrocompass: return "gyrocompass";
    case GyroMode::directional: return "directional";
  }
  return "?";
}

/// base+1, GYRO. Bytes 0–1 u16 heading, 0.01°, [0, 36000); bytes 2–3 i16 turn rate, 0.01°/s, 0x8000 =
/// not available; byte 4 u8 mode; byte 5 u8 status (bit 0 settled, bits 1–7 reserved); byte 6 bit 5
/// sensor fault.
struct Gyro {
  double heading_deg = 0.0;  // gyro heading, deg, [0, 360), clockwise from true north (gyrocompass) or from
                             // the gyro's own reference (directional mode); resolution 0.01°
  std::optional<double> turn_rate_dps;  // heading rate, deg/s, + clockwise (turning right), ±327.67, 0.01 °/s;
                                        // empty when the gyro sends 0x8000 (no rate available)
  GyroMode mode = GyroMode::off;
  bool settled = false;      // status bit 0: the gyrocompass reports itself settled
  bool fault = false;        // the sensor reports a fault
  std::uint8_t counter = 0;  // rolling counter 0–15 as received

  friend bool operator==(const Gyro&, const Gyro&) = default;
};

/// base+2, FLUXVALVE. Bytes 0–1 i16 sine output, bytes 2–3 i16 cosine output (any common scale), bytes
/// 4–5 reserved; byte 6 bit 5 sensor fault. Sine and cosine both 0 is rejected as bad_value (no heading).
struct Fluxvalve {
  std::int16_t sin_raw = 0;  // ∝ sin(magnetic heading), sensor counts
  std::int16_t cos_raw = 0;  // ∝ cos(magnetic heading), same scale
  bool fault = false;
  std::uint8_t counter = 0;

  /// Magnetic heading = atan2(sin, cos), deg, [0, 360), clockwise from the sensor's magnetic north
  /// (uncorrected for declination and the sensor's soft/hard-iron errors).
  double heading_deg() const {
    double deg = std::atan2(static_cast<double>(sin_raw), static_cast<double>(cos_raw)) * 180.0 / std::numbers::pi;
    if (deg < 0.0) deg += 360.0;
    return deg >= 360.0 ? 0.0 : deg;
  }

  friend bool operator==(const Fluxvalve&, const Fluxvalve&) = default;
};

/// base+3, MAG3. Bytes 0–1, 2–3, 4–5: i16 Bx, By, Bz in units of 10 nT; byte 6 bit 5 sensor fault.
struct Mag3 {
  double bx_nt = 0.0;  // magnetic flux density along vehicle x (forward), nT, ±327 680, resolution 10 nT
  double by_nt = 0.0;  // along vehicle y (right)
  double bz_nt = 0.0;  // along vehicle z (down)
  bool fault = false;
  std::uint8_t counter = 0;

  friend bool operator==(const Mag3&, const Mag3&) = default;
};

/// base+4, ATTITUDE. Bytes 0–1 i16 pitch, 0.01°; bytes 2–3 i16 roll, 0.01°; bytes 4–5 reserved; byte 6
/// bit 5 sensor fault. Pitch outside ±90° or roll outside ±180° is rejected as bad_value.
struct Attitude {
  double pitch_deg = 0.0;  // deg, [−90, 90], + nose up
  double roll_deg = 0.0;   // deg, [−180, 180], + right side down
  bool fault = false;
  std::uint8_t counter = 0;

  friend bool operator==(const Attitude&, const Attitude&) = default;
};

/// base+5, BARO. Bytes 0–3 u32 static pressure, 0.1 Pa; bytes 4–5 i16 temperature, 0.01 °C; byte 6 bit 5
/// sensor fault.
struct Baro {
  double pressure_pa = 0.0;    // static pressure, Pa, [0, 429 496 729.5], resolution 0.1 Pa
  double temperature_c = 0.0;  // sensor (air) temperature, °C, ±327.67, resolution 0.01 °C
  bool fault = false;
  std::uint8_t counter = 0;

  friend bool operator==(const Baro&, const Baro&) = default;
};

/// Any decoded message. The alternatives are in MessageKind order, so index() == the kind's value.
using Message = std::variant<Odometer, Gyro, Fluxvalve, Mag3, Attitude, Baro>;

constexpr MessageKind kind_of(const Message& message) { return static_cast<MessageKind>(message.index()); }
constexpr std::uint8_t counter_of(const Message& message) {
  return std::visit([](const auto& m) { return m.counter; }, message);
}
constexpr bool fault_of(const Message& message) {
  return std::visit([](const auto& m) { return m.fault; }, message);
}

}  // namespace plans::can
