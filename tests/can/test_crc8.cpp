#include "bridges/can/crc8.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace plans::can {
namespace {

std::vector<std::uint8_t> bytes_of(std::string_view text) { return {text.begin(), text.end()}; }

TEST(Crc8, CheckValueOf123456789) {
  const auto check = bytes_of("123456789");
  EXPECT_EQ(crc8_sae_j1850(check), 0x4B);
  EXPECT_EQ(crc8_sae_j1850_bitwise(check), 0x4B);
}

// With init 0xFF and xorout 0xFF the CRC of no bytes is 0x00.
TEST(Crc8, EmptyInput) {
  EXPECT_EQ(crc8_sae_j1850({}), 0x00);
  EXPECT_EQ(crc8_sae_j1850_bitwise({}), 0x00);
}

// The check table of the AUTOSAR CRC library specification for "CRC8 SAE-J1850".
TEST(Crc8, AutosarCheckTable) {
  struct Row {
    std::vector<std::uint8_t> data;
    std::uint8_t crc;
  };
  const std::vector<Row> rows = {
      {{0x00, 0x00, 0x00, 0x00}, 0x59},
      {{0xF2, 0x01, 0x83}, 0x37},
      {{0x0F, 0xAA, 0x00, 0x55}, 0x79},
      {{0x00, 0xFF, 0x55, 0x11}, 0xB8},
      {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 0xCB},
      {{0x92, 0x6B, 0x55}, 0x8C},
      {{0xFF, 0xFF, 0xFF, 0xFF}, 0x74},
  };
  for (const Row& row : rows) {
    EXPECT_EQ(crc8_sae_j1850(row.data), row.crc) << row.data.size() << " bytes";
    EXPECT_EQ(crc8_sae_j1850_bitwise(row.data), row.crc) << row.data.size() << " bytes";
  }
}

TEST(Crc8, TableAgreesWithBitwiseOnEveryByteAndRandomData) {
  for (int b = 0; b < 256; ++b) {
    const std::array<std::uint8_t, 1> one{static_cast<std::uint8_t>(b)};
    ASSERT_EQ(crc8_sae_j1850(one), crc8_sae_j1850_bitwise(one)) << b;
  }
  std::mt19937 rng(20241214);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(0, 40);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<std::uint8_t> data(static_cast<std::size_t>(length(rng)));
    for (auto& d : data) d = static_cast<std::uint8_t>(byte(rng));
    ASSERT_EQ(crc8_sae_j1850(data), crc8_sae_j1850_bitwise(data)) << "trial " << trial;
  }
}

// A CRC-8 detects every single-bit error and every burst of up to 8 bits in a 9-byte frame.
TEST(Crc8, DetectsEverySingleBitFlipInAFrameSizedMessage) {
  std::array<std::uint8_t, 9> data{0x01, 0x03, 0x10, 0x27, 0x2C, 0x01, 0x02, 0x01, 0x25};
  const std::uint8_t good = crc8_sae_j1850(data);
  for (std::size_t i = 0; i < data.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      data[i] ^= static_cast<std::uint8_t>(1U << bit);
      EXPECT_NE(crc8_sae_j1850(data), good) << "byte " << i << " bit " << bit;
      data[i] ^= static_cast<std::uint8_t>(1U << bit);
    }
  }
}

}  // namespace
}  // namespace plans::can
