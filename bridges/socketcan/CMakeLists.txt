# The SocketCAN receive bridge: raw CAN sockets with kernel filters, receive timestamps and drop
# counters, batched reads (recvmmsg), and the receiver thread that keeps one open across interface
# losses. Standard library and Linux headers only (with the shared fd owner and reopen backoff of
# bridges/io); it hands raw frames (bridges/can's RawFrame) to the codec in bridges/can, which is
# linked PUBLIC so that the tests and benchmarks built on this library can encode PLANS frames.
file(GLOB PLANS_SOCKETCAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_socketcan STATIC ${PLANS_SOCKETCAN_SOURCES})
target_include_directories(plans_socketcan PUBLIC ${PROJECT_SOURCE_DIR})
plans_warnings(plans_socketcan)
find_package(Threads REQUIRED)
target_link_libraries(plans_socketcan PUBLIC plans_io plans_can Threads::Threads)
