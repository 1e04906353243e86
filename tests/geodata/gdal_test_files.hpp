// Helpers for the geodata tests: a per-test temporary directory, and small rasters written at run
// time with GDAL itself in the formats users bring (GeoTIFF, SRTM .hgt, DTED).
#pragma once

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

namespace plans::geodata::test_files {

namespace fs = std::filesystem;

// A fresh directory under the system temp directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "x";
    path_ = fs::temp_directory_path() /
            ("plans_" + name + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

struct DatasetCloser {
  void operator()(GDALDataset* ds) const {
    if (ds) GDALClose(GDALDataset::ToHandle(ds));
  }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

inline GDALDriver* driver(const char* name) {
  GDALAllRegister();
  return GetGDALDriverManager()->GetDriverByName(name);
}

#define PLANS_REQUIRE_DRIVER(name)                                              \
  do {                                                                          \
    if (::plans::geodata::test_files::driver(name) == nullptr)                     \
      GTEST_SKIP() << "GDAL driver " name " is not available in this GDAL build"; \
  } while (0)

inline OGRSpatialReference wgs84() {
  OGRSpatialReference srs;
  srs.SetWellKnownGeogCS("WGS84");
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

// UTM zone 18N on WGS84, built without the PROJ database.
inline OGRSpatialReference utm18n() {
  OGRSpatialReference srs;
  srs.SetProjCS("WGS 84 / UTM zone 18N");
  srs.SetWellKnownGeogCS("WGS84");
  srs.SetUTM(18, TRUE);
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

// What to write: geotransform, size, band-1 samples (row-major from the top), optional nodata and
// CRS (nullopt: none written).
struct RasterSpec {
  std::array<double, 6> geotransform{};
  bool write_geotransform = true;
  int cols = 0;
  int rows = 0;
  std::vector<double> values;
  std::optional<double> nodata;
  std::optional<OGRSpatialReference> srs = wgs84();
};

inline void fill(GDALDataset& ds, const RasterSpec& spec) {
  if (spec.write_geotransform) {
    std::array<double, 6> gt = spec.geotransform;
    ASSERT_EQ(ds.SetGeoTransform(gt.data()), CE_None);
  }
  if (spec.srs) {
    ASSERT_EQ(ds.SetSpatialRef(&*spec.srs), CE_None);
  }
  GDALRasterBand* band = ds.GetRasterBand(1);
  if (spec.nodata) {
    ASSERT_EQ(band->SetNoDataValue(*spec.nodata), CE_None);
  }
  std::vector<double> v = spec.values;
  ASSERT_EQ(v.size(), static_cast<std::size_t>(spec.cols) * static_cast<std::size_t>(spec.rows));
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, spec.cols, spec.rows, v.data(), spec.cols, spec.rows,
                           GDT_Float64, 0, 0, nullptr),
            CE_None);
}

inline DatasetPtr create(const char* driver_name, const fs::path& file, const RasterSpec& spec,
                         GDALDataType type) {
  GDALDriver* drv = driver(driver_name);
  if (!drv) return nullptr;
  DatasetPtr ds(drv->Create(file.c_str(), spec.cols, spec.rows, 1, type, nullptr));
  if (ds) fill(*ds, spec);
  return ds;
}

// A GeoTIFF on disk; returns false (with a gtest failure) if GDAL could not write it.
inline bool write_geotiff(const fs::path& file, const RasterSpec& spec,
                          GDALDataType type = GDT_Float32) {
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  DatasetPtr ds = create("GTiff", file, spec, type);
  EXPECT_TRUE(ds) << "GTiff Create failed for " << file << ": " << CPLGetLastErrorMsg();
  return ds != nullptr;
}

// A file of a CreateCopy-only driver (SRTMHGT, DTED), copied from a MEM dataset.
inline bool write_copy(const char* driver_name, const fs::path& file, const RasterSpec& spec,
                       GDALDataType type = GDT_Int16) {
  CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
  DatasetPtr mem = create("MEM", "", spec, type);
  EXPECT_TRUE(mem) << "MEM dataset";
  if (!mem) return false;
  GDALDriver* drv = driver(driver_name);
  DatasetPtr out(drv->CreateCopy(file.c_str(), mem.get(), FALSE, nullptr, nullptr, nullptr));
  EXPECT_TRUE(out) << driver_name << " CreateCopy failed for " << file << ": "
                   << CPLGetLastErrorMsg();
  return out != nullptr;
}

// A 3-arc-second SRTM tile: N45W076.hgt holds the nodes lat 45..46, lon −76..−75 (1201 × 1201).
// value(row, col) = 1000 + col − row, linear in lat/lon, so bilinear reproduces it between nodes.
inline RasterSpec srtm_spec() {
  RasterSpec s;
  constexpr double step = 1.0 / 1200;
  s.geotransform = {-76.0 - step / 2, step, 0.0, 46.0 + step / 2, 0.0, -step};
  s.cols = s.rows = 1201;
  s.values.resize(1201 * 1201);
  for (int r = 0; r < 1201; ++r)
    for (int c = 0; c < 1201; ++c) s.values[static_cast<std::size_t>(r) * 1201 + c] = 1000 + c - r;
  s.values[600 * 1201 + 600] = -32768;  // a void at the node 45.5N, 75.5W
  s.nodata = -32768;
  return s;
}

inline double srtm_linear(double lat, double lon) { return 1000 + 1200 * (lon + 76) - 1200 * (46 - lat); }

// DTED level 0 north of 70°: 121 rows of 30" and 41 columns of 90" (lat 74..75, lon −95..−94).
// value(row, col) = 100 + 2 col − row.
inline RasterSpec dted_spec() {
  RasterSpec s;
  constexpr double dlat = 1.0 / 120, dlon = 1.0 / 40;
  s.geotransform = {-95.0 - dlon / 2, dlon, 0.0, 75.0 + dlat / 2, 0.0, -dlat};
  s.cols = 41;
  s.rows = 121;
  for (int r = 0; r < 121; ++r)
    for (int c = 0; c < 41; ++c) s.values.push_back(100 + 2 * c - r);
  return s;
}

inline double dted_linear(double lat, double lon) { return 100 + 2 * 40 * (lon + 95) - 120 * (75 - lat); }

}  // namespace plans::geodata::test_files
