# The outputs other vehicle software reads (docs/integration.md): the gpsd protocol server and NMEA
# 0183 over TCP, both from the filter's published snapshot, each on its own thread.
add_library(plans_outputs STATIC
  fix.cpp
  gpsd_json.cpp
  gpsd_server.cpp
  nmea_out.cpp
  nmea_server.cpp
  tcp_fanout.cpp)
target_include_directories(plans_outputs PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(plans_outputs PUBLIC plans_bus plans_nmea plans_api nlohmann_json::nlohmann_json
                      Threads::Threads)
plans_warnings(plans_outputs)
