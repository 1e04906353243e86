// load_grid on the shipped files (ESRI ASCII grids, GTX) and on small rasters written here with GDAL.
#include "geodata/geodata.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "gdal_test_files.hpp"

namespace plans::geodata {
namespace {

using ::testing::HasSubstr;
using test_files::RasterSpec;
using test_files::dted_linear;
using test_files::dted_spec;
using test_files::srtm_linear;
using test_files::srtm_spec;
using test_files::TempDir;
namespace fs = std::filesystem;

const fs::path kEtopo15 = fs::path(PLANS_SOURCE_DATA_DIR) / "dem/etopo5_15min.asc";
const fs::path kEtopo1 = fs::path(PLANS_TEST_DATA_DIR) / "dem/etopo_1deg.asc";
const fs::path kEgm96 = fs::path(PLANS_SOURCE_DATA_DIR) / "dem/egm96_15.gtx";

// README "lookup of the cell containing the point" (a point on a cell edge belongs to the cell to
// its south and east).
struct EtopoSample {
  const char* name;
  double lat, lon;
  double one_deg_m, fifteen_min_m;
};
constexpr EtopoSample kEtopoSamples[] = {
    {"Everest region", 28.00, 87.00, 3122, 4354},   {"Everest itself", 27.99, 86.93, 2850, 5501},
    {"Tibet", 33.00, 88.00, 5071, 5037},            {"Greenland", 72.00, -40.00, 2972, 2956},
    {"Antarctic plateau", -80.00, 90.00, 3840, 3868}, {"Hudson Bay", 60.00, -85.00, -125, -133},
    {"Ottawa", 45.40, -75.70, 147, 82},             {"Resolute Bay", 74.70, -95.00, -5, -37},
    {"Mariana Trench", 11.35, 142.20, -6578, -8832}, {"Central Pacific", 0.00, -150.00, -4383, -3905},
};

// The README's cell lookup, done through Grid::at, and bilinear at that cell's centre.
void expect_cell_values(const Grid& g, bool fifteen) {
  const GridGeometry& geo = g.geometry();
  for (const auto& s : kEtopoSamples) {
    const double expected = fifteen ? s.fifteen_min_m : s.one_deg_m;
    const auto row = static_cast<std::size_t>(std::floor((geo.north_lat_deg - s.lat) / geo.dlat_deg));
    const auto col = static_cast<std::size_t>(std::floor((s.lon - geo.west_lon_deg) / geo.dlon_deg));
    ASSERT_TRUE(g.at(row, col)) << s.name;
    EXPECT_DOUBLE_EQ(*g.at(row, col), expected) << s.name;
    const double centre_lat = geo.north_lat_deg - (static_cast<double>(row) + 0.5) * geo.dlat_deg;
    const double centre_lon = geo.west_lon_deg + (static_cast<double>(col) + 0.5) * geo.dlon_deg;
    ASSERT_TRUE(g.sample(centre_lat, centre_lon)) << s.name;
    EXPECT_NEAR(*g.sample(centre_lat, centre_lon), expected, 1e-9) << s.name;
  }
}

TEST(LoadGrid, Etopo15MinuteGeometryIsPixelRegisteredFrom180W) {
  const Grid g = load_grid(kEtopo15);
  const GridGeometry& geo = g.geometry();
  EXPECT_DOUBLE_EQ(geo.west_lon_deg, -180.0);
  EXPECT_DOUBLE_EQ(geo.north_lat_deg, 90.0);
  EXPECT_DOUBLE_EQ(geo.dlon_deg, 0.25);
  EXPECT_DOUBLE_EQ(geo.dlat_deg, 0.25);
  EXPECT_EQ(geo.cols, 1440u);
  EXPECT_EQ(geo.rows, 720u);
  EXPECT_TRUE(g.wraps_longitude());
}

TEST(LoadGrid, Etopo15MinuteReadmeSamples) {
  const Grid g = load_grid(kEtopo15);
  expect_cell_values(g, true);
  // The README's example cell centre: 72.00N 40.00W is the NW corner of cell 71.75–72N, 40–39.75W.
  EXPECT_DOUBLE_EQ(*g.sample(71.875, -39.875), 2956.0);
  // The first value of the file is the NW cell.
  EXPECT_DOUBLE_EQ(*g.at(0, 0), -4272.0);
  EXPECT_DOUBLE_EQ(*g.sample(89.875, -179.875), -4272.0);
}

TEST(LoadGrid, Etopo1DegreeReadmeSamples) {
  const Grid g = load_grid(kEtopo1);
  EXPECT_EQ(g.geometry().cols, 360u);
  EXPECT_EQ(g.geometry().rows, 180u);
  EXPECT_DOUBLE_EQ(g.geometry().west_lon_deg, -180.0);
  EXPECT_DOUBLE_EQ(g.geometry().dlat_deg, 1.0);
  EXPECT_TRUE(g.wraps_longitude());
  expect_cell_values(g, false);
  // The README's note: the cell north of 28N 87E (28–29N) is 5308 m.
  EXPECT_DOUBLE_EQ(*g.sample(28.5, 87.5), 5308.0);
}

// GDAL presents the node-registered GTX with its origin half a cell NW of the first node, so node
// (lat, lon) is a cell centre and Grid's convention holds unchanged.
TEST(LoadGrid, Egm96GtxIsPresentedWithNodesAtCellCentres) {
  const Grid g = load_grid(kEgm96);
  const GridGeometry& geo = g.geometry();
  EXPECT_DOUBLE_EQ(geo.west_lon_deg, -180.125);
  EXPECT_DOUBLE_EQ(geo.north_lat_deg, 90.125);
  EXPECT_DOUBLE_EQ(geo.dlon_deg, 0.25);
  EXPECT_DOUBLE_EQ(geo.dlat_deg, 0.25);
  EXPECT_EQ(geo.cols, 1440u);
  EXPECT_EQ(geo.rows, 721u);
  EXPECT_TRUE(g.wraps_longitude());
  // Node (0N, 0E): file row 360 from the south = GDAL row 360 from the north, column 720.
  EXPECT_DOUBLE_EQ(*g.sample(0.0, 0.0), *g.at(360, 720));
  EXPECT_NEAR(*g.sample(0.0, 0.0), 17.16, 0.01);
  // Half-way between four nodes is their mean.
  const double mean = (*g.at(360, 720) + *g.at(360, 721) + *g.at(359, 720) + *g.at(359, 721)) / 4;
  EXPECT_NEAR(*g.sample(0.125, 0.125), mean, 1e-9);
  // The pole rows are the first and last.
  EXPECT_DOUBLE_EQ(*g.sample(90.0, -180.0), *g.at(0, 0));
  EXPECT_DOUBLE_EQ(*g.sample(-90.0, 179.75), *g.at(720, 1439));
  // Lon 0..360 and −180..180 agree, also across the seam (179.9E is between the last node, 179.75E,
  // and the first, 180W).
  EXPECT_DOUBLE_EQ(*g.sample(45.4, 284.3), *g.sample(45.4, -75.7));
  const double f = (179.9 - 179.75) / 0.25;
  EXPECT_NEAR(*g.sample(10.0, 179.9), (1 - f) * *g.at(320, 1439) + f * *g.at(320, 0), 1e-6);
  EXPECT_NEAR(*g.sample(10.0, -180.1), *g.sample(10.0, 179.9), 1e-12);
}

TEST(LoadGrid, Egm96ReadmeSamples) {
  const Grid g = load_grid(kEgm96);
  EXPECT_NEAR(*g.sample(0.0, 0.0), 17.16, 0.01);
  EXPECT_NEAR(*g.sample(45.4, -75.7), -33.60, 0.01);
  EXPECT_NEAR(*g.sample(74.7, -95.0), -8.50, 0.01);
  EXPECT_NEAR(*g.sample(5.0, 78.0), -104.68, 0.01);
  EXPECT_NEAR(*g.sample(-5.0, 145.0), 70.40, 0.01);
}

// 0.1° GeoTIFF over 60–60.3N, 10–10.4E; value(r, c) = 10 r + c; cell (1, 2) is nodata.
RasterSpec small_tiff_spec() {
  RasterSpec s;
  s.geotransform = {10.0, 0.1, 0.0, 60.3, 0.0, -0.1};
  s.cols = 4;
  s.rows = 3;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) s.values.push_back(10 * r + c);
  s.values[1 * 4 + 2] = -32768;
  s.nodata = -32768;
  return s;
}

TEST(LoadGrid, GeoTiffGeometryValuesAndNodata) {
  PLANS_REQUIRE_DRIVER("GTiff");
  const TempDir dir;
  const fs::path file = dir / "tile.tif";
  ASSERT_TRUE(test_files::write_geotiff(file, small_tiff_spec()));
  const Grid g = load_grid(file);
  EXPECT_NEAR(g.geometry().west_lon_deg, 10.0, 1e-12);
  EXPECT_NEAR(g.geometry().north_lat_deg, 60.3, 1e-12);
  EXPECT_NEAR(g.geometry().dlon_deg, 0.1, 1e-12);
  EXPECT_EQ(g.geometry().cols, 4u);
  EXPECT_EQ(g.geometry().rows, 3u);
  EXPECT_FALSE(g.wraps_longitude());
  EXPECT_DOUBLE_EQ(*g.at(2, 3), 23.0);
  EXPECT_FALSE(g.at(1, 2));
  EXPECT_NEAR(*g.sample(60.25, 10.05), 0.0, 1e-9);   // centre of cell (0, 0)
  EXPECT_NEAR(*g.sample(60.2, 10.1), 5.5, 1e-9);     // between cells (0..1, 0..1)
  EXPECT_FALSE(g.sample(60.15, 10.25));              // the nodata cell
  EXPECT_FALSE(g.sample(59.9, 10.2));                // south of the tile
}

TEST(LoadGrid, Int16GeoTiffWithoutCrsIsTakenAsLatLon) {
  PLANS_REQUIRE_DRIVER("GTiff");
  const TempDir dir;
  RasterSpec s = small_tiff_spec();
  s.srs.reset();
  ASSERT_TRUE(test_files::write_geotiff(dir / "nocrs.tif", s, GDT_Int16));
  const Grid g = load_grid(dir / "nocrs.tif");
  EXPECT_DOUBLE_EQ(*g.at(0, 1), 1.0);
  EXPECT_FALSE(g.at(1, 2));
}

TEST(LoadGrid, NoCrsAndAnExtentBeyondLatLonIsRejected) {
  PLANS_REQUIRE_DRIVER("GTiff");
  const TempDir dir;
  RasterSpec s = small_tiff_spec();
  s.srs.reset();
  s.geotransform = {500000.0, 30.0, 0.0, 5000000.0, 0.0, -30.0};
  const fs::path file = dir / "metres.tif";
  ASSERT_TRUE(test_files::write_geotiff(file, s));
  try {
    (void)load_grid(file);
    FAIL() << "accepted";
  } catch (const DataError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string()));
    EXPECT_THAT(e.what(), HasSubstr("no CRS"));
  }
}

