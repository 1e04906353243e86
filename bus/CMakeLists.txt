# The timestamped measurement bus between the bridges and the filter thread, and the snapshot the
# filter thread publishes for the API and storage.
file(GLOB PLANS_BUS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_bus STATIC ${PLANS_BUS_SOURCES})
target_include_directories(plans_bus PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(plans_bus PUBLIC plans_filter Threads::Threads)
plans_warnings(plans_bus)
