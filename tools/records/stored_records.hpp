// The stored record (track, fixes, events) of a PLANS database as the API's pages: what plansd's
// /track, /fixes and /events answer, and what `plansctl track|fixes|events --db FILE` prints
// offline, so both read the file one way and print one format.
#pragma once

#include <filesystem>
#include <optional>

#include "api/records.hpp"
#include "api/track.hpp"

namespace plans::records {

class StoredRecords : public api::TrackSource, public api::RecordSource {
 public:
  // Nothing is opened here: every query opens the file read-only (storage::Reader), so the file
  // may be created, replaced or recreated meanwhile. A query on a missing or foreign file throws
  // storage::StorageError naming it.
  explicit StoredRecords(std::filesystem::path database) : database_(std::move(database)) {}

  api::TrackPage query(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until, int limit,
                       bool smoothed) const override;
  api::FixPage query_fixes(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until,
                           int limit) const override;
  api::EventPage query_events(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until,
                              int limit) const override;

  const std::filesystem::path& database() const { return database_; }

 private:
  std::filesystem::path database_;
};

}  // namespace plans::records
