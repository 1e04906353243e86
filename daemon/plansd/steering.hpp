// Steering along the operator's route: the stored waypoints and route (storage/waypoints.hpp), the
// filter's latest solution, the leg geometry (filter/steer.hpp), and the arrivals that move the
// route on. A thread of its own checks for arrival and publishes `event: steer` once a second while
// a route is active, so the route advances whether or not anyone is asking.
#pragma once

#include <mutex>
#include <optional>
#include <thread>

#include "api/json.hpp"
#include "api/stream.hpp"
#include "bus/snapshot.hpp"
#include "daemon/core/log.hpp"
#include "daemon/plansd/operator.hpp"
#include "filter/steer.hpp"
#include "storage/waypoints.hpp"

namespace plans::plansd {

class Persistence;

class Steering {
 public:
  // Opens the waypoint store on the daemon's database (config.storage.database). Every reference
  // must outlive this object.
  Steering(const config::DaemonConfig& config, const bus::SnapshotPublisher& publisher, api::StreamHub& stream,
           Persistence& events, daemon::Logger& log);
  ~Steering();  // stops the thread
  Steering(const Steering&) = delete;
  Steering& operator=(const Steering&) = delete;

  storage::WaypointStore& store() { return store_; }
  // Starts the 1 Hz loop.
  void start();
  // The /steer document now, after moving the route past every waypoint reached (each an event:
  // stored, published as `event: event`, logged). {"leg": null} without a route or at its end;
  // ApiError 503 before the filter has a solution.
  api::Json steer_now();

 private:
  void run(std::stop_token stop);
  // The latest solution's position, heading (NaN when the heading is not initialised) and speed;
  // none before a solution.
  struct Fix {
    steer::GeoPoint at;
    double heading_deg = 0;
    double speed_mps = 0;
    api::Json time;
    std::optional<bus::UtcTime> utc;
  };
  std::optional<Fix> solution() const;
  void arrived(int leg, int legs, const storage::WaypointRow& to, steer::Arrival how, double distance_m,
               const Fix& fix);

  storage::WaypointStore store_;
  const bus::SnapshotPublisher& publisher_;
  api::StreamHub& stream_;
  Persistence& events_;
  daemon::Logger& log_;
  std::mutex mutex_;  // one arrival check at a time: an arrival is recorded once
  std::jthread thread_;
};

// GET/POST /api/v1/waypoints, GET/PUT/DELETE /api/v1/waypoints/{id}, GET/PUT /api/v1/route,
// GET /api/v1/steer, GET/POST /api/v1/waypoints.gpx (api/README.md), and the steering loop.
void add_waypoint_endpoints(api::ApiServer& server, OperatorContext& context);

}  // namespace plans::plansd