void expect_rejected(const fs::path& file, const std::string& reason) {
  try {
    (void)load_grid(file);
    ADD_FAILURE() << "accepted " << file;
  } catch (const DataError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string()));
    EXPECT_THAT(e.what(), HasSubstr(reason));
  }
}

TEST(LoadGrid, ProjectedCrsIsRejectedNamingTheFile) {
  PLANS_REQUIRE_DRIVER("GTiff");
  const TempDir dir;
  RasterSpec s = small_tiff_spec();
  s.srs = test_files::utm18n();
  s.geotransform = {445000.0, 100.0, 0.0, 5030000.0, 0.0, -100.0};
  const fs::path file = dir / "utm18n.tif";
  ASSERT_TRUE(test_files::write_geotiff(file, s));
  expect_rejected(file, "is not geographic");
}

TEST(LoadGrid, RotatedSouthUpOrUngeoreferencedRastersAreRejected) {
  PLANS_REQUIRE_DRIVER("GTiff");
  const TempDir dir;
  RasterSpec rotated = small_tiff_spec();
  rotated.geotransform = {10.0, 0.1, 0.01, 60.3, 0.01, -0.1};
  ASSERT_TRUE(test_files::write_geotiff(dir / "rotated.tif", rotated));
  expect_rejected(dir / "rotated.tif", "rotated");

  RasterSpec south_up = small_tiff_spec();
  south_up.geotransform = {10.0, 0.1, 0.0, 60.0, 0.0, 0.1};
  ASSERT_TRUE(test_files::write_geotiff(dir / "south_up.tif", south_up));
  expect_rejected(dir / "south_up.tif", "not north-up");

  RasterSpec bare = small_tiff_spec();
  bare.write_geotransform = false;
  bare.srs.reset();
  ASSERT_TRUE(test_files::write_geotiff(dir / "bare.tif", bare));
  expect_rejected(dir / "bare.tif", "no georeferencing");
}

