file(GLOB PLANSCTL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(plansctl ${PLANSCTL_SOURCES})
# plans_cli (tools/cli): option parsing and the command table, shared with plans-sim; plans_storage:
# plansctl calibration writes and reads the database.
# plans_daemon: plansctl smooth writes its CSV with plansd's --track-csv format.
target_link_libraries(plansctl PRIVATE plans_cli plans_geodata plans_nmea plans_api plans_storage plans_records plans_daemon
                      nlohmann_json::nlohmann_json)
plans_warnings(plansctl)
# Programs land at the top of the build tree, beside build/share/plans, as in an install prefix.
set_target_properties(plansctl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS plansctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
