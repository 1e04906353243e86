#include "daemon/plansd/operator.hpp"

namespace plans::plansd {

void add_operator_endpoints(api::ApiServer& server, OperatorContext& context) {
  (void)server;
  (void)context;
  add_calibration_drive_endpoints(server, context);
}

}  // namespace plans::plansd
