# The scenario simulator: truth, sensors with the report's error models, a Transit-type
# constellation, and the Monte Carlo that drives the real filter (plans_filter).
file(GLOB PLANS_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_sim STATIC ${PLANS_SIM_SOURCES})
target_include_directories(plans_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plans_sim PUBLIC plans_filter plans_geodata plans_can plans_nmea)
plans_warnings(plans_sim)

file(GLOB PLANS_SIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(plans-sim ${PLANS_SIM_CLI_SOURCES})
# plans_cli (tools/cli): option parsing and the command table, shared with plansctl.
target_link_libraries(plans-sim PRIVATE plans_sim plans_cli nlohmann_json::nlohmann_json)
plans_warnings(plans-sim)
set_target_properties(plans-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS plans-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
