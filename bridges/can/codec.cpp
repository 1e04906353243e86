#include "bridges/can/codec.hpp"

#include "bridges/can/crc8.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace plans::can {
namespace {

constexpr std::uint8_t kCounterMask = 0x0F;
constexpr std::uint8_t kReverseBit = 0x10;
constexpr std::uint8_t kFaultBit = 0x20;
constexpr std::uint16_t kHeadingLimit = 36000;  // 360.00°, exclusive
constexpr std::int16_t kTurnRateNone = INT16_MIN;  // 0x8000
constexpr std::uint8_t kMaxGyroMode = 3;
constexpr std::int16_t kPitchLimit = 9000;   // ±90.00°
constexpr std::int16_t kRollLimit = 18000;   // ±180.00°
constexpr std::uint8_t kSettledBit = 0x01;

std::string hex(std::uint32_t value) {
  std::array<char, 16> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), value, 16);
  std::string digits(buf.data(), res.ptr);
  for (char& c : digits) {
    if (c >= 'a' && c <= 'f') c = static_cast<char>(c - 'a' + 'A');
  }
  return "0x" + digits;
}

std::string number(double value) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return {buf.data(), res.ptr};
}

std::string frame_name(MessageKind kind, std::uint32_t id) {
  return std::string(to_string(kind)) + " frame " + hex(id);
}

// --- little-endian field access on the 8 data bytes ---------------------------------------------

std::uint16_t get_u16(const RawFrame& f, std::size_t at) {
  return static_cast<std::uint16_t>(f.data[at] | (f.data[at + 1] << 8U));
}
std::int16_t get_i16(const RawFrame& f, std::size_t at) { return static_cast<std::int16_t>(get_u16(f, at)); }
std::uint32_t get_u32(const RawFrame& f, std::size_t at) {
  return static_cast<std::uint32_t>(f.data[at]) | (static_cast<std::uint32_t>(f.data[at + 1]) << 8U) |
         (static_cast<std::uint32_t>(f.data[at + 2]) << 16U) | (static_cast<std::uint32_t>(f.data[at + 3]) << 24U);
}
void put_u16(RawFrame& f, std::size_t at, std::uint16_t v) {
  f.data[at] = static_cast<std::uint8_t>(v & 0xFFU);
  f.data[at + 1] = static_cast<std::uint8_t>(v >> 8U);
}
void put_i16(RawFrame& f, std::size_t at, std::int16_t v) { put_u16(f, at, static_cast<std::uint16_t>(v)); }
void put_u32(RawFrame& f, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) f.data[at + i] = static_cast<std::uint8_t>((v >> (8U * i)) & 0xFFU);
}

// --- encoding helpers -----------------------------------------------------------------------------

[[noreturn]] void bad_input(MessageKind kind, std::string_view field, double value, std::string_view range) {
  throw std::invalid_argument("encode " + std::string(to_string(kind)) + ": " + std::string(field) + " = " +
                              number(value) + " is outside " + std::string(range));
}

// value · per_unit rounded to the nearest integer in [min_raw, max_raw]; throws when it would not fit.
long long to_raw(double value, double per_unit, long long min_raw, long long max_raw, MessageKind kind,
                 std::string_view field, std::string_view range) {
  const double scaled = value * per_unit;
  if (!std::isfinite(scaled) || scaled <= static_cast<double>(min_raw) - 0.5 ||
      scaled >= static_cast<double>(max_raw) + 0.5) {
    bad_input(kind, field, value, range);
  }
  return std::llround(scaled);
}

std::int16_t to_i16(double value, double per_unit, std::int16_t min_raw, std::int16_t max_raw, MessageKind kind,
                    std::string_view field, std::string_view range) {
  return static_cast<std::int16_t>(to_raw(value, per_unit, min_raw, max_raw, kind, field, range));
}

RawFrame start_frame(const Layout& layout, MessageKind kind) {
  RawFrame f;
  f.id = layout.id(kind);
  f.len = 8;
  return f;
}

