// A regular latitude/longitude grid of samples with bilinear interpolation: the common form of the
// elevation tiles and the geoid grid.
//
// Geometry: cell (row r, col c) covers lon [west + c·dlon, west + (c+1)·dlon] and
// lat [north − (r+1)·dlat, north − r·dlat]; row 0 is the northernmost. Its value belongs to the cell
// CENTRE (pixel registration, as GDAL presents every format, node-registered ones included, with the
// origin moved by half a cell). Angles in degrees.
//
// Longitude: inputs are taken modulo 360 into [west, west + 360). A grid whose columns span the whole
// circle (cols·dlon = 360 within 1e-9·360) wraps: east of the last column centre it interpolates
// towards column 0. A grid spanning more than 360° (a duplicated seam column) needs no wrap and is
// read as is. Latitude never wraps: the poles are an edge like any other.
//
// Missing samples: nodata, NaN and ±inf. A query that would give weight to a missing sample returns
// nullopt rather than renormalising over the remaining ones, so a hole is never filled with a made-up
// value; samples whose bilinear weight is exactly zero (e.g. at a cell centre) are not used.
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

  double east_lon_deg() const { return west_lon_deg + static_cast<double>(cols) * dlon_deg; }
  double south_lat_deg() const { return north_lat_deg - static_cast<double>(rows) * dlat_deg; }
};

class Grid {
 public:
  // values: rows·cols samples, row-major from the north. nodata: the value that marks a missing
  // sample, if any (NaN and ±inf samples are always missing). Throws std::invalid_argument naming the
  // problem on a size mismatch, zero rows or columns, a non-positive or non-finite step, or a
  // non-finite origin.
  Grid(GridGeometry geometry, std::vector<float> values, std::optional<float> nodata = std::nullopt);

  const GridGeometry& geometry() const { return geom_; }
  // True when the columns span the whole circle, so longitude wraps around.
  bool wraps_longitude() const { return wraps_; }
  // Cell area in square degrees, to rank overlapping grids (smaller = finer).
  double cell_area_deg2() const { return geom_.dlon_deg * geom_.dlat_deg; }

  // True when (lat, lon) lies inside the grid's extent (edges included); lon is taken modulo 360.
  // False for non-finite input.
  bool covers(double lat_deg, double lon_deg) const;

  // Bilinear interpolation between the four surrounding cell centres. Within half a cell of the
  // extent's edge the nearest edge row/column is used (no extrapolation); for a global grid that
  // includes the band around each pole. nullopt outside the extent (see covers()) or when any of the
  // samples used is missing (see above).
  std::optional<double> sample(double lat_deg, double lon_deg) const;

  // The raw sample of cell (row, col); nullopt when missing. Throws std::out_of_range for an index
  // outside the grid.
  std::optional<double> at(std::size_t row, std::size_t col) const;

 private:
  GridGeometry geom_;
  std::vector<float> values_;
  std::optional<float> nodata_;
  bool wraps_ = false;

  // lon − west taken modulo 360: in [0, 360), or up to one turn more on a grid spanning over 360°.
  double lon_offset_deg(double lon_deg) const;
  bool missing(float v) const;
};

}  // namespace plans
