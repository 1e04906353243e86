#include "filter/grid.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace plans {

namespace {

constexpr double full_circle_deg = 360.0;
constexpr double wrap_tolerance_deg = 1e-9 * full_circle_deg;

// One axis of the bilinear stencil: the two indices and the weight of the second. At an edge (and
// in a single-row/column grid) both indices are the edge one and the weight is 0.
struct Stencil {
  std::size_t i0 = 0;
  std::size_t i1 = 0;
  double f = 0;
};

// t: position in cell-centre units (0 = centre of index 0), inside [-0.5, n - 0.5].
Stencil clamped(double t, std::size_t n) {
  const double last = static_cast<double>(n - 1);
  if (t <= 0) return {0, 0, 0};
  if (t >= last) return {n - 1, n - 1, 0};
  const double base = std::floor(t);
  const auto i = static_cast<std::size_t>(base);
  return {i, i + 1, t - base};
}

// As clamped(), but index n wraps to 0 (t in [-0.5, n - 0.5)).
Stencil wrapped(double t, std::size_t n) {
  const double base = std::floor(t);
  const double f = t - base;
  if (base < 0) return {n - 1, 0, f};  // west of column 0's centre: between the last and the first
  const auto i = static_cast<std::size_t>(base) % n;
  return {i, (i + 1) % n, f};
}

}  // namespace

Grid::Grid(GridGeometry geometry, std::vector<float> values, std::optional<float> nodata)
    : geom_(geometry), values_(std::move(values)), nodata_(nodata) {
  if (!std::isfinite(geom_.dlon_deg) || geom_.dlon_deg <= 0)
    throw std::invalid_argument("Grid: longitude step must be finite and > 0, got " +
                                std::to_string(geom_.dlon_deg));
  if (!std::isfinite(geom_.dlat_deg) || geom_.dlat_deg <= 0)
    throw std::invalid_argument("Grid: latitude step must be finite and > 0, got " +
                                std::to_string(geom_.dlat_deg));
  if (!std::isfinite(geom_.west_lon_deg) || !std::isfinite(geom_.north_lat_deg))
    throw std::invalid_argument("Grid: origin (west, north) must be finite");
  if (geom_.rows == 0 || geom_.cols == 0)
    throw std::invalid_argument("Grid: needs at least one row and one column, got " +
                                std::to_string(geom_.rows) + " x " + std::to_string(geom_.cols));
  if (geom_.rows > std::numeric_limits<std::size_t>::max() / geom_.cols ||
      values_.size() != geom_.rows * geom_.cols)
    throw std::invalid_argument("Grid: " + std::to_string(geom_.rows) + " rows x " +
                                std::to_string(geom_.cols) + " cols needs that many values, got " +
                                std::to_string(values_.size()));
  const double span = static_cast<double>(geom_.cols) * geom_.dlon_deg;
  wraps_ = std::abs(span - full_circle_deg) <= wrap_tolerance_deg;
}

double Grid::lon_offset_deg(double lon_deg) const {
  double d = std::fmod(lon_deg - geom_.west_lon_deg, full_circle_deg);
  if (d < 0) d += full_circle_deg;
  if (d >= full_circle_deg) d = 0;  // a tiny negative remainder rounded up to 360
  // A grid spanning more than the circle holds this longitude twice; in the western half-cell band
  // the copy one turn east lies between two centres instead of in the clamped edge band.
  const double span = static_cast<double>(geom_.cols) * geom_.dlon_deg;
  if (!wraps_ && d < 0.5 * geom_.dlon_deg && d + full_circle_deg <= span) d += full_circle_deg;
  return d;
}

bool Grid::missing(float v) const {
  return !std::isfinite(v) || (nodata_ && v == *nodata_);
}

bool Grid::covers(double lat_deg, double lon_deg) const {
  if (!std::isfinite(lat_deg) || !std::isfinite(lon_deg)) return false;
  if (lat_deg > geom_.north_lat_deg || lat_deg < geom_.south_lat_deg()) return false;
  if (wraps_) return true;
  return lon_offset_deg(lon_deg) <= static_cast<double>(geom_.cols) * geom_.dlon_deg;
}

std::optional<double> Grid::sample(double lat_deg, double lon_deg) const {
  if (!covers(lat_deg, lon_deg)) return std::nullopt;
  const double x = lon_offset_deg(lon_deg) / geom_.dlon_deg - 0.5;
  const double y = (geom_.north_lat_deg - lat_deg) / geom_.dlat_deg - 0.5;
  const Stencil c = wraps_ ? wrapped(x, geom_.cols) : clamped(x, geom_.cols);
  const Stencil r = clamped(y, geom_.rows);

  const struct {
    std::size_t row, col;
    double w;
  } taps[] = {{r.i0, c.i0, (1 - r.f) * (1 - c.f)},
              {r.i0, c.i1, (1 - r.f) * c.f},
              {r.i1, c.i0, r.f * (1 - c.f)},
              {r.i1, c.i1, r.f * c.f}};
  double sum = 0;
  for (const auto& t : taps) {
    if (t.w == 0) continue;
    const float v = values_[t.row * geom_.cols + t.col];
    if (missing(v)) return std::nullopt;
    sum += t.w * static_cast<double>(v);
  }
  return sum;
}

std::optional<double> Grid::at(std::size_t row, std::size_t col) const {
  if (row >= geom_.rows || col >= geom_.cols)
    throw std::out_of_range("Grid::at(" + std::to_string(row) + ", " + std::to_string(col) +
                            ") outside " + std::to_string(geom_.rows) + " x " +
                            std::to_string(geom_.cols));
  const float v = values_[row * geom_.cols + col];
  if (missing(v)) return std::nullopt;
  return static_cast<double>(v);
}

}  // namespace plans
