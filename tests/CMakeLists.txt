find_package(GTest REQUIRED)
include(GoogleTest)

# Test data that is not shipped with the product (NOAA test values, a second elevation grid).
set(PLANS_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# One test program per test source file; every TEST becomes its own ctest entry.
function(plans_add_tests dir)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.cpp)
  foreach(src IN LISTS sources)
    get_filename_component(name ${src} NAME_WE)
    set(target ${dir}_${name})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
    target_compile_definitions(${target} PRIVATE
      PLANS_TEST_DATA_DIR="${PLANS_TEST_DATA_DIR}"
      PLANS_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
      PLANS_BINARY_DIR="${PROJECT_BINARY_DIR}"
      PLANS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    plans_warnings(${target})
    gtest_discover_tests(${target} TEST_PREFIX "${dir}." DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "PLANS_DATA_DIR=${PLANS_DATA_BUILD_DIR}")
  endforeach()
endfunction()

plans_add_tests(filter LIBS plans_filter)
plans_add_tests(geodata LIBS plans_geodata GDAL::GDAL)  # the tests write rasters with GDAL
plans_add_tests(sim LIBS plans_sim)
add_dependencies(sim_test_record plans-sim)  # it runs the program
target_link_libraries(sim_test_record_calibration PRIVATE nlohmann_json::nlohmann_json)  # reads the truth file
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  target_compile_definitions(sim_test_report_bar PRIVATE PLANS_SANITIZE_BUILD=1)
endif()
plans_add_tests(bus LIBS plans_bus)
plans_add_tests(daemon LIBS plans_daemon)
# The calibration drives over a session the simulator records (and its truth file, read as JSON).
target_link_libraries(daemon_test_calibration_session PRIVATE plans_sim nlohmann_json::nlohmann_json)
plans_add_tests(storage LIBS plans_storage)
# Bridge and edge tests: one folder per library, present once the library is.
foreach(sub io nmea can socketcan serial config api cli)
  if(TARGET plans_${sub})
    plans_add_tests(${sub} LIBS plans_${sub})
  endif()
endforeach()
# System tests: plansd and plans-sim as processes, the real HTTP API.
if(TARGET plansd)
  file(GLOB system_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/system/test_*.cpp)
  plans_add_tests(system LIBS plans_daemon nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB util)
  foreach(src IN LISTS system_sources)
    get_filename_component(name ${src} NAME_WE)
    add_dependencies(system_${name} plansd plans-sim plansctl)
    target_compile_definitions(system_${name} PRIVATE PLANSD="$<TARGET_FILE:plansd>"
                               PLANS_SIM="$<TARGET_FILE:plans-sim>" PLANSCTL="$<TARGET_FILE:plansctl>")
  endforeach()
  # The daemon on vcan0, inside User-Mode Linux (tests/uml/run-in-uml). Not in the Sanitize build:
  # ASan cannot run in UML's 512 GiB address space (tests/socketcan/vcan.cmake), and plansd there
  # is an ASan program; the release build runs it.
  if(NOT CMAKE_BUILD_TYPE STREQUAL "Sanitize")
    add_executable(system_vcan_plansd system/vcan_plansd.cpp)
    target_link_libraries(system_vcan_plansd PRIVATE plans_daemon nlohmann_json::nlohmann_json
                          PkgConfig::CPP_HTTPLIB util GTest::gtest GTest::gtest_main)
    target_compile_definitions(system_vcan_plansd PRIVATE PLANSD="$<TARGET_FILE:plansd>"
                               PLANS_SIM="$<TARGET_FILE:plans-sim>")
    add_dependencies(system_vcan_plansd plansd plans-sim)
    plans_warnings(system_vcan_plansd)
    add_test(NAME system.vcan.plansd
             COMMAND ${PROJECT_SOURCE_DIR}/tests/uml/run-in-uml --timeout 200 -- $<TARGET_FILE:system_vcan_plansd>)
    set_tests_properties(system.vcan.plansd PROPERTIES TIMEOUT 240 LABELS vcan SKIP_RETURN_CODE 77
                         ENVIRONMENT "PLANS_DATA_DIR=${PLANS_DATA_BUILD_DIR}")
  endif()
endif()
# Tests that need a kernel with vcan: run inside User-Mode Linux (tests/uml/run-in-uml).
include(${CMAKE_CURRENT_SOURCE_DIR}/socketcan/vcan.cmake OPTIONAL)
add_subdirectory(tools)
