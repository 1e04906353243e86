// Where GET /api/v1/fixes and /api/v1/events read the stored fixes and events from, paged like
// /track. The API defines the interface; plansd implements it over storage/, plansctl's offline
// reading (--db) fills the same pages from the file.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bus/snapshot.hpp"

namespace plans::api {

// A position fix received and what the filter made of it (storage's fixes table).
struct FixRecord {
  bus::UtcTime time;           // of the fix: a Transit-type fix's time of closest approach
  std::string source;          // "transit", "gnss"
  double lat_deg = 0, lon_deg = 0;  // as received, WGS84
  double sigma_m = 0;          // 1σ horizontal error the filter assumed, m (NaN: unknown → null)
  double innovation_north_m = 0, innovation_east_m = 0;  // fix − prediction, m (NaN → null)
  double test_ratio = 0;       // innovation² / gate²: ≤ 1 passes the gate
  bool accepted = false;
  std::string reason;          // why rejected; empty when accepted
};

// Something the daemon did or saw (storage's events table): kind as stored ("restart",
// "cold_start", "mode_change", "sensor_fault", "retention", …), detail for a person.
struct EventRecord {
  bus::UtcTime time;
  std::string kind;
  std::string detail;
};

template <typename Record>
struct RecordPage {
  std::vector<Record> items;  // oldest first
  // Set when the page stopped at its limit: the time of the first record not returned, to pass
  // back as `since` (records sharing that time with returned ones come again).
  std::optional<bus::UtcTime> next_since;
};
using FixPage = RecordPage<FixRecord>;
using EventPage = RecordPage<EventRecord>;

class RecordSource {
 public:
  virtual ~RecordSource() = default;
  // since <= time <= until (an absent bound is open), oldest first, at most `limit` (1..10000,
  // validated by the caller). Safe for concurrent calls; throws std::exception on a storage failure
  // (the API answers 500 with its message).
  virtual FixPage query_fixes(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until,
                              int limit) const = 0;
  virtual EventPage query_events(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until,
                                 int limit) const = 0;
};

}  // namespace plans::api
