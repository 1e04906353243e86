# The serial port layer of the receiver bridge: a raw 8N1 tty/pty port and the link thread that
# reads it, writes queued lines and reopens the device when it goes away. Standard library and
# POSIX/Linux only (with the shared fd owner and reopen backoff of bridges/io); NMEA framing and
# parsing live in bridges/nmea.
file(GLOB PLANS_SERIAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_serial STATIC ${PLANS_SERIAL_SOURCES})
target_include_directories(plans_serial PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
# libutil (openpty) is not used by the library itself; it is an INTERFACE dependency so that
# programs that test or simulate a receiver on a pty get it with plans_serial.
target_link_libraries(plans_serial PUBLIC plans_io Threads::Threads INTERFACE util)
plans_warnings(plans_serial)