TEST(LoadGrid, MissingFileIsADataErrorNamingIt) {
  const TempDir dir;
  expect_rejected(dir / "N45W076.hgt", "no such file");
  expect_rejected(fs::path(PLANS_SOURCE_DATA_DIR) / "dem/nonexistent.tif", "no such file");
}

TEST(LoadGrid, FileThatIsNotARasterIsADataErrorNamingIt) {
  const TempDir dir;
  const fs::path file = dir / "notes.tif";
  std::ofstream(file) << "not a raster at all\n";
  expect_rejected(file, "not a raster GDAL can read");
  expect_rejected(dir.path(), "not a raster GDAL can read");  // a directory
}

TEST(LoadGrid, ScaleAndOffsetAreApplied) {
  PLANS_REQUIRE_DRIVER("GTiff");
  const TempDir dir;
  const fs::path file = dir / "scaled.tif";
  ASSERT_TRUE(test_files::write_geotiff(file, small_tiff_spec(), GDT_Int16));
  {
    test_files::DatasetPtr ds(GDALDataset::FromHandle(GDALOpen(file.c_str(), GA_Update)));
    ASSERT_TRUE(ds);
    ds->GetRasterBand(1)->SetScale(0.5);
    ds->GetRasterBand(1)->SetOffset(-100.0);
  }
  const Grid g = load_grid(file);
  EXPECT_DOUBLE_EQ(*g.at(2, 3), 23 * 0.5 - 100.0);
  EXPECT_DOUBLE_EQ(*g.at(0, 0), -100.0);
  EXPECT_FALSE(g.at(1, 2));  // nodata is compared before scaling
}

