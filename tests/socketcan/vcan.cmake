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
# changes that). In the Sanitize build the vcan programs, and copies built for them of the bridge and
# of the project libraries it links (plans_io, plans_can), therefore drop -fsanitize=address and keep UBSan; the
# libraries' native tests keep both.
set(plans_vcan_lib plans_socketcan)
set(plans_vcan_no_asan "")
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  set(plans_vcan_no_asan -fno-sanitize=address)
  # <lib>_ubsan: the same sources without ASan, linked with the _ubsan copies of its dependencies
  # (which must be made first) and with its other dependencies as they are.
  function(plans_vcan_copy lib)
    get_target_property(sources ${lib} SOURCES)
    get_target_property(source_dir ${lib} SOURCE_DIR)
    list(TRANSFORM sources PREPEND ${source_dir}/ REGEX "^[^/]")
    get_target_property(deps ${lib} LINK_LIBRARIES)
    set(copied_deps "")
    foreach(dep IN LISTS deps)
      if(TARGET ${dep}_ubsan)
        list(APPEND copied_deps ${dep}_ubsan)
      elseif(dep)
        list(APPEND copied_deps ${dep})
      endif()
    endforeach()
    add_library(${lib}_ubsan STATIC ${sources})
    target_include_directories(${lib}_ubsan PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${lib}_ubsan PUBLIC ${copied_deps})
    target_compile_options(${lib}_ubsan PRIVATE ${plans_vcan_no_asan})
    plans_warnings(${lib}_ubsan)
  endfunction()
  plans_vcan_copy(plans_io)
  plans_vcan_copy(plans_can)
  plans_vcan_copy(plans_socketcan)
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
