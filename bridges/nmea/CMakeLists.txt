# NMEA 0183: parsing, framing, date tracking and encoding. Standard library only (no I/O beyond
# strings: the serial port and the files belong to the daemon and the tools).
add_library(plans_nmea STATIC
  checksum.cpp
  clock.cpp
  decode.cpp
  encoder.cpp
  fields.cpp
  framer.cpp
  parser.cpp
  sentences.cpp)
target_include_directories(plans_nmea PUBLIC ${PROJECT_SOURCE_DIR})
plans_warnings(plans_nmea)
