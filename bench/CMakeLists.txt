find_package(benchmark REQUIRED)
# One benchmark program per bench_*.cpp; run them with `cmake --build build --target bench`.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
set(bench_targets)
foreach(src IN LISTS sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE plans_geodata benchmark::benchmark benchmark::benchmark_main)
  # The pipeline benchmarks drive the simulator, the daemon's core and storage.
  foreach(lib plans_sim plans_daemon plans_storage)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  plans_warnings(${name})
  list(APPEND bench_targets ${name})
endforeach()
# The per-frame cost of the CAN path also needs the SocketCAN bridge's datagram decoding.
if(TARGET bench_can_ingest AND TARGET plans_socketcan)
  target_link_libraries(bench_can_ingest PRIVATE plans_socketcan)
endif()

# can_flood: valid PLANS traffic at a given rate on a CAN interface, sent in sendmmsg() batches,
# for the saturated-bus run (can_load_in_uml.sh). A tool, not a benchmark: `bench` builds it but
# does not run it.
if(TARGET plans_socketcan)
  add_executable(can_flood can_flood.cpp)
  target_link_libraries(can_flood PRIVATE plans_socketcan plans_geodata)
  plans_warnings(can_flood)
endif()

if(bench_targets)
  add_custom_target(bench DEPENDS ${bench_targets}
    COMMAND ${CMAKE_COMMAND} -E env PLANS_DATA_DIR=${PLANS_DATA_BUILD_DIR}
            ${CMAKE_COMMAND} -DBENCHES="${bench_targets}" -DDIR=${CMAKE_CURRENT_BINARY_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_all.cmake
    USES_TERMINAL)
  if(TARGET can_flood)
    add_dependencies(bench can_flood)
  endif()
endif()

# api_wrk: the API's latency and connection model measured with wrk and raw sockets against a
# server fed by a paced replay (or an external plansd). A tool, not a benchmark: run it by hand.
if(TARGET plans_api AND TARGET plans_sim AND TARGET plans_daemon)
  add_executable(api_wrk api_wrk.cpp)
  target_link_libraries(api_wrk PRIVATE plans_api plans_sim plans_daemon plans_geodata)
  plans_warnings(api_wrk)
endif()
