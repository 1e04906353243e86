// plansd's memory: the SQLite database (storage/) wired to the filter. At start it opens (or
// refuses) the file and decides whether to resume from the latest snapshot; while running the
// filter's 1 Hz track and periodic full state go to the writer thread; the API's /track reads it.
#pragma once

#include <memory>
#include <string>

#include "api/track.hpp"
#include "daemon/config/config.hpp"
#include "daemon/core/filter_core.hpp"
#include "daemon/core/log.hpp"
#include "storage/reader.hpp"
#include "storage/writer.hpp"

namespace plans::plansd {

class Persistence : public api::TrackSource {
 public:
  // Opens or creates the database (throws storage::UnusableDatabase with a clear message when it is
  // refused), decides the start (resume or cold start, written into core), starts the writer.
  Persistence(const config::DaemonConfig& config, daemon::CoreConfig& core, daemon::Logger& log);
  ~Persistence() override;

  void track(const daemon::TrackPoint& p);
  void state(const nav::NavigatorState& s, std::optional<bus::UtcTime> utc);
  // For the filter's health: the writer's state as (health, problems, "ok" or the fault).
  std::tuple<bus::Health, std::vector<std::string>, std::string> health() const;
  bool flush();
  api::TrackPage query(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until,
                       int limit) const override;

 private:
  std::filesystem::path path_;
  std::string vehicle_, fingerprint_;
  std::unique_ptr<storage::Writer> writer_;
};

// Which vehicle and which configuration a snapshot belongs to.
std::string vehicle_id();
std::string config_fingerprint(const config::DaemonConfig& c);

}  // namespace plans::plansd
