# The PLANS CAN layout: frame codec (CRC-8/SAE-J1850, the six sensor messages), rolling-counter
# checks, error counters and the candump log format used for record/replay. Pure: no sockets (the
# SocketCAN receiver lives in bridges/socketcan and hands its frames to this library).
file(GLOB PLANS_CAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_can STATIC ${PLANS_CAN_SOURCES})
target_include_directories(plans_can PUBLIC ${PROJECT_SOURCE_DIR})
plans_warnings(plans_can)

# The layout as a DBC file, for off-the-shelf CAN tools (bridges/plans.dbc, checked against the
# codec by tests/can/test_dbc.cpp).
install(FILES ${PROJECT_SOURCE_DIR}/bridges/plans.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/plans)
