// The track exports (GET /api/v1/track.geojson, /api/v1/track.gpx; api/export_endpoints.hpp) over
// plansd's database.
#include "api/export_endpoints.hpp"
#include "daemon/plansd/operator.hpp"
#include "daemon/plansd/persistence.hpp"

namespace plans::plansd {

void add_export_endpoints(api::ApiServer& server, OperatorContext& context) {
  for (auto& e : api::track_export_endpoints(&context.storage)) server.add(std::move(e));
}

}  // namespace plans::plansd
