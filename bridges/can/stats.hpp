// Frame counters by cause, per message: what the daemon's health API reports as "frames" and
// "errors" for each CAN sensor. Plain counters; the owner (the CAN bridge thread) updates them and
// publishes copies.
#pragma once

#include "bridges/can/codec.hpp"
#include "bridges/can/counter.hpp"
#include "bridges/can/frames.hpp"

#include <array>
#include <cstdint>

namespace plans::can {

/// Counts for one message (one CAN ID of the layout).
struct MessageStats {
  std::uint64_t frames = 0;          // every frame received with this message's ID, accepted or not
  std::uint64_t bad_length = 0;      // rejected: DLC not 8
  std::uint64_t bad_crc = 0;         // rejected: CRC mismatch
  std::uint64_t bad_value = 0;       // rejected: a field out of range
  std::uint64_t counter_repeat = 0;  // accepted, but the rolling counter repeated the previous frame's
  std::uint64_t counter_skip = 0;    // accepted, but the rolling counter skipped (one per event)

  /// Frames that reached the filter.
  std::uint64_t accepted() const { return frames - rejected(); }
  std::uint64_t rejected() const { return bad_length + bad_crc + bad_value; }
  /// Everything wrong with this sensor's frames: rejections plus counter anomalies.
  std::uint64_t errors() const { return rejected() + counter_repeat + counter_skip; }

  friend bool operator==(const MessageStats&, const MessageStats&) = default;
};

/// Counts for the whole layout. Frames whose ID is not one of the layout's (unknown_id, including
/// extended and remote frames) belong to no message and are counted once, here.
struct CanStats {
  std::array<MessageStats, kMessageCount> messages{};
  std::uint64_t unknown_id = 0;

  MessageStats& operator[](MessageKind kind) { return messages[static_cast<std::size_t>(kind)]; }
  const MessageStats& operator[](MessageKind kind) const { return messages[static_cast<std::size_t>(kind)]; }

  /// Count the outcome of decode().
  void record(const DecodeResult& result) {
    const auto kind = result.kind();
    if (!kind) {
      ++unknown_id;
      return;
    }
    MessageStats& m = (*this)[*kind];
    ++m.frames;
    if (result.ok()) return;
    switch (result.rejection().cause) {
      case RejectCause::unknown_id: break;  // has no kind: counted above
      case RejectCause::bad_length: ++m.bad_length; break;
      case RejectCause::bad_crc: ++m.bad_crc; break;
      case RejectCause::bad_value: ++m.bad_value; break;
    }
  }

  /// Count the counter check of an accepted frame of `kind`.
  void record(MessageKind kind, const CounterCheck& check) {
    MessageStats& m = (*this)[kind];
    switch (check.status) {
      case CounterStatus::ok: break;
      case CounterStatus::repeated: ++m.counter_repeat; break;
      case CounterStatus::skipped: ++m.counter_skip; break;
    }
  }

  friend bool operator==(const CanStats&, const CanStats&) = default;
};

}  // namespace plans::can
