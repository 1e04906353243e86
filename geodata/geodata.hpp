// Reading the product's data files: where they live, and loaders that turn them into the pure value
// types of filter/ (magnetic models, elevation maps, the geoid). Everything that touches the disk or
// GDAL is here, at the edge.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "filter/geoid.hpp"
#include "filter/geomag.hpp"
#include "filter/grid.hpp"
#include "filter/terrain.hpp"

namespace plans::geodata {

// A data file is missing or unreadable; what() names the file and the reason.
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The directory of shipped data, first found of: $PLANS_DATA_DIR; <dir of the running program>/share/
// plans (the build tree); <dir of the running program>/../share/plans (an install prefix); the
// configured install directory (/usr/share/plans). Throws DataError listing the places tried.
std::filesystem::path data_dir();

// data_dir() / relative, which must exist. Throws DataError otherwise.
std::filesystem::path data_file(std::string_view relative);

// Magnetic models by name: "wmm2025", "wmm2020", "igrf14". Throws DataError for an unknown name
// (listing the known ones) or an unreadable file; geomag::ModelFileError for a malformed one.
geomag::MagneticModel load_magnetic_model(std::string_view name);
std::vector<std::string_view> magnetic_model_names();

// Band 1 of any raster GDAL reads (GeoTIFF, SRTM .hgt, DTED, ESRI ASCII grid, GTX, ...), which must
// be on a north-up geographic (lat/lon) grid. Throws DataError naming the file and the problem.
// - The geotransform is taken as is: GDAL gives every format, node-registered ones (GTX, .hgt,
//   DTED) included, as pixel-is-area with the origin at the outer corner, which is Grid's convention.
// - The CRS must be geographic in degrees (the datum is not converted). A file without a CRS (an
//   ESRI ASCII grid without .prj) is taken as lat/lon degrees if its extent fits lon [-360, 360],
//   lat [-90.5, 90.5], and rejected otherwise.
// - Missing samples: the band's nodata value, or its mask/alpha band where it has one instead.
//   A band scale/offset is applied (value·scale + offset).
// - Rejected: a missing file, a file GDAL cannot read as a raster, no geotransform, a rotated or
//   south-up geotransform, a projected CRS.
Grid load_grid(const std::filesystem::path& file);

// Elevation tiles (heights above mean sea level, m) from the given files, each named by its path as
// given (MapHeight::source). Throws DataError for the first file that cannot be loaded.
terrain::ElevationMap load_elevation_map(const std::vector<std::filesystem::path>& files,
                                         terrain::ErrorModel error_model = {});
// The coarse global map shipped with the product (ETOPO5 at 0.25°: dem/etopo5_15min.asc).
terrain::ElevationMap load_default_elevation_map(terrain::ErrorModel error_model = {});

// EGM96 undulation grid (dem/egm96_15.gtx by default). Throws DataError naming the file when it
// cannot be loaded or is not a global grid without holes (see Geoid).
Geoid load_geoid(const std::filesystem::path& file);
Geoid load_default_geoid();

}  // namespace plans::geodata