TEST(LoadGrid, MaskBandMarksMissingSamples) {
  PLANS_REQUIRE_DRIVER("GTiff");
  const TempDir dir;
  const fs::path file = dir / "masked.tif";
  RasterSpec s = small_tiff_spec();
  s.nodata.reset();
  s.values[1 * 4 + 2] = 12;
  ASSERT_TRUE(test_files::write_geotiff(file, s));
  {
    CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
    test_files::DatasetPtr ds(GDALDataset::FromHandle(GDALOpen(file.c_str(), GA_Update)));
    ASSERT_TRUE(ds);
    ASSERT_EQ(ds->CreateMaskBand(GMF_PER_DATASET), CE_None);
    std::vector<unsigned char> mask(12, 255);
    mask[0] = 0;
    ASSERT_EQ(ds->GetRasterBand(1)->GetMaskBand()->RasterIO(GF_Write, 0, 0, 4, 3, mask.data(), 4, 3,
                                                             GDT_Byte, 0, 0, nullptr),
              CE_None);
  }
  const Grid g = load_grid(file);
  EXPECT_FALSE(g.at(0, 0));
  EXPECT_DOUBLE_EQ(*g.at(1, 2), 12.0);
  EXPECT_DOUBLE_EQ(*g.at(0, 1), 1.0);
}

