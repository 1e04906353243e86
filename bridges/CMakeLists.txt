# One library per wire protocol. Each subdirectory owns its CMakeLists.txt.
foreach(sub io nmea can socketcan serial)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
