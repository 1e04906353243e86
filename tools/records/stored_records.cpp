#include "tools/records/stored_records.hpp"

#include <limits>

#include "storage/reader.hpp"

namespace plans::records {
namespace {

// One record more than asked says whether a next page exists, and where it starts.
int one_more(int limit) { return limit == std::numeric_limits<int>::max() ? limit : limit + 1; }

template <typename Record, typename Row, typename Convert>
api::RecordPage<Record> page_of(std::vector<Row> rows, int limit, Convert convert) {
  api::RecordPage<Record> page;
  if (rows.size() > static_cast<std::size_t>(limit)) {
    page.next_since = rows[static_cast<std::size_t>(limit)].time;
    rows.resize(static_cast<std::size_t>(limit));
  }
  for (const Row& r : rows) page.items.push_back(convert(r));
  return page;
}

}  // namespace

api::TrackPage StoredRecords::query(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until,
                                    int limit, bool smoothed) const {
  const auto page = storage::Reader(database_).query_track(since, until, limit, smoothed);
  api::TrackPage out;
  for (const auto& r : page.rows) {
    out.points.push_back({r.time, r.lat_deg, r.lon_deg, r.height_m, r.heading_deg, r.speed_mps, r.sigma_north_m,
                          r.sigma_east_m});
  }
  out.next_since = page.next_since;
  return out;
}

api::FixPage StoredRecords::query_fixes(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until,
                                        int limit) const {
  return page_of<api::FixRecord>(storage::Reader(database_).query_fixes(since, until, one_more(limit)), limit,
                                 [](const storage::FixRow& f) {
                                   return api::FixRecord{f.time, std::string(storage::name(f.source)), f.lat_deg,
                                                         f.lon_deg, f.sigma_m, f.innovation_north_m,
                                                         f.innovation_east_m, f.test_ratio, f.accepted, f.reason};
                                 });
}

api::EventPage StoredRecords::query_events(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until,
                                           int limit) const {
  return page_of<api::EventRecord>(storage::Reader(database_).query_events(since, until, one_more(limit)), limit,
                                   [](const storage::EventRow& e) {
                                     return api::EventRecord{e.time, std::string(storage::name(e.kind)), e.detail};
                                   });
}

}  // namespace plans::records
