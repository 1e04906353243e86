find_package(GTest REQUIRED)
include(GoogleTest)

# Test data that is not shipped with the product (NOAA test values, a second elevation grid).
set(PLANS_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Where the system tests log their exchanges with the API (tests/system/plansd_process.hpp,
# log_exchange), one file per test program, for the OpenAPI check at the end (below).
set(PLANS_API_LOG_DIR ${PROJECT_BINARY_DIR}/api-log)

# One test program per test source file; every TEST becomes its own ctest entry. API_LOG: the
# program's tests log their API traffic (PLANS_API_LOG) and the OpenAPI check runs after them.
function(plans_add_tests dir)
  cmake_parse_arguments(ARG "API_LOG" "" "LIBS" ${ARGN})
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
    set(api_log_properties)
    if(ARG_API_LOG)
      set(api_log_properties ENVIRONMENT_MODIFICATION "PLANS_API_LOG=set:${PLANS_API_LOG_DIR}/${target}.jsonl"
                             FIXTURES_REQUIRED api_log)
    endif()
    gtest_discover_tests(${target} TEST_PREFIX "${dir}." DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "PLANS_DATA_DIR=${PLANS_DATA_BUILD_DIR}" ${api_log_properties})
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
foreach(sub io nmea can socketcan serial config api cli outputs)
  if(TARGET plans_${sub})
    plans_add_tests(${sub} LIBS plans_${sub})
  endif()
endforeach()
# System tests: plansd and plans-sim as processes, the real HTTP API.
if(TARGET plansd)
  file(GLOB system_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/system/test_*.cpp)
  plans_add_tests(system API_LOG LIBS plans_daemon nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB util)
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
# The OpenAPI document (api/openapi.json): valid OpenAPI 3.1; the validator fails a wrong answer;
# and, after the system tests (the fixture api_log: cleared first, checked last), every answer
# they logged is one the document describes. Debian's python3 and python3-jsonschema, not whatever
# python3 comes first on PATH.
find_program(PLANS_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(PLANS_PYTHON3)
  set(validate ${CMAKE_CURRENT_SOURCE_DIR}/openapi/validate_api_log.py)
  add_test(NAME openapi.document COMMAND ${PLANS_PYTHON3} ${validate} --document ${PROJECT_SOURCE_DIR}/api/openapi.json
                                        --check-document)
  add_test(NAME openapi.validator COMMAND ${PLANS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/openapi/test_validator.py)
  set_tests_properties(openapi.validator PROPERTIES ENVIRONMENT "PLANS_OPENAPI=${PROJECT_SOURCE_DIR}/api/openapi.json")
  add_test(NAME openapi.log.clear COMMAND ${CMAKE_COMMAND} -E rm -rf ${PLANS_API_LOG_DIR})
  add_test(NAME openapi.log.make COMMAND ${CMAKE_COMMAND} -E make_directory ${PLANS_API_LOG_DIR})
  set_tests_properties(openapi.log.make PROPERTIES DEPENDS openapi.log.clear)
  set_tests_properties(openapi.log.clear openapi.log.make PROPERTIES FIXTURES_SETUP api_log)
  add_test(NAME openapi.traffic COMMAND ${PLANS_PYTHON3} ${validate} --document ${PROJECT_SOURCE_DIR}/api/openapi.json
                                       ${PLANS_API_LOG_DIR})
  set_tests_properties(openapi.traffic PROPERTIES FIXTURES_CLEANUP api_log)
endif()
# Tests that need a kernel with vcan: run inside User-Mode Linux (tests/uml/run-in-uml).
include(${CMAKE_CURRENT_SOURCE_DIR}/socketcan/vcan.cmake OPTIONAL)
add_subdirectory(tools)
