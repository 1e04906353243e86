# SQLite persistence (WAL) of the track, the filter's state and covariance, fixes, events and
# calibrations, and the writer thread that keeps the filter from ever waiting for the disk. The
# SQLite C API is used through the RAII wrappers of sqlite.hpp; no ORM.
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
file(GLOB PLANS_STORAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_storage STATIC ${PLANS_STORAGE_SOURCES})
target_include_directories(plans_storage PUBLIC ${PROJECT_SOURCE_DIR})
# The row types carry nav::NavigatorState (filter/navigator.hpp); nothing else of the filter is used.
target_link_libraries(plans_storage PUBLIC plans_filter SQLite::SQLite3 Threads::Threads)
plans_warnings(plans_storage)