// Byte 6 (counter and flags) and byte 7 (CRC): the same for every message.
RawFrame finish_frame(RawFrame f, std::uint8_t counter, bool fault, bool reverse = false) {
  f.data[6] = static_cast<std::uint8_t>((counter & kCounterMask) | (reverse ? kReverseBit : 0U) |
                                        (fault ? kFaultBit : 0U));
  f.data[7] = frame_crc(f.id, std::span<const std::uint8_t, 7>(f.data.data(), 7));
  return f;
}

// --- decoding -------------------------------------------------------------------------------------

Rejection bad_value(MessageKind kind, std::uint32_t id, const std::string& what) {
  return {RejectCause::bad_value, kind, frame_name(kind, id) + ": " + what};
}

DecodeResult decode_odometer(const RawFrame& f, std::uint8_t counter, bool fault) {
  Odometer m;
  m.pulse_count = get_u32(f, 0);
  m.sensor_time_ms = get_u16(f, 4);
  m.reverse = (f.data[6] & kReverseBit) != 0;
  m.fault = fault;
  m.counter = counter;
  return Message(m);
}

DecodeResult decode_gyro(const RawFrame& f, std::uint8_t counter, bool fault) {
  const std::uint16_t heading = get_u16(f, 0);
  if (heading >= kHeadingLimit) {
    return bad_value(MessageKind::gyro, f.id,
                     "heading " + std::to_string(heading) + " (0.01 deg) is outside [0, 36000)");
  }
  const std::uint8_t mode = f.data[4];
  if (mode > kMaxGyroMode) {
    return bad_value(MessageKind::gyro, f.id,
                     "mode " + std::to_string(mode) +
                         " is not one of 0 off, 1 settling, 2 gyrocompass, 3 directional");
  }
  Gyro m;
  m.heading_deg = heading / 100.0;
  const std::int16_t rate = get_i16(f, 2);
  if (rate != kTurnRateNone) m.turn_rate_dps = rate / 100.0;
  m.mode = static_cast<GyroMode>(mode);
  m.settled = (f.data[5] & kSettledBit) != 0;
  m.fault = fault;
  m.counter = counter;
  return Message(m);
}

DecodeResult decode_fluxvalve(const RawFrame& f, std::uint8_t counter, bool fault) {
  Fluxvalve m;
  m.sin_raw = get_i16(f, 0);
  m.cos_raw = get_i16(f, 2);
  if (m.sin_raw == 0 && m.cos_raw == 0) {
    return bad_value(MessageKind::fluxvalve, f.id, "sine and cosine are both 0: no heading (dead sensor?)");
  }
  m.fault = fault;
  m.counter = counter;
  return Message(m);
}

DecodeResult decode_mag3(const RawFrame& f, std::uint8_t counter, bool fault) {
  Mag3 m;
  m.bx_nt = get_i16(f, 0) * 10.0;
  m.by_nt = get_i16(f, 2) * 10.0;
  m.bz_nt = get_i16(f, 4) * 10.0;
  m.fault = fault;
  m.counter = counter;
  return Message(m);
}

DecodeResult decode_attitude(const RawFrame& f, std::uint8_t counter, bool fault) {
  const std::int16_t pitch = get_i16(f, 0);
  const std::int16_t roll = get_i16(f, 2);
  if (pitch < -kPitchLimit || pitch > kPitchLimit) {
    return bad_value(MessageKind::attitude, f.id,
                     "pitch " + std::to_string(pitch) + " (0.01 deg) is outside [-9000, 9000]");
  }
  if (roll < -kRollLimit || roll > kRollLimit) {
    return bad_value(MessageKind::attitude, f.id,
                     "roll " + std::to_string(roll) + " (0.01 deg) is outside [-18000, 18000]");
  }
  Attitude m;
  m.pitch_deg = pitch / 100.0;
  m.roll_deg = roll / 100.0;
  m.fault = fault;
  m.counter = counter;
  return Message(m);
}

