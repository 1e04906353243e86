#include "daemon/plansd/operator.hpp"

#include "daemon/plansd/steering.hpp"
#include "daemon/plansd/commands.hpp"

namespace plans::plansd {

void add_operator_endpoints(api::ApiServer& server, OperatorContext& context) {
  add_waypoint_endpoints(server, context);
  add_command_endpoints(server, context);
  add_export_endpoints(server, context);
  add_calibration_drive_endpoints(server, context);
}

}  // namespace plans::plansd
