// load_grid: any raster GDAL reads, as a filter Grid.
//
// GDAL presents every raster as pixel-is-area with a geotransform to the outer corner of the first
// pixel, also for node-registered formats (GTX, SRTM .hgt, DTED), whose origin it moves by half a
// cell. That is exactly Grid's convention, so the geotransform is used as is.
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "geodata/geodata.hpp"

namespace plans::geodata {

namespace {

struct DatasetCloser {
  void operator()(GDALDataset* ds) const { GDALClose(GDALDataset::ToHandle(ds)); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& reason) {
  throw DataError("cannot load grid " + file.string() + ": " + reason);
}

std::string gdal_message() {
  const char* msg = CPLGetLastErrorMsg();
  return (msg && *msg) ? msg : "no detail from GDAL";
}

bool is_gdal_virtual(const std::filesystem::path& file) {
  return file.string().rfind("/vsi", 0) == 0;
}

DatasetPtr open(const std::filesystem::path& file) {
  std::error_code ec;
  if (!is_gdal_virtual(file) && !std::filesystem::exists(file, ec)) fail(file, "no such file");
  GDALAllRegister();  // idempotent
  CPLErrorReset();
  DatasetPtr ds(GDALDataset::FromHandle(GDALOpenEx(file.c_str(),
                                                   GDAL_OF_RASTER | GDAL_OF_READONLY |
                                                       GDAL_OF_VERBOSE_ERROR,
                                                   nullptr, nullptr, nullptr)));
  if (!ds) fail(file, "not a raster GDAL can read (" + gdal_message() + ")");
  return ds;
}

// The grid geometry from a north-up geotransform, checked against the CRS.
GridGeometry geometry(GDALDataset& ds, const std::filesystem::path& file) {
  double gt[6];
  if (ds.GetGeoTransform(gt) != CE_None) fail(file, "no georeferencing (geotransform)");
  if (gt[2] != 0 || gt[4] != 0) fail(file, "rotated or sheared geotransform; expected north-up");
  if (!(gt[1] > 0) || !(gt[5] < 0))
    fail(file, "geotransform is not north-up (pixel width " + std::to_string(gt[1]) +
                   ", height " + std::to_string(gt[5]) + "; expected width > 0, height < 0)");
  GridGeometry g;
  g.west_lon_deg = gt[0];
  g.north_lat_deg = gt[3];
  g.dlon_deg = gt[1];
  g.dlat_deg = -gt[5];
  g.cols = static_cast<std::size_t>(ds.GetRasterXSize());
  g.rows = static_cast<std::size_t>(ds.GetRasterYSize());
  if (g.cols == 0 || g.rows == 0) fail(file, "empty raster");

  const OGRSpatialReference* srs = ds.GetSpatialRef();
  if (srs && !srs->IsEmpty()) {
    const char* name = srs->GetName();
    const std::string label = name ? name : "unnamed";
    if (!srs->IsGeographic())
      fail(file, "CRS '" + label + "' is not geographic; expected a lat/lon grid in degrees");
    const double unit_rad = srs->GetAngularUnits(nullptr);
    if (std::abs(unit_rad / (std::numbers::pi / 180.0) - 1.0) > 1e-9)
      fail(file, "CRS '" + label + "' has an angular unit other than the degree");
  } else {
    // No CRS (e.g. an ESRI ASCII grid without .prj): accepted as lat/lon degrees when the extent
    // could be one, allowing half a cell of a node-registered grid beyond the poles.
    const bool plausible = g.west_lon_deg >= -360 && g.east_lon_deg() <= 360 &&
                           g.south_lat_deg() >= -90.5 && g.north_lat_deg <= 90.5;
    if (!plausible)
      fail(file, "no CRS and the extent (lon " + std::to_string(g.west_lon_deg) + " .. " +
                     std::to_string(g.east_lon_deg()) + ", lat " + std::to_string(g.south_lat_deg()) +
                     " .. " + std::to_string(g.north_lat_deg) + ") is not a lat/lon extent");
  }
  return g;
}

// Band 1 as float32 with the mask, scale and offset applied; missing samples become NaN or stay
// equal to the returned nodata value.
std::optional<float> read_band(GDALDataset& ds, const GridGeometry& g,
                               const std::filesystem::path& file, std::vector<float>& values) {
  if (ds.GetRasterCount() < 1) fail(file, "no raster band");
  GDALRasterBand* band = ds.GetRasterBand(1);
  const int nx = ds.GetRasterXSize();
  const int ny = ds.GetRasterYSize();
  values.assign(g.rows * g.cols, 0.0f);
  if (band->RasterIO(GF_Read, 0, 0, nx, ny, values.data(), nx, ny, GDT_Float32, 0, 0, nullptr) !=
      CE_None)
    fail(file, "cannot read band 1 (" + gdal_message() + ")");

  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  std::optional<float> nodata;
  const int mask_flags = band->GetMaskFlags();
  if (mask_flags & GMF_NODATA) {
    int has = 0;
    const double nd = band->GetNoDataValue(&has);
    // GDAL's float32 conversion sends values beyond float range to ±inf, which Grid treats as
    // missing anyway; NaN is always missing.
    if (has && std::isfinite(nd) && std::abs(nd) <= std::numeric_limits<float>::max())
      nodata = static_cast<float>(nd);
  } else if (!(mask_flags & GMF_ALL_VALID)) {
    // A mask band or alpha channel instead of a nodata value: 0 marks a missing sample.
    std::vector<unsigned char> mask(values.size());
    if (band->GetMaskBand()->RasterIO(GF_Read, 0, 0, nx, ny, mask.data(), nx, ny, GDT_Byte, 0, 0,
                                      nullptr) != CE_None)
      fail(file, "cannot read the mask of band 1 (" + gdal_message() + ")");
    for (std::size_t i = 0; i < values.size(); ++i)
      if (mask[i] == 0) values[i] = nan;
  }

  int has_scale = 0;
  int has_offset = 0;
  const double scale = band->GetScale(&has_scale);
  const double offset = band->GetOffset(&has_offset);
  if ((has_scale && scale != 1.0) || (has_offset && offset != 0.0)) {
    for (float& v : values)
      v = (nodata && v == *nodata) ? nan
                                   : static_cast<float>(static_cast<double>(v) * scale + offset);
    nodata.reset();
  }
  return nodata;
}

}  // namespace

Grid load_grid(const std::filesystem::path& file) {
  // GDAL's own messages go into the DataError, not to stderr.
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  DatasetPtr ds = open(file);
  const GridGeometry g = geometry(*ds, file);
  std::vector<float> values;
  const std::optional<float> nodata = read_band(*ds, g, file, values);
  try {
    return Grid(g, std::move(values), nodata);
  } catch (const std::invalid_argument& e) {
    fail(file, e.what());
  }
}

}  // namespace plans::geodata
