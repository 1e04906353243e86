// Elevation maps and the geoid from grid files (through load_grid).
#include <stdexcept>
#include <utility>

#include "geodata/geodata.hpp"

namespace plans::geodata {

terrain::ElevationMap load_elevation_map(const std::vector<std::filesystem::path>& files,
                                         terrain::ErrorModel error_model) {
  std::vector<terrain::ElevationMap::Tile> tiles;
  tiles.reserve(files.size());
  for (const auto& file : files) tiles.push_back({file.string(), load_grid(file)});
  return terrain::ElevationMap(std::move(tiles), error_model);
}

terrain::ElevationMap load_default_elevation_map(terrain::ErrorModel error_model) {
  return load_elevation_map({data_file("dem/etopo5_15min.asc")}, error_model);
}

Geoid load_geoid(const std::filesystem::path& file) {
  Grid grid = load_grid(file);
  try {
    return Geoid(std::move(grid));
  } catch (const std::invalid_argument& e) {
    throw DataError("cannot load geoid " + file.string() + ": " + e.what());
  }
}

Geoid load_default_geoid() { return load_geoid(data_file("dem/egm96_15.gtx")); }

}  // namespace plans::geodata