DecodeResult decode_baro(const RawFrame& f, std::uint8_t counter, bool fault) {
  Baro m;
  m.pressure_pa = get_u32(f, 0) / 10.0;
  m.temperature_c = get_i16(f, 4) / 100.0;
  m.fault = fault;
  m.counter = counter;
  return Message(m);
}

}  // namespace

Layout::Layout(std::uint32_t base_id) : base_id_(base_id) {
  if (base_id > kMaxBaseId) {
    throw std::invalid_argument("CAN base ID " + hex(base_id) + " is outside [0x000, " + hex(kMaxBaseId) +
                                "]: the six IDs base … base+5 must be 11-bit");
  }
}

std::optional<MessageKind> Layout::kind(std::uint32_t id) const {
  if (id < base_id_ || id - base_id_ >= kMessageCount) return std::nullopt;
  return static_cast<MessageKind>(id - base_id_);
}

std::uint8_t frame_crc(std::uint32_t id, std::span<const std::uint8_t, 7> payload) {
  std::array<std::uint8_t, 9> covered{};
  covered[0] = static_cast<std::uint8_t>(id & 0xFFU);
  covered[1] = static_cast<std::uint8_t>((id >> 8U) & 0xFFU);
  for (std::size_t i = 0; i < payload.size(); ++i) covered[2 + i] = payload[i];
  return crc8_sae_j1850(covered);
}

DecodeResult decode(const Layout& layout, const RawFrame& frame) {
  if (frame.extended) {
    return Rejection{RejectCause::unknown_id, std::nullopt,
                     "extended frame " + hex(frame.id) + ": the PLANS layout uses 11-bit IDs"};
  }
  const std::optional<MessageKind> kind = layout.kind(frame.id);
  if (!kind) {
    return Rejection{RejectCause::unknown_id, std::nullopt,
                     "frame " + hex(frame.id) + ": not a PLANS ID (layout " + hex(layout.id(MessageKind::odometer)) +
                         "-" + hex(layout.id(MessageKind::baro)) + ")"};
  }
  if (frame.rtr) {
    // A remote request for one of our IDs comes from another node, not from the sensor: not an error of
    // the sensor and not data, so it is treated like foreign traffic.
    return Rejection{RejectCause::unknown_id, std::nullopt,
                     "remote frame " + hex(frame.id) + ": PLANS sensors send data frames"};
  }
  if (frame.len != 8) {
    return Rejection{RejectCause::bad_length, kind,
                     frame_name(*kind, frame.id) + ": length " + std::to_string(frame.len) + ", expected 8"};
  }
  const std::uint8_t expected = frame_crc(frame.id, std::span<const std::uint8_t, 7>(frame.data.data(), 7));
  if (frame.data[7] != expected) {
    return Rejection{RejectCause::bad_crc, kind,
                     frame_name(*kind, frame.id) + ": CRC " + hex(frame.data[7]) + ", expected " + hex(expected)};
  }
  const auto counter = static_cast<std::uint8_t>(frame.data[6] & kCounterMask);
  const bool fault = (frame.data[6] & kFaultBit) != 0;
  switch (*kind) {
    case MessageKind::odometer: return decode_odometer(frame, counter, fault);
    case MessageKind::gyro: return decode_gyro(frame, counter, fault);
    case MessageKind::fluxvalve: return decode_fluxvalve(frame, counter, fault);
    case MessageKind::mag3: return decode_mag3(frame, counter, fault);
    case MessageKind::attitude: return decode_attitude(frame, counter, fault);
    case MessageKind::baro: return decode_baro(frame, counter, fault);
  }
  return Rejection{RejectCause::unknown_id, std::nullopt, "unreachable"};
}

RawFrame encode(const Layout& layout, const Odometer& m, std::uint8_t counter) {
  RawFrame f = start_frame(layout, MessageKind::odometer);
  put_u32(f, 0, m.pulse_count);
  put_u16(f, 4, m.sensor_time_ms);
  return finish_frame(f, counter, m.fault, m.reverse);
}

