# plansd, the composition root: every library of the product wired together.
file(GLOB PLANSD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(plansd ${PLANSD_SOURCES})
target_link_libraries(plansd PRIVATE plans_daemon plans_config plans_api plans_socketcan plans_serial
                      plans_geodata plans_storage plans_records plans_outputs)
target_compile_definitions(plansd PRIVATE PLANS_VERSION="${PROJECT_VERSION}")
plans_warnings(plansd)
set_target_properties(plansd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS plansd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
