// Where the shipped data is found: $PLANS_DATA_DIR first, then beside the program.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "geodata/geodata.hpp"

namespace plans::geodata {
namespace {

namespace fs = std::filesystem;

// Sets PLANS_DATA_DIR for one test and restores it.
class DataDirEnv {
 public:
  explicit DataDirEnv(const std::string& value) {
    if (const char* old = std::getenv("PLANS_DATA_DIR")) old_ = old;
    ::setenv("PLANS_DATA_DIR", value.c_str(), 1);
  }
  ~DataDirEnv() {
    if (old_.empty()) {
      ::unsetenv("PLANS_DATA_DIR");
    } else {
      ::setenv("PLANS_DATA_DIR", old_.c_str(), 1);
    }
  }
  DataDirEnv(const DataDirEnv&) = delete;
  DataDirEnv& operator=(const DataDirEnv&) = delete;

 private:
  std::string old_;
};

TEST(DataDir, TheEnvironmentVariableComesFirst) {
  const fs::path dir = fs::temp_directory_path() / ("plans-data-" + std::to_string(::getpid()));
  fs::create_directories(dir / "geomag");
  std::ofstream(dir / "geomag" / "marker.txt") << "x";
  {
    DataDirEnv env(dir.string());
    EXPECT_EQ(data_dir(), dir);
    EXPECT_EQ(data_file("geomag/marker.txt"), dir / "geomag" / "marker.txt");
    try {
      (void)data_file("geomag/WMM2025.COF");
      FAIL() << "no error";
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find((dir / "geomag/WMM2025.COF").string() + " is missing"),
                std::string::npos)
          << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(DataDir, ADirectoryWithoutGeomagIsSkipped) {
  // The variable names a place with no data: the search goes on to the build tree's share/plans.
  DataDirEnv env("/nonexistent");
  const fs::path found = data_dir();
  EXPECT_TRUE(fs::is_regular_file(found / "geomag" / "WMM2025.COF")) << found;
  EXPECT_NE(found, fs::path("/nonexistent"));
}

}  // namespace
}  // namespace plans::geodata
