#include "daemon/plansd/operator.hpp"

#include "daemon/plansd/steering.hpp"

namespace plans::plansd {

void add_operator_endpoints(api::ApiServer& server, OperatorContext& context) {
  add_waypoint_endpoints(server, context);
}

}  // namespace plans::plansd
