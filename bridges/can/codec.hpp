// The PLANS CAN layout: decoding received frames into the message structs of frames.hpp and encoding
// them back (for the simulator, test rigs and replay tools). Contract: docs/interfaces.md "CAN".
//
// Every sensor frame is a classic data frame with an 11-bit ID and 8 bytes:
//   bytes 0–5  the message's fields, little-endian (see frames.hpp)
//   byte 6     low nibble = rolling counter (0–15, +1 per frame), high nibble = flags
//              (bit 4 reverse, ODOMETER only; bit 5 sensor fault; bits 6–7 reserved, sent as 0)
//   byte 7     CRC-8/SAE-J1850 over [ID & 0xFF, ID >> 8, byte 0 … byte 6]
// Reserved bytes and bits are sent as 0 and ignored on receipt, so a sensor may add flags later.
#pragma once

#include "bridges/can/frames.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace plans::can {

/// Where the six messages sit in the 11-bit ID space: base, base+1, … base+5 (MessageKind order).
class Layout {
 public:
  static constexpr std::uint32_t kDefaultBaseId = 0x300;
  static constexpr std::uint32_t kMaxBaseId = 0x7FF - (kMessageCount - 1);  // 0x7FA: base+5 must fit 11 bits

  /// Throws std::invalid_argument naming the base ID and the allowed range when base+5 exceeds 0x7FF.
  explicit Layout(std::uint32_t base_id = kDefaultBaseId);

  std::uint32_t base_id() const { return base_id_; }
  std::uint32_t id(MessageKind kind) const { return base_id_ + static_cast<std::uint32_t>(kind); }
  /// The message a standard ID carries, or empty when the ID is not one of the layout's six.
  std::optional<MessageKind> kind(std::uint32_t id) const;

  friend bool operator==(const Layout&, const Layout&) = default;

 private:
  std::uint32_t base_id_;
};

/// Why a frame was not decoded. Only `unknown_id` is normal traffic on a shared bus; the others mean
/// a frame with one of our IDs that must not reach the filter.
enum class RejectCause : std::uint8_t {
  unknown_id,  // not one of the layout's IDs (also: extended-ID and remote frames, which the layout never uses)
  bad_length,  // DLC is not 8
  bad_crc,     // byte 7 is not the CRC of the ID and bytes 0–6
  bad_value,   // CRC right but a field out of its range (gyro heading ≥ 36000, gyro mode > 3,
               // flux-valve sine and cosine both 0, pitch beyond ±90°, roll beyond ±180°)
};

/// "unknown_id", "bad_length", "bad_crc", "bad_value" (the names of the stats counters).
constexpr std::string_view to_string(RejectCause cause) {
  switch (cause) {
    case RejectCause::unknown_id: return "unknown_id";
    case RejectCause::bad_length: return "bad_length";
    case RejectCause::bad_crc: return "bad_crc";
    case RejectCause::bad_value: return "bad_value";
  }
  return "?";
}

struct Rejection {
  RejectCause cause = RejectCause::unknown_id;
  std::optional<MessageKind> kind;  // the message the ID belongs to; empty for unknown_id
  std::string message;              // for logs: names the frame, the field and what was expected
};

/// Either a decoded message or why the frame was rejected.
class DecodeResult {
 public:
  // Implicit on purpose: decode() returns either alternative directly.
  DecodeResult(Message message) : value_(std::move(message)) {}
  DecodeResult(Rejection rejection) : value_(std::move(rejection)) {}

  bool ok() const { return std::holds_alternative<Message>(value_); }
  /// Precondition: ok().
  const Message& message() const { return std::get<Message>(value_); }
  /// Precondition: !ok().
  const Rejection& rejection() const { return std::get<Rejection>(value_); }
  /// The message kind of the frame's ID, accepted or not; empty for unknown IDs.
  std::optional<MessageKind> kind() const {
    return ok() ? std::optional<MessageKind>(kind_of(message())) : rejection().kind;
  }

 private:
  std::variant<Message, Rejection> value_;
};

/// Decode one received frame. Checks, in order: ID (standard data frame of the layout), length 8, CRC,
/// field ranges. Does not check the rolling counter (that needs history: see counter.hpp).
DecodeResult decode(const Layout& layout, const RawFrame& frame);

/// Encode a message as the sensor would send it, with rolling counter `counter` (taken mod 16, so a
/// sender may just increment a byte; the struct's own `counter` field is ignored) and the CRC.
/// Heading is normalised into [0, 360) before rounding to 0.01°. Other values are rounded to the
/// wire resolution; a value the decoder would reject or the wire cannot hold (NaN, out of range)
/// throws std::invalid_argument naming the message, the field, the value and the allowed range.
RawFrame encode(const Layout& layout, const Odometer& message, std::uint8_t counter);
RawFrame encode(const Layout& layout, const Gyro& message, std::uint8_t counter);
RawFrame encode(const Layout& layout, const Fluxvalve& message, std::uint8_t counter);
RawFrame encode(const Layout& layout, const Mag3& message, std::uint8_t counter);
RawFrame encode(const Layout& layout, const Attitude& message, std::uint8_t counter);
RawFrame encode(const Layout& layout, const Baro& message, std::uint8_t counter);
RawFrame encode(const Layout& layout, const Message& message, std::uint8_t counter);

/// The CRC byte 7 must hold for a frame with standard ID `id` and bytes 0–6 `payload`.
std::uint8_t frame_crc(std::uint32_t id, std::span<const std::uint8_t, 7> payload);

}  // namespace plans::can
