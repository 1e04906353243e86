#include "filter/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace plans::terrain {

namespace {

void validate(const ErrorModel& m) {
  if (!std::isfinite(m.base_m) || m.base_m <= 0)
    throw std::invalid_argument("ElevationMap: error model base_m must be finite and > 0 (a zero "
                                "sigma would make the map exact), got " + std::to_string(m.base_m));
  if (!std::isfinite(m.fraction) || m.fraction < 0)
    throw std::invalid_argument("ElevationMap: error model fraction must be finite and >= 0, got " +
                                std::to_string(m.fraction));
}

}  // namespace

ElevationMap::ElevationMap(std::vector<Tile> tiles, ErrorModel error_model)
    : tiles_(std::move(tiles)), error_model_(error_model) {
  validate(error_model_);
  // Stable, so equally fine tiles keep the caller's order (the first listed wins).
  std::stable_sort(tiles_.begin(), tiles_.end(), [](const Tile& a, const Tile& b) {
    return a.grid.cell_area_deg2() < b.grid.cell_area_deg2();
  });
}

std::optional<MapHeight> ElevationMap::height(double lat_deg, double lon_deg) const {
  for (std::size_t i = 0; i < tiles_.size(); ++i) {
    if (const auto h = tiles_[i].grid.sample(lat_deg, lon_deg)) {
      return MapHeight{*h, error_model_.base_m + error_model_.fraction * std::abs(*h), i};
    }
  }
  return std::nullopt;
}

}  // namespace plans::terrain
