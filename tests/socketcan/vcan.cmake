# The vcan tests: programs that need real AF_CAN sockets (tests/socketcan/vcan_*.cpp). Build machines
# run a kernel without CAN, so ctest runs each program through tests/uml/run-in-uml, which boots User-
# Mode Linux with vcan0 and vcan1 (or runs natively where the host kernel has vcan). One ctest test
# per program, i.e. one boot (~3-4 s) per program: group the tests into few programs.
#
#   ctest -L vcan                     just these
#   tests/uml/run-in-uml -- build/socketcan_vcan_receiver --gtest_filter='*Deleted*'
file(GLOB PLANS_VCAN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/socketcan/vcan_*.cpp)
if(NOT TARGET plans_socketcan OR NOT PLANS_VCAN_TEST_SOURCES)
  return()
endif()

# AddressSanitizer cannot run inside User-Mode Linux: UML's x86-64 guests have a 39-bit (512 GiB)
# address space, while ASan's fixed shadow layout needs the 47-bit one (its shadow starts at 2 GiB
# and reaches 16 TiB, so every mapping of the program lies inside it and ASan aborts with "Shadow
# memory range interleaves with an existing memory mapping"; no ASAN_OPTIONS or guest memory size
# changes that). In the Sanitize build the vcan programs and a copy of the bridge built for them
# therefore drop -fsanitize=address and keep UBSan; the bridge's native tests keep both.
set(plans_vcan_lib plans_socketcan)
set(plans_vcan_no_asan "")
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  set(plans_vcan_no_asan -fno-sanitize=address)
  get_target_property(plans_vcan_sources plans_socketcan SOURCES)
  get_target_property(plans_vcan_source_dir plans_socketcan SOURCE_DIR)
  list(TRANSFORM plans_vcan_sources PREPEND ${plans_vcan_source_dir}/ REGEX "^[^/]")
  add_library(plans_socketcan_ubsan STATIC ${plans_vcan_sources})
  target_include_directories(plans_socketcan_ubsan PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(plans_socketcan_ubsan PUBLIC Threads::Threads)
  target_compile_options(plans_socketcan_ubsan PRIVATE ${plans_vcan_no_asan})
  plans_warnings(plans_socketcan_ubsan)
  set(plans_vcan_lib plans_socketcan_ubsan)
endif()

foreach(src IN LISTS PLANS_VCAN_TEST_SOURCES)
  get_filename_component(stem ${src} NAME_WE)
  set(target socketcan_${stem})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE ${plans_vcan_lib} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_options(${target} PRIVATE ${plans_vcan_no_asan})
  target_link_options(${target} PRIVATE ${plans_vcan_no_asan})
  plans_warnings(${target})
  add_test(NAME socketcan.vcan.${stem}
           COMMAND ${PROJECT_SOURCE_DIR}/tests/uml/run-in-uml --timeout 100 -- $<TARGET_FILE:${target}>)
  # 77: neither vcan on the host nor User-Mode Linux installed.
  set_tests_properties(socketcan.vcan.${stem} PROPERTIES TIMEOUT 120 LABELS vcan SKIP_RETURN_CODE 77)
endforeach()
