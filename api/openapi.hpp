// The OpenAPI 3.1 document of the whole API (api/openapi.json in the source tree, built into the
// program by api/CMakeLists.txt), served at GET /api/v1/openapi.json.
#pragma once

#include <string_view>

namespace plans::api {

// The document's text, exactly as in api/openapi.json.
std::string_view openapi_document();

}  // namespace plans::api
