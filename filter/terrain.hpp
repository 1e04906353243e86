// The elevation map the filter reads (report §3.3): terrain height above mean sea level with its 1σ,
// from one or more grids. Where several tiles cover a point the finest valid one wins; a point that no
// tile covers (or where every covering tile is missing data) has no map, and the filter then skips
// the map measurement: no made-up heights.
#pragma once

#include <optional>
#include <cstddef>
#include <string>
#include <vector>

#include "filter/grid.hpp"

namespace plans::terrain {

// Map error model, 1σ = base_m + fraction·|height| (the report: 30 m + 10 % of map height).
// base_m > 0 (m), fraction ≥ 0 (dimensionless).
struct ErrorModel {
  double base_m = 30.0;
  double fraction = 0.10;
};

struct MapHeight {
  double height_msl_m = 0;  // terrain height above mean sea level (geoid), m, +up
  double sigma_m = 0;       // 1σ of that height, m
  std::size_t tile = 0;     // index in tiles() of the tile that answered (see tile_name)
};

class ElevationMap {
 public:
  struct Tile {
    std::string name;  // file name or another label, for status and errors
    Grid grid;         // heights above mean sea level, m
  };

  // Tiles are ranked by Grid::cell_area_deg2 (finest first; equal sizes keep the given order). An
  // empty list gives an empty map. Throws std::invalid_argument when error_model.base_m is not > 0
  // or error_model.fraction is negative (or either is not finite).
  explicit ElevationMap(std::vector<Tile> tiles, ErrorModel error_model = {});

  // The first tile (finest first) whose Grid::sample answers; nullopt if none does. lat in degrees
  // [-90, 90], lon in degrees, any value (taken modulo 360).
  std::optional<MapHeight> height(double lat_deg, double lon_deg) const;
  bool empty() const { return tiles_.empty(); }
  const std::vector<Tile>& tiles() const { return tiles_; }  // finest first
  const ErrorModel& error_model() const { return error_model_; }
  // The name of the tile that gave h (h must come from this map).
  const std::string& tile_name(const MapHeight& h) const { return tiles_.at(h.tile).name; }

 private:
  std::vector<Tile> tiles_;
  ErrorModel error_model_;
};

}  // namespace plans::terrain
