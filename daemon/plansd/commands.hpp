// The operator's commands into the filter: POST /api/v1/fix (a manual fix), /api/v1/start (the
// start position), /api/v1/mode (gyro mode, odometer-invalid; GET: the modes now), /api/v1/dg-reset,
// and GET /api/v1/calibration (the calibrations in force and their history). api/README.md,
// "Operator commands".
#pragma once

#include "daemon/plansd/operator.hpp"

namespace plans::plansd {

void add_command_endpoints(api::ApiServer& server, OperatorContext& context);

}  // namespace plans::plansd
