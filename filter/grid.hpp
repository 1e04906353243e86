// A regular latitude/longitude grid of samples with bilinear interpolation: the common form of the
// elevation tiles and the geoid grid.
//
// Geometry: cell (row r, col c) covers lon [west + c·dlon, west + (c+1)·dlon] and
// lat [north − (r+1)·dlat, north − r·dlat]; row 0 is the northernmost. Its value belongs to the cell
// CENTRE (pixel registration, as GDAL presents every format, node-registered ones included, with the
// origin moved by half a cell). Angles in degrees.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace plans {

struct GridGeometry {
  double west_lon_deg = 0;   // western edge of column 0
  double north_lat_deg = 0;  // northern edge of row 0
  double dlon_deg = 0;       // > 0
  double dlat_deg = 0;       // > 0
  std::size_t cols = 0;
  std::size_t rows = 0;
};

class Grid {
 public:
  // values: rows·cols samples, row-major from the north. nodata: the value that marks a missing
  // sample, if any (NaN samples are always missing). Throws std::invalid_argument on a size mismatch
  // or a non-positive step.
  Grid(GridGeometry geometry, std::vector<float> values, std::optional<float> nodata = std::nullopt);

  const GridGeometry& geometry() const { return geom_; }
  // True when the columns span the whole circle, so longitude wraps around.
  bool wraps_longitude() const { return wraps_; }
  // Cell area in square degrees, to rank overlapping grids (smaller = finer).
  double cell_area_deg2() const { return geom_.dlon_deg * geom_.dlat_deg; }

  // True when (lat, lon) lies inside the grid's extent (edges included); lon is taken modulo 360.
  bool covers(double lat_deg, double lon_deg) const;

  // Bilinear interpolation between the four surrounding cell centres. Within half a cell of the
  // extent's edge the nearest edge row/column is used (no extrapolation). nullopt outside the extent
  // or when any of the samples used is missing.
  std::optional<double> sample(double lat_deg, double lon_deg) const;

  // The raw sample of cell (row, col); nullopt when missing.
  std::optional<double> at(std::size_t row, std::size_t col) const;

 private:
  GridGeometry geom_;
  std::vector<float> values_;
  std::optional<float> nodata_;
  bool wraps_ = false;
};

}  // namespace plans
