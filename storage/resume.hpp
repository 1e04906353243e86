// At start: resume from the latest snapshot, or cold-start and say why. The decision only; the
// filter grows the covariance over the gap itself (nav::Navigator::resume propagates P at rest with
// the process noise from state.time_s to the time it is given).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include "storage/rows.hpp"

namespace plans::storage {

enum class ColdStartReason {
  none,               // resuming
  no_snapshot,        // the database holds no state
  too_old,            // older than max_age
  from_the_future,    // taken after `now`: the clock was set back, or the snapshot's clock was wrong
  another_vehicle,    // vehicle_id differs
  another_configuration,  // config_fingerprint differs
};
std::string_view name(ColdStartReason reason);

struct ResumeDecision {
  bool resume = false;
  std::optional<nav::NavigatorState> state;  // present iff resume
  // now − the snapshot's time (UTC), ≥ 0 when resuming. Resume the navigator at
  // state->time_s + gap_s on its own clock.
  std::chrono::microseconds gap{0};
  double gap_s = 0;
  ColdStartReason why = ColdStartReason::none;
  std::string message;  // for the log and the events table, e.g. "cold start: the saved state is 2 h 5 min old …"
};

// max_age: the oldest snapshot still resumed (StorageConfig::resume_max_age_s). A snapshot exactly
// max_age old is resumed. Checks in this order: present, vehicle, configuration, not in the future,
// age.
ResumeDecision decide(const std::optional<SnapshotRow>& snapshot, UtcTime now, std::chrono::microseconds max_age,
                      std::string_view vehicle_id, std::string_view config_fingerprint);

// A short, stable fingerprint of a configuration: FNV-1a 64 of the text, as 16 hex digits. Feed it the
// settings a stored state depends on, written out canonically (the daemon's job), so a changed
// sensor layout or filter setting is not resumed into.
std::string config_fingerprint(std::string_view canonical_text);

// "2 h 5 min", "45 s", "3 d 4 h", for messages.
std::string describe_duration(std::chrono::microseconds d);

}  // namespace plans::storage
