// The magnetic models by name, from the shipped data.
#include <gtest/gtest.h>

#include <string>

#include "geodata/geodata.hpp"

namespace plans::geodata {
namespace {

TEST(MagneticModels, EveryNamedModelLoadsWithItsRange) {
  const auto names = magnetic_model_names();
  ASSERT_EQ(names.size(), 3u);
  struct Expect {
    std::string_view key;
    std::string name;
    double from, until;
    int degree;
  };
  const Expect expected[] = {{"wmm2025", "WMM-2025", 2025.0, 2030.0, 12},
                             {"wmm2020", "WMM-2020", 2020.0, 2025.0, 12},
                             {"igrf14", "IGRF-14", 1900.0, 2030.0, 13}};
  for (const auto& e : expected) {
    const auto m = load_magnetic_model(e.key);
    EXPECT_EQ(m.name(), e.name);
    EXPECT_DOUBLE_EQ(m.valid_from_year(), e.from);
    EXPECT_DOUBLE_EQ(m.valid_until_year(), e.until);
    EXPECT_EQ(m.degree(), e.degree);
  }
}

TEST(MagneticModels, AnUnknownNameListsTheKnownOnes) {
  try {
    (void)load_magnetic_model("igrf13");
    FAIL() << "no error";
  } catch (const DataError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown magnetic model 'igrf13'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("wmm2025, wmm2020, igrf14"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace plans::geodata
