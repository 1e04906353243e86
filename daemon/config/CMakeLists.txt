# plansd's configuration: the TOML file (etc/plansd.toml, installed as /etc/plans/plansd.toml) read
# into typed values, checked, and written back. toml++ stays private: the header has plain types.
find_package(tomlplusplus REQUIRED)
file(GLOB PLANS_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_config STATIC ${PLANS_CONFIG_SOURCES})
target_include_directories(plans_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plans_config PUBLIC plans_filter PRIVATE tomlplusplus::tomlplusplus)
plans_warnings(plans_config)

install(FILES ${PROJECT_SOURCE_DIR}/etc/plansd.toml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/plans)
