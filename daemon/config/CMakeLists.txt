# plansd's configuration: the TOML file (etc/plansd.toml, installed as /etc/plans/plansd.toml) read
# into typed values, checked, and written back. toml++ stays private: the header has plain types.
find_package(tomlplusplus REQUIRED)
file(GLOB PLANS_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_config STATIC ${PLANS_CONFIG_SOURCES})
target_include_directories(plans_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plans_config PUBLIC plans_filter PRIVATE tomlplusplus::tomlplusplus)
plans_warnings(plans_config)

# A /usr install (the package's) puts the configuration in /etc/plans, where plansd looks for it; any
# other prefix in PREFIX/etc/plans, relative, so `cmake --install build --prefix DIR` keeps every file
# under DIR (an absolute destination would write outside it).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(PLANS_CONFIG_DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/plans)
else()
  set(PLANS_CONFIG_DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/plans)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/etc/plansd.toml DESTINATION ${PLANS_CONFIG_DESTINATION})