RawFrame encode(const Layout& layout, const Gyro& m, std::uint8_t counter) {
  constexpr auto kind = MessageKind::gyro;
  if (!std::isfinite(m.heading_deg)) bad_input(kind, "heading_deg", m.heading_deg, "a finite angle");
  double heading = std::fmod(m.heading_deg, 360.0);
  if (heading < 0.0) heading += 360.0;
  long long heading_raw = std::llround(heading * 100.0);
  if (heading_raw >= kHeadingLimit) heading_raw -= kHeadingLimit;  // 359.996° rounds to 360.00° = 0.00°
  RawFrame f = start_frame(layout, kind);
  put_u16(f, 0, static_cast<std::uint16_t>(heading_raw));
  const std::int16_t rate =
      m.turn_rate_dps ? to_i16(*m.turn_rate_dps, 100.0, INT16_MIN + 1, INT16_MAX, kind, "turn_rate_dps",
                               "[-327.67, 327.67] deg/s (0x8000 means none: leave the optional empty)")
                      : kTurnRateNone;
  put_i16(f, 2, rate);
  const auto mode = static_cast<std::uint8_t>(m.mode);
  if (mode > kMaxGyroMode) bad_input(kind, "mode", mode, "0 off, 1 settling, 2 gyrocompass, 3 directional");
  f.data[4] = mode;
  f.data[5] = m.settled ? kSettledBit : 0;
  return finish_frame(f, counter, m.fault);
}

RawFrame encode(const Layout& layout, const Fluxvalve& m, std::uint8_t counter) {
  if (m.sin_raw == 0 && m.cos_raw == 0) {
    bad_input(MessageKind::fluxvalve, "sin_raw and cos_raw", 0, "a nonzero vector (both 0 has no heading)");
  }
  RawFrame f = start_frame(layout, MessageKind::fluxvalve);
  put_i16(f, 0, m.sin_raw);
  put_i16(f, 2, m.cos_raw);
  return finish_frame(f, counter, m.fault);
}

RawFrame encode(const Layout& layout, const Mag3& m, std::uint8_t counter) {
  constexpr auto kind = MessageKind::mag3;
  constexpr std::string_view range = "[-327680, 327670] nT";
  RawFrame f = start_frame(layout, kind);
  put_i16(f, 0, to_i16(m.bx_nt, 0.1, INT16_MIN, INT16_MAX, kind, "bx_nt", range));
  put_i16(f, 2, to_i16(m.by_nt, 0.1, INT16_MIN, INT16_MAX, kind, "by_nt", range));
  put_i16(f, 4, to_i16(m.bz_nt, 0.1, INT16_MIN, INT16_MAX, kind, "bz_nt", range));
  return finish_frame(f, counter, m.fault);
}

RawFrame encode(const Layout& layout, const Attitude& m, std::uint8_t counter) {
  constexpr auto kind = MessageKind::attitude;
  RawFrame f = start_frame(layout, kind);
  put_i16(f, 0, to_i16(m.pitch_deg, 100.0, -kPitchLimit, kPitchLimit, kind, "pitch_deg", "[-90, 90] deg"));
  put_i16(f, 2, to_i16(m.roll_deg, 100.0, -kRollLimit, kRollLimit, kind, "roll_deg", "[-180, 180] deg"));
  return finish_frame(f, counter, m.fault);
}

RawFrame encode(const Layout& layout, const Baro& m, std::uint8_t counter) {
  constexpr auto kind = MessageKind::baro;
  RawFrame f = start_frame(layout, kind);
  put_u32(f, 0,
          static_cast<std::uint32_t>(
              to_raw(m.pressure_pa, 10.0, 0, UINT32_MAX, kind, "pressure_pa", "[0, 429496729.5] Pa")));
  put_i16(f, 4,
          to_i16(m.temperature_c, 100.0, INT16_MIN, INT16_MAX, kind, "temperature_c", "[-327.68, 327.67] degC"));
  return finish_frame(f, counter, m.fault);
}

RawFrame encode(const Layout& layout, const Message& message, std::uint8_t counter) {
  return std::visit([&](const auto& m) { return encode(layout, m, counter); }, message);
}

}  // namespace plans::can
