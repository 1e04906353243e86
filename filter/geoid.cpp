#include "filter/geoid.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace plans {

namespace {

// Slack for an edge that is meant to sit exactly on a pole or close the circle.
constexpr double edge_tolerance_deg = 1e-9;

std::string point(double lat_deg, double lon_deg) {
  return "(lat " + std::to_string(lat_deg) + ", lon " + std::to_string(lon_deg) + ")";
}

}  // namespace

Geoid::Geoid(Grid grid) : grid_(std::move(grid)) {
  const GridGeometry& g = grid_.geometry();
  const double span = static_cast<double>(g.cols) * g.dlon_deg;
  if (!grid_.wraps_longitude() && span < 360.0)
    throw std::invalid_argument("Geoid: grid must span all longitudes, spans " +
                                std::to_string(span) + " deg");
  if (g.north_lat_deg < 90.0 - edge_tolerance_deg || g.south_lat_deg() > -90.0 + edge_tolerance_deg)
    throw std::invalid_argument("Geoid: grid must reach both poles, covers lat " +
                                std::to_string(g.south_lat_deg()) + " .. " +
                                std::to_string(g.north_lat_deg));
  // Reject holes now, so undulation_m cannot fail for a valid point later.
  for (std::size_t r = 0; r < g.rows; ++r)
    for (std::size_t c = 0; c < g.cols; ++c)
      if (!grid_.at(r, c))
        throw std::invalid_argument("Geoid: grid has a missing sample at row " + std::to_string(r) +
                                    ", col " + std::to_string(c));
}

double Geoid::undulation_m(double lat_deg, double lon_deg) const {
  if (!(std::abs(lat_deg) <= 90.0) || !std::isfinite(lon_deg))
    throw std::domain_error("Geoid: no undulation at " + point(lat_deg, lon_deg) +
                            ": lat must be in [-90, 90] and lon finite");
  const auto n = grid_.sample(lat_deg, lon_deg);
  if (!n) throw std::domain_error("Geoid: grid has no value at " + point(lat_deg, lon_deg));
  return *n;
}

}  // namespace plans
