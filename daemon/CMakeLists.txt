# The daemon: its configuration (daemon/config), the filter thread's work and the bridges' last step
# (daemon/core: plans_daemon), and plansd itself, the composition root.
file(GLOB PLANS_DAEMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_library(plans_daemon STATIC ${PLANS_DAEMON_SOURCES})
target_include_directories(plans_daemon PUBLIC ${PROJECT_SOURCE_DIR})
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
target_link_libraries(plans_daemon PUBLIC plans_bus plans_filter plans_can plans_nmea PRIVATE PkgConfig::SYSTEMD)
plans_warnings(plans_daemon)
