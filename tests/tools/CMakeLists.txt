# Integration tests of the command-line tools: they run the built programs as a user would.
add_executable(tools_test_plansctl test_plansctl.cpp)
target_link_libraries(tools_test_plansctl PRIVATE nlohmann_json::nlohmann_json GTest::gtest
                      GTest::gtest_main)
target_compile_definitions(tools_test_plansctl PRIVATE
  PLANSCTL="$<TARGET_FILE:plansctl>" PLANS_TEST_DATA_DIR="${PLANS_TEST_DATA_DIR}")
add_dependencies(tools_test_plansctl plansctl)
plans_warnings(tools_test_plansctl)
gtest_discover_tests(tools_test_plansctl TEST_PREFIX "tools." DISCOVERY_TIMEOUT 60)

add_executable(tools_test_plansctl_nmea test_plansctl_nmea.cpp)
target_link_libraries(tools_test_plansctl_nmea PRIVATE nlohmann_json::nlohmann_json GTest::gtest
                      GTest::gtest_main)
target_compile_definitions(tools_test_plansctl_nmea PRIVATE
  PLANSCTL="$<TARGET_FILE:plansctl>" PLANS_TEST_DATA_DIR="${PLANS_TEST_DATA_DIR}")
add_dependencies(tools_test_plansctl_nmea plansctl)
plans_warnings(tools_test_plansctl_nmea)
gtest_discover_tests(tools_test_plansctl_nmea TEST_PREFIX "tools." DISCOVERY_TIMEOUT 60)

# The API client commands against a real ApiServer started inside the test.
add_executable(tools_test_plansctl_client test_plansctl_client.cpp)
target_link_libraries(tools_test_plansctl_client PRIVATE plans_api nlohmann_json::nlohmann_json
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(tools_test_plansctl_client PRIVATE PLANSCTL="$<TARGET_FILE:plansctl>")
add_dependencies(tools_test_plansctl_client plansctl)
plans_warnings(tools_test_plansctl_client)
gtest_discover_tests(tools_test_plansctl_client TEST_PREFIX "tools." DISCOVERY_TIMEOUT 60)

# plansctl calibration against real SQLite files, read back with the storage library.
add_executable(tools_test_plansctl_calibration test_plansctl_calibration.cpp)
target_link_libraries(tools_test_plansctl_calibration PRIVATE plans_storage nlohmann_json::nlohmann_json
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(tools_test_plansctl_calibration PRIVATE PLANSCTL="$<TARGET_FILE:plansctl>")
add_dependencies(tools_test_plansctl_calibration plansctl)
plans_warnings(tools_test_plansctl_calibration)
gtest_discover_tests(tools_test_plansctl_calibration TEST_PREFIX "tools." DISCOVERY_TIMEOUT 60)
