cmake_minimum_required(VERSION 3.25)
project(plans VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "PLANS: Primary Land Arctic Navigation System daemon")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Debug, Release, RelWithDebInfo or Sanitize" FORCE)
endif()
# Release at -O2, as RelWithDebInfo: at -O3 GCC 12 warns falsely inside libstdc++ (-Wrestrict on
# string concatenation, GCC bug 105329; -Wnull-dereference through std::variant), which -Werror
# would make errors. The figures in bench/ are measured at -O2.
string(REPLACE "-O3" "-O2" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")

include(GNUInstallDirs)
include(cmake/warnings.cmake)
include(cmake/sanitize.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Debian ships GeographicLib's find module outside the default search path.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(GDAL REQUIRED)

option(PLANS_BUILD_TESTS "Build the test suite" ON)
option(PLANS_BUILD_BENCH "Build the Google Benchmark programs" ON)

# Data the product ships (magnetic models, elevation and geoid grids). The build tree mirrors the
# install tree: programs in build/ find build/share/plans, installed ones /usr/share/plans.
set(PLANS_DATA_BUILD_DIR ${PROJECT_BINARY_DIR}/share/plans)
file(COPY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${PLANS_DATA_BUILD_DIR})
set(PLANS_DATA_INSTALL_DIR ${CMAKE_INSTALL_FULL_DATADIR}/plans)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/plans)

add_subdirectory(filter)
add_subdirectory(geodata)
add_subdirectory(bridges)
add_subdirectory(bus)
add_subdirectory(sim)
add_subdirectory(daemon)
add_subdirectory(storage)
set(PLANS_EDGES "daemon/config;api" CACHE STRING "The edge libraries to build")
foreach(edge IN LISTS PLANS_EDGES)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${edge}/CMakeLists.txt)
    add_subdirectory(${edge})
  endif()
endforeach()
if(TARGET plans_api)
  add_subdirectory(outputs)  # gpsd protocol and NMEA 0183 out, for other vehicle software
endif()
if(TARGET plans_config AND TARGET plans_api)
  add_subdirectory(daemon/plansd)
endif()
add_subdirectory(tools)

if(PLANS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLANS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
