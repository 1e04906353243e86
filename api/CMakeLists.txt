# The HTTP/JSON API of plansd (/api/v1/...) and the JSON form of the filter's snapshot. JSON and HTTP
# live here, never in filter/ or bus/.
# The OpenAPI document (GET /api/v1/openapi.json) is a source file, built into the library: a
# change to it re-runs this configuration, which writes it into a raw string literal.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json PLANS_OPENAPI_JSON)
if(PLANS_OPENAPI_JSON MATCHES "\\)plans_openapi\"")
  message(FATAL_ERROR "api/openapi.json contains the raw string's delimiter )plans_openapi\"")
endif()
configure_file(openapi.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/openapi.cpp @ONLY)
add_library(plans_api STATIC
  auth.cpp
  endpoints.cpp
  export.cpp
  export_endpoints.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/openapi.cpp
  http_server.cpp
  json.cpp
  metrics.cpp
  routes.cpp
  server.cpp
  stream.cpp
  time.cpp
  waypoints.cpp)
target_include_directories(plans_api PUBLIC ${PROJECT_SOURCE_DIR})
# Debian packages cpp-httplib as a compiled library (libcpp-httplib.so) whose header declares classes
# whose layout depends on the OpenSSL/zlib/Brotli switches it was built with; its pkg-config file
# carries those defines, so the header is only ever used through it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(Threads REQUIRED)
target_link_libraries(plans_api PUBLIC plans_bus plans_filter nlohmann_json::nlohmann_json
                      PkgConfig::CPP_HTTPLIB Threads::Threads)
# The GPX import parses XML with GDAL's CPL mini-XML (GDAL is the product's reader of data files).
target_link_libraries(plans_api PRIVATE GDAL::GDAL)
plans_warnings(plans_api)
