// Elevation maps and the geoid from files: the shipped defaults and user tiles in the formats users
// have, written here with GDAL.
#include "geodata/geodata.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "gdal_test_files.hpp"

namespace plans::geodata {
namespace {

namespace fs = std::filesystem;
using ::testing::EndsWith;
using ::testing::HasSubstr;
using test_files::RasterSpec;
using test_files::TempDir;

const fs::path kEtopo15 = fs::path(PLANS_SOURCE_DATA_DIR) / "dem/etopo5_15min.asc";
const fs::path kEgm96 = fs::path(PLANS_SOURCE_DATA_DIR) / "dem/egm96_15.gtx";

// ctest sets PLANS_DATA_DIR; running the binary by hand should find the source tree's data too.
void ensure_data_dir() { ::setenv("PLANS_DATA_DIR", PLANS_SOURCE_DATA_DIR, /*overwrite=*/0); }

TEST(DefaultElevationMap, LoadsEtopo5AsOneTile) {
  ensure_data_dir();
  const terrain::ElevationMap map = load_default_elevation_map();
  ASSERT_EQ(map.tiles().size(), 1u);
  EXPECT_THAT(map.tiles()[0].name, EndsWith("dem/etopo5_15min.asc"));
  EXPECT_TRUE(map.tiles()[0].grid.wraps_longitude());
  EXPECT_DOUBLE_EQ(map.error_model().base_m, 30.0);
  EXPECT_DOUBLE_EQ(map.error_model().fraction, 0.10);
}

TEST(DefaultElevationMap, ReadmeValuesAtCellCentresWithSigma) {
  ensure_data_dir();
  const terrain::ElevationMap map = load_default_elevation_map();
  // Centres of the README's cells (72N 40W and 60N 85W lie on corners; the cell is to the SE).
  const struct {
    double lat, lon, height;
  } cells[] = {{71.875, -39.875, 2956}, {59.875, -84.875, -133}, {45.375, -75.625, 82},
               {74.625, -94.875, -37},  {-80.125, 90.125, 3868}, {27.875, 86.875, 5501}};
  for (const auto& c : cells) {
    const auto h = map.height(c.lat, c.lon);
    ASSERT_TRUE(h) << c.lat << " " << c.lon;
    EXPECT_NEAR(h->height_msl_m, c.height, 1e-9) << c.lat << " " << c.lon;
    EXPECT_NEAR(h->sigma_m, 30.0 + 0.1 * std::abs(c.height), 1e-9);
  }
  EXPECT_NEAR(map.height(59.875, -84.875)->sigma_m, 43.3, 1e-9);
  // Global: the poles and the antimeridian answer.
  EXPECT_TRUE(map.height(90.0, 0.0));
  EXPECT_TRUE(map.height(-90.0, 0.0));
  EXPECT_NEAR(map.height(0.0, 180.0)->height_msl_m, map.height(0.0, -180.0)->height_msl_m, 1e-9);
}

TEST(DefaultElevationMap, CustomErrorModelIsKept) {
  ensure_data_dir();
  const auto map = load_default_elevation_map({10.0, 0.05});
  EXPECT_NEAR(map.height(71.875, -39.875)->sigma_m, 10.0 + 0.05 * 2956, 1e-9);
  EXPECT_THROW((void)load_default_elevation_map({-1.0, 0.1}), std::invalid_argument);
}

// 0.01° GeoTIFF over 45–47N, 77–75W, all 111 m: overlaps the SRTM tile N45W076 (45–46N, 76–75W).
RasterSpec regional_tiff_spec() {
  RasterSpec s;
  s.geotransform = {-77.0, 0.01, 0.0, 47.0, 0.0, -0.01};
  s.cols = s.rows = 200;
  s.values.assign(200 * 200, 111.0);
  s.nodata = -9999;
  return s;
}

TEST(ElevationMapFromFiles, FinestTileWinsOverEtopo5AndEachOther) {
  PLANS_REQUIRE_DRIVER("GTiff");
  PLANS_REQUIRE_DRIVER("SRTMHGT");
  PLANS_REQUIRE_DRIVER("DTED");
  PLANS_REQUIRE_DRIVER("MEM");
  const TempDir dir;
  const fs::path srtm = dir / "N45W076.hgt", dted = dir / "n74.dt0", tiff = dir / "region.tif";
  ASSERT_TRUE(test_files::write_copy("SRTMHGT", srtm, test_files::srtm_spec()));
  ASSERT_TRUE(test_files::write_copy("DTED", dted, test_files::dted_spec()));
  ASSERT_TRUE(test_files::write_geotiff(tiff, regional_tiff_spec()));

  // Coarsest first on purpose: the map must rank them itself.
  const terrain::ElevationMap map = load_elevation_map({kEtopo15, dted, tiff, srtm});
  ASSERT_EQ(map.tiles().size(), 4u);
  EXPECT_EQ(map.tiles()[0].name, srtm.string());  // 1/1200° square
  EXPECT_EQ(map.tiles()[1].name, tiff.string());  // 0.01° square
  EXPECT_EQ(map.tiles()[2].name, dted.string());  // 1/40° x 1/120°
  EXPECT_EQ(map.tiles()[3].name, kEtopo15.string());

  const auto ottawa = map.height(45.4, -75.7);  // SRTM and GeoTIFF and ETOPO5 cover it
  ASSERT_TRUE(ottawa);
  EXPECT_EQ(map.tile_name(*ottawa), srtm.string());
  EXPECT_NEAR(ottawa->height_msl_m, 640.0, 1e-6);
  EXPECT_NEAR(ottawa->sigma_m, 30.0 + 64.0, 1e-6);

  const auto west = map.height(46.5, -76.5);  // GeoTIFF only (and ETOPO5)
  ASSERT_TRUE(west);
  EXPECT_EQ(map.tile_name(*west), tiff.string());
  EXPECT_NEAR(west->height_msl_m, 111.0, 1e-9);

  const auto resolute = map.height(74.7123, -94.3456);
  ASSERT_TRUE(resolute);
  EXPECT_EQ(map.tile_name(*resolute), dted.string());
  EXPECT_NEAR(resolute->height_msl_m, test_files::dted_linear(74.7123, -94.3456), 1e-4);

  const auto greenland = map.height(71.875, -39.875);
  ASSERT_TRUE(greenland);
  EXPECT_EQ(map.tile_name(*greenland), kEtopo15.string());
  EXPECT_NEAR(greenland->height_msl_m, 2956.0, 1e-9);

  // The SRTM void at 45.5N 75.5W falls back to the next finest tile, the GeoTIFF.
  const auto hole = map.height(45.5, -75.5);
  ASSERT_TRUE(hole);
  EXPECT_EQ(map.tile_name(*hole), tiff.string());
  EXPECT_NEAR(hole->height_msl_m, 111.0, 1e-9);
}

TEST(ElevationMapFromFiles, SrtmVoidFallsBackToEtopo5) {
  PLANS_REQUIRE_DRIVER("SRTMHGT");
  PLANS_REQUIRE_DRIVER("MEM");
  const TempDir dir;
  const fs::path srtm = dir / "N45W076.hgt";
  ASSERT_TRUE(test_files::write_copy("SRTMHGT", srtm, test_files::srtm_spec()));
  const auto map = load_elevation_map({srtm, kEtopo15});
  const auto etopo_only = load_elevation_map({kEtopo15});
  const auto hole = map.height(45.5, -75.5);
  ASSERT_TRUE(hole);
  EXPECT_EQ(map.tile_name(*hole), kEtopo15.string());
  EXPECT_DOUBLE_EQ(hole->height_msl_m, etopo_only.height(45.5, -75.5)->height_msl_m);
  // Between the two nodes west of the void, SRTM answers again.
  EXPECT_EQ(map.tile_name(*map.height(45.5, -75.5 - 1.5 / 1200)), srtm.string());
}

TEST(ElevationMapFromFiles, NoFilesGiveAnEmptyMap) {
  const auto map = load_elevation_map({});
  EXPECT_TRUE(map.empty());
  EXPECT_FALSE(map.height(45.0, -75.0));
}

TEST(ElevationMapFromFiles, AMissingFileIsADataErrorNamingIt) {
  const TempDir dir;
  const fs::path missing = dir / "N70W100.hgt";
  try {
    (void)load_elevation_map({kEtopo15, missing});
    FAIL() << "accepted a missing file";
  } catch (const DataError& e) {
    EXPECT_THAT(e.what(), HasSubstr(missing.string()));
  }
}

TEST(Egm96, ReadmeSamplesWithinOneCentimetre) {
  const Geoid g = load_geoid(kEgm96);
  EXPECT_NEAR(g.undulation_m(0.0, 0.0), 17.16, 0.01);
  EXPECT_NEAR(g.undulation_m(45.4, -75.7), -33.60, 0.01);
  EXPECT_NEAR(g.undulation_m(74.7, -95.0), -8.50, 0.01);
  EXPECT_NEAR(g.undulation_m(5.0, 78.0), -104.68, 0.01);
  EXPECT_NEAR(g.undulation_m(-5.0, 145.0), 70.40, 0.01);
  // The same points with longitudes in 0..360.
  EXPECT_NEAR(g.undulation_m(45.4, 284.3), -33.60, 0.01);
  EXPECT_NEAR(g.undulation_m(74.7, 265.0), -8.50, 0.01);
}

TEST(Egm96, DefaultGeoidIsGlobal) {
  ensure_data_dir();
  const Geoid g = load_default_geoid();
  for (double lat = -90.0; lat <= 90.0; lat += 7.5) {
    for (double lon = -540.0; lon <= 540.0; lon += 11.25) {
      const double n = g.undulation_m(lat, lon);
      EXPECT_GE(n, -107.0) << lat << " " << lon;
      EXPECT_LE(n, 85.4) << lat << " " << lon;
    }
  }
  // At the poles every longitude gives the same value (the pole row is one point).
  EXPECT_NEAR(g.undulation_m(90.0, 0.0), g.undulation_m(90.0, 123.0), 1e-6);
  EXPECT_NEAR(g.undulation_m(-90.0, -45.0), g.undulation_m(-90.0, 170.0), 1e-6);
  EXPECT_NEAR(g.undulation_m(60.0, 179.99), g.undulation_m(60.0, -180.01), 1e-9);
  EXPECT_THROW((void)g.undulation_m(90.1, 0.0), std::domain_error);
}

TEST(Egm96, HeightsConvertBetweenMslAndEllipsoid) {
  ensure_data_dir();
  const Geoid g = load_default_geoid();
  const auto map = load_default_elevation_map();
  // Ottawa: ETOPO5 cell 82 m above MSL, EGM96 N = −33.60 m, so h ≈ 48.4 m above WGS84.
  const double msl = map.height(45.375, -75.625)->height_msl_m;
  const double n = g.undulation_m(45.375, -75.625);
  EXPECT_DOUBLE_EQ(msl, 82.0);
  EXPECT_NEAR(n, -33.6, 0.1);
  const double h = g.to_ellipsoidal_m(45.375, -75.625, msl);
  EXPECT_DOUBLE_EQ(h, msl + n);
  EXPECT_NEAR(g.to_msl_m(45.375, -75.625, h), msl, 1e-12);
}

TEST(Egm96, NonGlobalGridIsADataErrorNamingTheFile) {
  PLANS_REQUIRE_DRIVER("DTED");
  PLANS_REQUIRE_DRIVER("MEM");
  const TempDir dir;
  const fs::path dted = dir / "n74.dt0";
  ASSERT_TRUE(test_files::write_copy("DTED", dted, test_files::dted_spec()));
  try {
    (void)load_geoid(dted);
    FAIL() << "accepted a 1° tile as a geoid";
  } catch (const DataError& e) {
    EXPECT_THAT(e.what(), HasSubstr(dted.string()));
    EXPECT_THAT(e.what(), HasSubstr("longitudes"));
  }
}

TEST(Egm96, MissingGeoidFileIsADataError) {
  const TempDir dir;
  EXPECT_THROW((void)load_geoid(dir / "egm96_15.gtx"), DataError);
}

}  // namespace
}  // namespace plans::geodata
