# The edge that reads data files from disk: magnetic-model coefficient files, elevation tiles and
# the geoid grid (through GDAL), and where the product's shipped data lives.
file(GLOB PLANS_GEODATA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plans_geodata STATIC ${PLANS_GEODATA_SOURCES})
target_link_libraries(plans_geodata PUBLIC plans_filter PRIVATE GDAL::GDAL)
target_compile_definitions(plans_geodata PRIVATE
  PLANS_DATA_INSTALL_DIR="${PLANS_DATA_INSTALL_DIR}")
plans_warnings(plans_geodata)
