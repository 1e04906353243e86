#include "daemon/plansd/operator.hpp"

namespace plans::plansd {

void add_operator_endpoints(api::ApiServer& server, OperatorContext& context) {
  add_export_endpoints(server, context);
}

}  // namespace plans::plansd
