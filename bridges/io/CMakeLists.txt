# I/O building blocks the device bridges share: the owned file descriptor and the reopen backoff.
# Standard library and POSIX only; no bridge depends on another bridge for these.
file(GLOB PLANS_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_io STATIC ${PLANS_IO_SOURCES})
target_include_directories(plans_io PUBLIC ${PROJECT_SOURCE_DIR})
plans_warnings(plans_io)