TEST(LoadGrid, Float64NodataBeyondFloatRangeIsStillMissing) {
  PLANS_REQUIRE_DRIVER("GTiff");
  const TempDir dir;
  RasterSpec s = small_tiff_spec();
  s.values[1 * 4 + 2] = -1e300;
  s.nodata = -1e300;
  ASSERT_TRUE(test_files::write_geotiff(dir / "f64.tif", s, GDT_Float64));
  const Grid g = load_grid(dir / "f64.tif");
  EXPECT_FALSE(g.at(1, 2));
  EXPECT_DOUBLE_EQ(*g.at(1, 3), 13.0);
}

TEST(LoadGrid, SrtmHgtTile) {
  PLANS_REQUIRE_DRIVER("SRTMHGT");
  PLANS_REQUIRE_DRIVER("MEM");
  const TempDir dir;
  const fs::path file = dir / "N45W076.hgt";
  ASSERT_TRUE(test_files::write_copy("SRTMHGT", file, srtm_spec()));
  const Grid g = load_grid(file);
  const GridGeometry& geo = g.geometry();
  EXPECT_EQ(geo.cols, 1201u);
  EXPECT_EQ(geo.rows, 1201u);
  EXPECT_NEAR(geo.west_lon_deg, -76.0 - 1.0 / 2400, 1e-9);
  EXPECT_NEAR(geo.north_lat_deg, 46.0 + 1.0 / 2400, 1e-9);
  EXPECT_NEAR(geo.dlat_deg, 1.0 / 1200, 1e-12);
  EXPECT_DOUBLE_EQ(*g.at(0, 0), 1000.0);
  EXPECT_DOUBLE_EQ(*g.at(1200, 0), -200.0);
  EXPECT_NEAR(*g.sample(46.0, -76.0), 1000.0, 1e-6);  // the NW node
  EXPECT_NEAR(*g.sample(45.4, -75.7), 640.0, 1e-6);   // Ottawa
  EXPECT_NEAR(*g.sample(45.40123, -75.70071), srtm_linear(45.40123, -75.70071), 1e-4);
  EXPECT_FALSE(g.at(600, 600));
  EXPECT_FALSE(g.sample(45.5, -75.5));
  EXPECT_FALSE(g.sample(44.99, -75.5));
}

TEST(LoadGrid, DtedLevel0Tile) {
  PLANS_REQUIRE_DRIVER("DTED");
  PLANS_REQUIRE_DRIVER("MEM");
  const TempDir dir;
  const fs::path file = dir / "n74.dt0";
  ASSERT_TRUE(test_files::write_copy("DTED", file, dted_spec()));
  const Grid g = load_grid(file);
  const GridGeometry& geo = g.geometry();
  EXPECT_EQ(geo.cols, 41u);
  EXPECT_EQ(geo.rows, 121u);
  EXPECT_NEAR(geo.west_lon_deg, -95.0 - 1.0 / 80, 1e-9);
  EXPECT_NEAR(geo.north_lat_deg, 75.0 + 1.0 / 240, 1e-9);
  EXPECT_NEAR(geo.dlon_deg, 1.0 / 40, 1e-12);
  EXPECT_NEAR(geo.dlat_deg, 1.0 / 120, 1e-12);
  EXPECT_DOUBLE_EQ(*g.at(0, 0), 100.0);
  EXPECT_DOUBLE_EQ(*g.at(120, 40), 60.0);
  EXPECT_NEAR(*g.sample(74.5, -94.5), 80.0, 1e-6);
  EXPECT_NEAR(*g.sample(74.7123, -94.3456), dted_linear(74.7123, -94.3456), 1e-4);
}

}  // namespace
}  // namespace plans::geodata
