// Rolling-counter check, per CAN ID. Every PLANS sensor frame carries a 4-bit counter (byte 6 low
// nibble) that the sensor increments by one per frame, mod 16. A counter equal to the previous one
// means the frame was repeated (a stuck sender or a duplicated frame); a jump of n+1 means n frames
// were lost. Neither stops the frame: the contract lets only a wrong CRC or length keep a frame from
// the filter, so this check reports and counts.
//
// Feed it only frames that decoded (a frame with a wrong CRC has no trustworthy counter). Ambiguity
// inherent to 4 bits: 15 lost frames look like a repeat, 16 lost frames look like no loss.
#pragma once

#include <cstdint>
#include <map>
#include <string_view>

namespace plans::can {

enum class CounterStatus : std::uint8_t {
  ok,        // previous + 1 (mod 16), or the first frame of this ID since start or reset
  repeated,  // same as the previous frame's counter
  skipped,   // previous + 1 + n: n frames lost (n = 1 … 14)
};

/// "ok", "repeated", "skipped".
constexpr std::string_view to_string(CounterStatus status) {
  switch (status) {
    case CounterStatus::ok: return "ok";
    case CounterStatus::repeated: return "repeated";
    case CounterStatus::skipped: return "skipped";
  }
  return "?";
}

struct CounterCheck {
  CounterStatus status = CounterStatus::ok;
  std::uint8_t missed = 0;  // frames lost before this one (1 … 14) when status is skipped, else 0

  friend bool operator==(const CounterCheck&, const CounterCheck&) = default;
};

/// How many checks ended in each status, and the frames the skips imply were lost.
struct CounterTotals {
  std::uint64_t ok = 0;
  std::uint64_t repeated = 0;
  std::uint64_t skipped = 0;        // skip events
  std::uint64_t frames_missed = 0;  // sum of `missed` over the skip events

  friend bool operator==(const CounterTotals&, const CounterTotals&) = default;
};

class CounterChecker {
 public:
  /// Check the counter of a frame with ID `id` (only its low 4 bits are used) and remember it as the
  /// latest for that ID.
  CounterCheck check(std::uint32_t id, std::uint8_t counter);

  /// Forget every ID's last counter (e.g. after the interface was reopened: frames were certainly
  /// lost, and that is not the sensor's fault). The next frame of each ID is ok. Totals are kept.
  void reset();
  /// Forget one ID's last counter.
  void reset(std::uint32_t id);

  /// Totals over all IDs, and for one ID (zeros for an ID never seen).
  const CounterTotals& totals() const { return totals_; }
  CounterTotals totals(std::uint32_t id) const;

 private:
  struct PerId {
    bool has_last = false;
    std::uint8_t last = 0;
    CounterTotals totals;
  };
  std::map<std::uint32_t, PerId> ids_;
  CounterTotals totals_;
};

}  // namespace plans::can
