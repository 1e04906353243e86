// daemon/config: load_config reads a file and names it in every error.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "daemon/config/config.hpp"

namespace plans::config {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

class TempDir {
 public:
  TempDir()
      : path_(std::filesystem::temp_directory_path() /
              ("plans_config_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

TEST(LoadConfig, ReadsAFileAndNamesItInErrors) {
  TempDir dir;
  const auto file = dir.path() / "plansd.toml";
  std::ofstream(file) << "[can]\ninterface = \"can7\"\n";
  EXPECT_EQ(load_config(file).can.interface, "can7");
  std::ofstream(file) << "[can]\n\nbase_id = -1\n";
  try {
    load_config(file);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), StartsWith(file.string() + ":3:1: can.base_id:"));
  }
}

TEST(LoadConfig, MissingFileOrDirectoryNamesThePath) {
  TempDir dir;
  const auto missing = dir.path() / "absent.toml";
  try {
    load_config(missing);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), StartsWith(missing.string() + ": cannot read the configuration: "));
    EXPECT_THAT(e.what(), HasSubstr("No such file or directory"));
  }
  EXPECT_THROW(
      {
        try {
          load_config(dir.path());
        } catch (const ConfigError& e) {
          EXPECT_THAT(e.what(), HasSubstr("is a directory"));
          throw;
        }
      },
      ConfigError);
}

}  // namespace
}  // namespace plans::config
