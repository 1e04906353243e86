# The estimation core: pure numerics on Eigen, GeographicLib and the standard library only.
# No sockets, SQLite, threads, JSON or file-format libraries here (see STYLE.md); data arrives as
# values or std::istream.
file(GLOB PLANS_FILTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_filter STATIC ${PLANS_FILTER_SOURCES})
target_include_directories(plans_filter PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plans_filter PUBLIC Eigen3::Eigen ${GeographicLib_LIBRARIES})
target_include_directories(plans_filter SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})
plans_warnings(plans_filter)
